"""Measurements the paper makes on a run, over the tables of a `deem.Result`.

- `onset`: the base-acceleration amplitude at which a grain, or the surface layer
  (`surface_grains`), starts to move (Figs. 6-7, 16);
- `motion`: whether a grain's motion is rolling or slipping (Figs. 6-7);
- `cross_section_area` and `dilation`: the cross-section area of an assembly, and the
  area over the static area, ``V_dynamic / V_static`` (Figs. 5, 13);
- `overall_motion` and `rolling_radius`: ``U_ov`` against ``Phi_ov`` with the
  pure-rolling line ``U = r Phi`` (Fig. 14);
- `displacement_field`: the grains and their displacements at one snapshot (Fig. 12;
  drawn by `deem.fields.displacement_field`).
- `energy_balance`: where the energy of a run that accounted for it went.

Shaking makes every grain rock; a "period mean" (`period_mean`: the mean over one
excitation period centred on each record) removes that oscillation so that what is left
is the net, irreversible motion the paper's thresholds are about.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
import polars as pl

from deem import _core
from deem.walls import FLOOR, LEFT, LID, RIGHT

if TYPE_CHECKING:
    from deem.scenario import Scene
    from deem.simulation import Result


PERIMETER_POINTS = 256
"""Nodes of the trapezoidal rule for an ellipse's perimeter: the integrand is smooth and
periodic, so the error falls geometrically, below 1e-15 relative for aspect ratios
down to 0.1 with 256 nodes."""


# --- helpers -----------------------------------------------------------------------


def period_mean(time: np.ndarray, values: np.ndarray, window: float) -> np.ndarray:
    """The mean of ``values`` [k, ...] over the records with times in
    ``[t - window/2, t + window/2)`` around each record time ``t`` [k]; NaN where that
    window reaches past the first or the last record.

    With records evenly spaced and ``window`` a whole number of spacings, the mean of
    a sine of period ``window`` is zero to rounding: the rocking drops out.
    """
    time = np.asarray(time, dtype=np.float64)
    values = np.asarray(values, dtype=np.float64)
    if not (math.isfinite(window) and window > 0.0):
        raise ValueError(f"window must be finite and > 0, got {window}")
    # A quarter of a spacing of slack against rounding of the record times.
    slack = 0.25 * float(np.min(np.diff(time))) if time.size > 1 else 0.0
    lo = np.searchsorted(time, time - 0.5 * window - slack, side="left")
    hi = np.searchsorted(time, time + 0.5 * window - slack, side="left")
    total = np.concatenate([np.zeros((1,) + values.shape[1:]), np.cumsum(values, axis=0)])
    count = np.maximum(hi - lo, 1).reshape((-1,) + (1,) * (values.ndim - 1))
    mean = (total[hi] - total[lo]) / count
    whole = (time - 0.5 * window >= time[0] - slack) & (time + 0.5 * window <= time[-1] + slack)
    mean[~whole] = np.nan
    return mean


def _window(result: Result, window: float | None) -> float:
    if window is not None:
        return float(window)
    frequency = result.scene.excitation.frequency
    if frequency is None:
        raise ValueError(
            f"window must be given for a {result.scene.excitation.kind!r} excitation, "
            "which has no period"
        )
    return 1.0 / frequency


def _semi_axes(result: Result) -> np.ndarray:
    return result.scene.to_flat()["semi_axes"]


def _ids(result: Result, ids: int | Sequence[int] | np.ndarray) -> np.ndarray:
    ids = np.unique(np.atleast_1d(np.asarray(ids)))
    n = len(result.scene.particles)
    if ids.size == 0 or not np.issubdtype(ids.dtype, np.integer):
        raise ValueError(f"ids must be particle indices, got {ids!r}")
    bad = ids[(ids < 0) | (ids >= n)]
    if bad.size:
        raise ValueError(f"ids must be in [0, {n}), got {int(bad[0])}")
    return ids


def _snapshots(result: Result, ids: np.ndarray) -> tuple[np.ndarray, pl.DataFrame]:
    """Snapshot times [k] and the rows of ``ids``, sorted by (time, id)."""
    if result.particles.height == 0:
        raise ValueError("the result has no particle snapshots: run with particles_every")
    rows = result.particles.filter(pl.col("id").is_in(ids.tolist())).sort("time", "id")
    times = rows["time"].unique(maintain_order=True).to_numpy()
    if rows.height != times.size * ids.size:
        raise ValueError("every snapshot must hold every selected particle")
    return times, rows


# --- thresholds --------------------------------------------------------------------


@dataclass(frozen=True)
class Onset:
    """When grains start to move (see `onset`).

    Attributes:
        amplitude: current amplitude of the base acceleration then [m/s^2].
        time: the snapshot time [s].
        displacement: the measure that crossed the limit then [m].
        limit: the limit it crossed, ``fraction * size`` [m].
    """

    amplitude: float
    time: float
    displacement: float
    limit: float


def onset(
    result: Result,
    ids: int | Sequence[int] | np.ndarray,
    *,
    fraction: float = 0.1,
    size: float | None = None,
    window: float | None = None,
) -> Onset | None:
    """The base-acceleration amplitude at which grains ``ids`` start to move.

    Criterion: for each grain, the period mean (`period_mean`) of its displacement
    vector from the reference state; its length, averaged over the grains, is the
    net displacement. Grains start to move at the first particle snapshot where it
    exceeds ``fraction * size``. The period mean takes out the rocking (the oscillation
    at the shaking frequency), leaving the net displacement; the amplitude is the
    excitation's current amplitude at that snapshot (``rate * t`` for the paper's
    growing sine). Snapshots within half a window of the first or the last are not
    judged (their window is incomplete). One grain gives the paper's single-ellipse threshold, the
    `surface_grains` the start of the surface failure.

    Args:
        result: a run with particle snapshots (``particles_every``), denser than the
            shaking period (a tenth of it or finer).
        ids: the grain, or the grains, to watch.
        fraction: of ``size`` that counts as moving (default a tenth).
        size: grain size [m]; default the mean minor axis (twice the minor semi-axis)
            of the grains watched.
        window: averaging window [s]; default one period of the excitation.

    Returns:
        The `Onset`, or None if the grains never moved that far.
    """
    ids = _ids(result, ids)
    if not (math.isfinite(fraction) and fraction > 0.0):
        raise ValueError(f"fraction must be finite and > 0, got {fraction}")
    if size is None:
        size = float(2.0 * _semi_axes(result)[ids].min(axis=1).mean())
    times, rows = _snapshots(result, ids)
    u = rows.select("ux", "uy").to_numpy().reshape(times.size, ids.size, 2)
    mean = period_mean(times, u, _window(result, window))
    net = np.hypot(mean[..., 0], mean[..., 1]).mean(axis=1)
    limit = fraction * size
    crossed = np.flatnonzero(net > limit)
    if crossed.size == 0:
        return None
    k = int(crossed[0])
    amplitude = float(result.scene.excitation.current_amplitude(times[k]))
    return Onset(amplitude=amplitude, time=float(times[k]), displacement=float(net[k]), limit=limit)


def _tops(semi: np.ndarray, angle: np.ndarray, xy: np.ndarray, x: np.ndarray) -> np.ndarray:
    """Height [n, k] of the upper boundary of each grain above the abscissae ``x`` [k]
    (-inf where the vertical line misses the grain)."""
    c, s = np.cos(angle)[:, None], np.sin(angle)[:, None]
    ia, ib = 1.0 / semi[:, :1] ** 2, 1.0 / semi[:, 1:] ** 2
    m11 = c * c * ia + s * s * ib
    m12 = c * s * (ia - ib)
    m22 = s * s * ia + c * c * ib
    dx = x[None, :] - xy[:, :1]
    # Boundary: m11 dx^2 + 2 m12 dx dy + m22 dy^2 = 1, the larger root in dy.
    disc = m12 * m12 * dx * dx - m22 * (m11 * dx * dx - 1.0)
    top = xy[:, 1:] + (-m12 * dx + np.sqrt(np.maximum(disc, 0.0))) / m22
    return np.where(disc >= 0.0, top, -np.inf)


def surface_grains(result_or_scene, depth: float | None = None) -> np.ndarray:
    """Indices of the free grains at the surface of the assembly, in its reference
    (scene) state.

    A grain is at the surface when, above its center, the assembly's upper envelope
    (the highest grain boundary over each abscissa) is less than ``depth`` higher than
    the grain's own upper boundary: grains forming the envelope count, and so do those
    whose tops lie just under it.

    Args:
        result_or_scene: a `Result` (its scene) or a `deem.Scene`.
        depth: [m]; default half the mean minor axis of the free grains.
    """
    scene = getattr(result_or_scene, "scene", result_or_scene)
    flat = scene.to_flat()
    semi, angle, xy = flat["semi_axes"], flat["angle"], flat["position"]
    free = np.flatnonzero(~flat["bonded"])
    if depth is None:
        depth = float(semi[free].min(axis=1).mean())
    step = 0.25 * float(semi.min())
    lo = float((xy[:, 0] - semi.max(axis=1)).min())
    hi = float((xy[:, 0] + semi.max(axis=1)).max())
    grid = np.arange(lo, hi + step, step)
    envelope = np.full(grid.size, -np.inf)
    for chunk in np.array_split(np.arange(len(semi)), max(1, len(semi) // 256)):
        tops = _tops(semi[chunk], angle[chunk], xy[chunk], grid)
        envelope = np.maximum(envelope, tops.max(axis=0))
    # A grain's own top above its center, y + 1 / sqrt(m22) (see `_tops` at dx = 0).
    c, s = np.cos(angle[free]), np.sin(angle[free])
    m22 = (s / semi[free, 0]) ** 2 + (c / semi[free, 1]) ** 2
    own = xy[free, 1] + 1.0 / np.sqrt(m22)
    above = np.interp(xy[free, 0], grid, envelope)
    return free[above - own < depth]


# --- rolling and slipping ----------------------------------------------------------


def ellipse_perimeter(a: float, b: float) -> float:
    """Perimeter [m] of an ellipse with semi-axes ``a``, ``b``: the trapezoidal rule on
    ``int_0^{2 pi} sqrt(a^2 sin^2 t + b^2 cos^2 t) dt`` (`PERIMETER_POINTS` nodes).

    >>> round(ellipse_perimeter(1.0, 1.0) / (2 * math.pi), 12)
    1.0
    """
    t = np.linspace(0.0, 2.0 * np.pi, PERIMETER_POINTS, endpoint=False)
    return float(2.0 * np.pi * np.hypot(a * np.sin(t), b * np.cos(t)).mean())


def rolling_radius(result_or_scene, ids: Sequence[int] | None = None) -> float:
    """The radius [m] that turns rotation into rolled distance, ``U = r Phi``: for a
    disk its radius, for an ellipse perimeter / 2 pi (the distance its center travels
    per turn rolled without slip, on average over the turn); averaged over ``ids``
    (default: the free grains). The pure-rolling line of Fig. 14 uses it."""
    scene = getattr(result_or_scene, "scene", result_or_scene)
    flat = scene.to_flat()
    chosen = np.flatnonzero(~flat["bonded"]) if ids is None else np.asarray(ids)
    semi = flat["semi_axes"][chosen]
    return float(np.mean([ellipse_perimeter(a, b) for a, b in semi]) / (2.0 * np.pi))


@dataclass(frozen=True)
class Motion:
    """How a grain moved over an interval (see `motion`).

    Attributes:
        displacement: length of its net displacement [m].
        rotation: its net rotation, absolute [rad].
        rolling_radius: `rolling_radius` of the grain [m].
        slip_share: ``1 - rolling_radius * rotation / displacement``, clipped to
            [0, 1]: 0 for pure rolling, 1 for pure slip.
        sliding_fraction: share of the step records in the interval with at least one
            sliding contact (None when not asked for).
        mode: ``"still"``, ``"rolling"``, ``"slipping"`` or ``"mixed"``.
    """

    displacement: float
    rotation: float
    rolling_radius: float
    slip_share: float
    sliding_fraction: float | None
    mode: str


def motion(
    result: Result,
    particle: int,
    *,
    start: float | None = None,
    end: float | None = None,
    use_contacts: bool = True,
    fraction: float = 0.1,
) -> Motion:
    """Whether grain ``particle`` rolled or slipped between ``start`` and ``end``.

    Rolling without slip moves the center by ``rolling_radius * |rotation|``; anything
    more is slip. From the net displacement ``|u|`` and net rotation ``|phi|`` between
    the two snapshots, ``slip_share = 1 - r |phi| / |u|``. The motion is:

    - ``"still"`` when ``|u|`` stays below ``fraction`` of the grain's minor axis (the
      `onset` criterion): too little motion to tell;
    - ``"rolling"`` when ``slip_share < 1/3`` (rolling explains more than two thirds of
      the displacement);
    - ``"slipping"`` when ``slip_share > 2/3`` and, with ``use_contacts``, some record
      of the interval had a sliding contact (slip beyond the tangential spring's
      elastic travel needs a contact at the Coulomb limit);
    - ``"mixed"`` otherwise.

    ``sliding_fraction`` counts the ``sliding_contacts`` of the whole scene: it is the
    grain's own only in a scene with one free grain (Fig. 6); for a grain in a pile
    pass ``use_contacts=False``.

    Args:
        result: a run with particle snapshots.
        particle: the grain's index.
        start, end: the interval [s]; default the first and last snapshots (snapshots
            nearest to them are used).
        use_contacts: whether to read the sliding contacts of ``result.steps``.
        fraction: of the minor axis below which the grain counts as still.
    """
    (k,) = _ids(result, particle)
    times, rows = _snapshots(result, np.array([k]))
    first = 0 if start is None else int(np.argmin(np.abs(times - start)))
    last = times.size - 1 if end is None else int(np.argmin(np.abs(times - end)))
    if last <= first:
        raise ValueError(f"end must come after start, got start={start} and end={end}")
    u = rows.select("ux", "uy").to_numpy()
    phi = rows["rotation"].to_numpy()
    displacement = float(np.hypot(*(u[last] - u[first])))
    rotation = float(abs(phi[last] - phi[first]))
    radius = rolling_radius(result, [k])
    rolled = radius * rotation
    share = 0.0 if displacement <= rolled else 1.0 - rolled / displacement
    sliding = None
    if use_contacts:
        steps = result.steps
        window = steps.filter((pl.col("time") >= times[first]) & (pl.col("time") <= times[last]))
        sliding = float((window["sliding_contacts"] > 0).mean()) if window.height else 0.0
    if displacement < fraction * 2.0 * float(_semi_axes(result)[k].min()):
        mode = "still"
    elif share < 1.0 / 3.0:
        mode = "rolling"
    elif share > 2.0 / 3.0 and (sliding is None or sliding > 0.0):
        mode = "slipping"
    else:
        mode = "mixed"
    return Motion(displacement, rotation, radius, share, sliding, mode)


# --- the assembly ------------------------------------------------------------------


def cross_section_area(scene: Scene) -> float:
    """The cross-section area [m^2] of a scene's assembly, as the kernel records it in
    ``area``: the area under the upper envelope of the grains (bonded ones included)
    down to the lowest grain point, summed over columns half the smallest semi-axis
    wide (voids under the envelope count, gaps in it do not). The static area
    ``V_static`` of `dilation` is this area of the run's reference state."""
    return _core.cross_section_area(scene.to_flat())


def dilation(result: Result, *, window: float | None = None) -> pl.DataFrame:
    """``V_dynamic / V_static`` against the base acceleration (Figs. 5 and 13).

    Returns the step records' ``time``, ``amplitude``, ``area`` [m^2] and
    ``area_ratio`` (the kernel's cross-section area under the assembly's upper envelope,
    over the area of the reference state), and ``area_ratio_mean``, its period mean
    (`period_mean`, default window one excitation period), which removes the breathing
    of the assembly at the shaking frequency.
    """
    steps = result.steps
    mean = period_mean(
        steps["time"].to_numpy(), steps["area_ratio"].to_numpy(), _window(result, window)
    )
    return steps.select("time", "amplitude", "area", "area_ratio").with_columns(
        pl.Series("area_ratio_mean", mean)
    )


def overall_motion(result: Result, radius: float | None = None) -> pl.DataFrame:
    """``U_ov`` against ``Phi_ov`` (Fig. 14) with the pure-rolling reference.

    Returns the step records' ``time``, ``amplitude``, ``u_ov`` [m], ``phi_ov`` [rad] and
    ``u_rolling = radius * phi_ov`` [m], the overall displacement if every grain had
    rolled without slip; ``radius`` defaults to `rolling_radius` of the free grains
    (the "particle with a typical size" of the paper's dash-dotted line).
    ``u_ov > u_rolling`` means slip, ``u_ov < u_rolling`` rotation in place.
    """
    radius = rolling_radius(result) if radius is None else float(radius)
    steps = result.steps
    return steps.select("time", "amplitude", "u_ov", "phi_ov").with_columns(
        (pl.col("phi_ov") * radius).alias("u_rolling")
    )


def displacement_field(
    scene: Scene, particles: pl.DataFrame, time: float | None = None
) -> pl.DataFrame:
    """The grains at the particle snapshot nearest to ``time`` (default the last): one
    row per grain with ``id``, ``x``, ``y`` [m], ``angle`` [rad], semi-axes ``a``, ``b``
    [m], ``bonded``, displacement ``ux``, ``uy`` and its length ``u`` [m] (Fig. 12).

    Args:
        scene: the scene of the run (`Result.scene`), for the grains' sizes.
        particles: its particle snapshots (`Result.particles`).
        time: [s].
    """
    if particles.height == 0:
        raise ValueError("the result has no particle snapshots: run with particles_every")
    times = particles["time"].unique().sort().to_numpy()
    chosen = times[-1] if time is None else times[int(np.argmin(np.abs(times - time)))]
    rows = particles.filter(pl.col("time") == chosen).sort("id")
    flat = scene.to_flat()
    ids = rows["id"].to_numpy()
    return rows.select("time", "id", "x", "y", "angle", "ux", "uy").with_columns(
        pl.Series("a", flat["semi_axes"][ids, 0]),
        pl.Series("b", flat["semi_axes"][ids, 1]),
        pl.Series("bonded", flat["bonded"][ids]),
        pl.Series("u", np.hypot(rows["ux"].to_numpy(), rows["uy"].to_numpy())),
    )


def energy_balance(result: Result) -> pl.DataFrame:
    """The energy balance of a run that accounted for energy (``Scene(energy=True)``),
    one row per record (docs/visualisation.md, "Energy"), all in J per m of thickness:

    - ``stored``: kinetic (translational and rotational) plus the springs' elastic
      energy, normal and tangential;
    - ``dissipated``: by the normal and tangential dashpots and friction, and under a
      liquid by the drag, since the first record;
    - ``input``: the energy put in since the first record: ``stored`` there, the base's
      and the moving walls' work, under a liquid its work (``fluid_work``), and the
      gravitational potential energy released (the buoyant weight's under a liquid);
    - ``residual``: ``stored + dissipated - input``, what the terms leave unaccounted:
      velocity Verlet's own error (docs/design.md sections 9 and 16).

    Raises:
        ValueError: the run did not account for energy.
    """
    steps = result.steps
    if "base_work" not in steps.columns:
        raise ValueError("the run did not account for energy: run a Scene(energy=True)")
    stored = (
        pl.col("kinetic_translational")
        + pl.col("kinetic_rotational")
        + pl.col("normal_elastic_energy")
        + pl.col("tangential_elastic_energy")
    )
    dissipated = (
        pl.col("normal_dashpot_dissipation")
        + pl.col("tangential_dashpot_dissipation")
        + pl.col("friction_dissipation")
    )
    work = pl.col("base_work") + pl.col("wall_work")
    if "fluid_work" in steps.columns:
        dissipated = dissipated + pl.col("drag_dissipation")
        work = work + pl.col("fluid_work")
    input_ = (
        stored.first()
        + work
        - work.first()
        + pl.col("potential_energy").first()
        - pl.col("potential_energy")
    )
    table = steps.select(
        "time",
        stored.alias("stored"),
        (dissipated - dissipated.first()).alias("dissipated"),
        input_.alias("input"),
    )
    return table.with_columns(
        (pl.col("stored") + pl.col("dissipated") - pl.col("input")).alias("residual")
    )


# --- the biaxial test (docs/walls.md) ----------------------------------------------


def biaxial(result: Result) -> pl.DataFrame:
    """The stresses and strains of a biaxial test (`deem.builders.biaxial_test`), one row
    per record, read off its walls (`Result.walls`; walls by the indices of
    `deem.builders.biaxial`):

    - ``sigma_1``: the lid's normal force over the width between the side walls, and
      ``sigma_3``: the right wall's over the height between floor and lid [Pa];
    - ``axial_strain``: the height's decrease over the first record's height, and
      ``volumetric_strain``: the box's area's decrease over its first area;
    - ``friction_angle``: the mobilised friction angle
      ``asin((sigma_1 - sigma_3) / (sigma_1 + sigma_3))`` [degrees].
    """
    if result.walls.height == 0:
        raise ValueError("the result has no wall records: not a biaxial test")
    walls = result.walls.sort("time", "wall")
    count = len(result.scene.walls)
    if count != 4:
        raise ValueError(f"a biaxial box has 4 walls, the result's scene has {count}")

    def column(name: str, wall: int) -> np.ndarray:
        return walls[name].to_numpy().reshape(-1, count)[:, wall]

    height = column("y", LID) - column("y", FLOOR)
    width = column("x", RIGHT) - column("x", LEFT)
    sigma_1 = column("force_y", LID) / width
    sigma_3 = column("force_x", RIGHT) / height
    with np.errstate(invalid="ignore", divide="ignore"):
        mobilised = np.degrees(np.arcsin((sigma_1 - sigma_3) / (sigma_1 + sigma_3)))
    return pl.DataFrame(
        {
            "time": column("time", LID),
            "axial_strain": 1.0 - height / height[0],
            "volumetric_strain": 1.0 - height * width / (height[0] * width[0]),
            "sigma_1": sigma_1,
            "sigma_3": sigma_3,
            "friction_angle": mobilised,
        }
    )


@dataclass(frozen=True)
class FrictionAngles:
    """The friction angles of a biaxial test [degrees].

    Attributes:
        peak: the largest mobilised friction angle.
        critical: the mean mobilised angle over the axial strains from ``critical_from``
            on (the critical state: shearing at constant stress ratio and volume).
        critical_scatter: the standard deviation of the mobilised angle there.
    """

    peak: float
    critical: float
    critical_scatter: float


def friction_angles(result: Result, critical_from: float = 0.1) -> FrictionAngles:
    """The peak and critical-state friction angles of a biaxial test (`biaxial`); the
    critical state is taken from the axial strain ``critical_from`` on."""
    table = biaxial(result)
    angle = table["friction_angle"].to_numpy()
    late = angle[table["axial_strain"].to_numpy() >= critical_from]
    if late.size == 0:
        raise ValueError(f"the test never reached the axial strain critical_from = {critical_from}")
    return FrictionAngles(
        peak=float(np.nanmax(angle)),
        critical=float(np.mean(late)),
        critical_scatter=float(np.std(late)),
    )


# --- the angle of repose (docs/walls.md) -------------------------------------------


def repose_angle(scene: Scene, low: float = 0.2, high: float = 0.8) -> float:
    """The angle of repose [degrees] of a still heap (`deem.builders.collapse`): the
    slope of a least-squares line through the heap's upper envelope (the highest free
    grain boundary over each abscissa, on a grid a quarter of the smallest semi-axis
    apart) where the envelope stands between ``low`` and ``high`` of the heap's height
    above the bonded base."""
    flat = scene.to_flat()
    semi, angle, xy = flat["semi_axes"], flat["angle"], flat["position"]
    bonded = flat["bonded"]
    free = np.flatnonzero(~bonded)
    if free.size == 0 or not bonded.any():
        raise ValueError("a heap has free grains on a bonded base")
    base = float((xy[bonded, 1] + semi[bonded].max(axis=1)).max())
    step = 0.25 * float(semi.min())
    lo = float((xy[free, 0] - semi[free].max(axis=1)).min())
    hi = float((xy[free, 0] + semi[free].max(axis=1)).max())
    grid = np.arange(lo, hi + step, step)
    envelope = _tops(semi[free], angle[free], xy[free], grid).max(axis=0)
    height = envelope - base
    top = float(height.max())
    slope = (height >= low * top) & (height <= high * top)
    if slope.sum() < 3:
        raise ValueError("the heap has no slope to fit between low and high")
    gradient = np.polyfit(grid[slope], height[slope], 1)[0]
    return math.degrees(math.atan(abs(gradient)))


def over_seeds(values: Sequence[float]) -> tuple[float, float]:
    """The mean of a measure over seeds and its scatter (sample standard deviation; 0
    for one seed)."""
    v = np.asarray(values, dtype=np.float64)
    return float(v.mean()), float(v.std(ddof=1)) if v.size > 1 else 0.0


# The direct shear test (docs/walls.md), the critical angle on a tilting table and the
# drum's angle (docs/slope.md), re-exported.
from deem.measure_drum import drum_angle, dynamic_angle  # noqa: E402, F401 (re-exported)
from deem.measure_shear import ShearAngles, direct_shear, shear_angles  # noqa: E402, F401 (re-exported)
from deem.measure_slope import (  # noqa: E402, F401 (re-exported)
    TILT_FAILURE,
    CriticalAngle,
    acceleration_gain,
    critical_angle,
    slope_angle,
    tilt_angle,
)
