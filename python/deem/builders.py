"""Scene builders: functions returning a `Scene` in a rest state.

Every builder starts its scene from rest with its contact history in place (DESIGN.md
section 3): `ellipse_on_slope` places one ellipse at its exact static rest state,
`disk_on_slope` a disk in its exact rolling state, and `embankment` deposits grains
under gravity, trims the deposit to an embankment, bonds its bottom layer and settles
it, carrying the contact history through every stage. `model_a` and `model_b` are the
paper's two 500-grain embankments. Builders that draw random numbers take a ``seed``;
the same seed gives the same scene.

Geometry conventions: x horizontal, y up; a slope of gradient ``s`` (rise over run)
rises to the right, so downslope is towards -x; an embankment stands on the floor
``y = 0``, centred on ``x = 0``.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Sequence
from dataclasses import dataclass
from numbers import Real

import numpy as np

from deem.scenario import (
    Disk,
    Ellipse,
    Excitation,
    Material,
    NoExcitation,
    Particle,
    Preload,
    Scene,
    Wall,
    _non_negative,
    _number,
    _positive,
    mass_and_inertia,
)

# --- the presets' material ---------------------------------------------------------

PRESET_DENSITY = 37.5
"""Areal density of the presets [kg/m^2]: crushed glass (2500 kg/m^3, the grains of
the paper's experiments) in a slice one mean grain (1.5 cm) thick."""


def preset_material() -> Material:
    """Table 1 of the paper with the density `PRESET_DENSITY` = 37.5 kg/m^2.

    Why not the printed 2.0e4 kg/m^2 (DESIGN.md section 3)? Read as an areal density it
    makes a 1.5 cm grain (a disk of radius 7.5 mm: 2.0e4 pi 0.0075^2) weigh about
    3.5 kg: against k_n = 3.0e4 N/m its contact natural frequency sqrt(k_n/m) / (2 pi)
    is about 15 Hz, next to the 2-10 Hz shaking, and the weight of a 25 cm column
    presses the bottom contacts about 2 cm together, more than a grain size (see
    ``scene.check()`` of a scene built with `Material.konagai1996`). It equals no
    plausible value either: glass of 2.5e3 kg/m^3 gives 2.5e3 kg/m^2 per metre of
    thickness. 37.5 kg/m^2 is the glass of the paper's experiments in a slice one grain
    (1.5 cm) thick, the thickness a 2D model of a single layer of grains represents;
    the stiffnesses, dampings and the friction stay as printed. With it the same grain
    weighs 6.6 g, its contact natural frequency is about 340 Hz and the static overlap
    at the bottom of a 25 cm pile about 0.3 % of the grain size; the normal dashpot of
    5 kg/s gives a restitution of about 0.6 for such a grain against a wall.

    >>> preset_material().density
    37.5
    """
    return dataclasses.replace(Material.konagai1996(), density=PRESET_DENSITY)


# --- one grain on a slope ----------------------------------------------------------


def rest_angle(a: float, b: float, slope: float) -> float:
    """Orientation [rad] of the major axis of an ``a`` x ``b`` ellipse at rest on a
    slope of gradient ``slope`` (rise over run), measured from the horizontal.

    At rest the contact force, vertical and equal to the weight, must pass through the
    center, so the contact point lies straight below it. With the wall normal ``m``, the
    contact point (chord midpoint, DESIGN.md section 2) is ``c - d v / h(m)^2`` with
    ``v = A^2 (m.e1) e1 + B^2 (m.e2) e2`` (A >= B the semi-axes, e1 along A), so rest
    needs ``v_x = 0``. Writing ``alpha`` for the roll from lying flat (e1 along the
    slope at ``theta = atan(slope)``), ``m.e1 = sin(alpha)``, ``m.e2 = cos(alpha)`` and

        2 v_x = (A^2 - B^2) sin(2 alpha + theta) - (A^2 + B^2) sin(theta),

    so ``sin(2 alpha + theta) = (A^2 + B^2) / (A^2 - B^2) sin(theta)``. Gravity's torque
    about the contact point restores the roll where ``v_x`` grows with ``alpha``, i.e.
    on the branch ``cos(2 alpha + theta) > 0``: the principal arcsine is the stable rest
    state (the other root, the ellipse standing near its tip, is unstable). The roll is
    forward (downslope, counter-clockwise here).

    Raises:
        ValueError: a disk (``a == b``: nothing resists rolling) or a slope steeper than
            ``(A^2 - B^2) / (A^2 + B^2)`` in sine, down which the ellipse rolls.

    >>> round(math.degrees(rest_angle(0.015, 0.010, 0.3) - math.atan(0.3)), 2)
    15.82
    """
    a, b = _positive("ellipse", "a", a), _positive("ellipse", "b", b)
    theta = math.atan(_non_negative("rest_angle", "slope", slope))
    big, small = max(a, b), min(a, b)
    if big == small:
        raise ValueError(
            f"a disk (a = b = {a}) has no rest state on a slope: nothing resists rolling"
        )
    s = (big * big + small * small) / (big * big - small * small) * math.sin(theta)
    if s > 1.0:
        steepest = (big * big - small * small) / (big * big + small * small)
        raise ValueError(
            f"slope must be at most {steepest / math.sqrt(1.0 - steepest**2):.6g} for a "
            f"{big} x {small} ellipse to rest (steeper, it rolls down), got {slope}"
        )
    return theta + 0.5 * (math.asin(s) - theta)


def ellipse_on_slope(
    a: float = 0.015,
    b: float = 0.010,
    slope: float = 0.3,
    *,
    material: Material | None = None,
    wall_material: Material | None = None,
    dt: float | None = None,
    gravity: float = 9.81,
    excitation: Excitation | None = None,
) -> Scene:
    """One ellipse at its exact static rest state on an inclined wall (Fig. 6).

    The wall passes through the origin, rising to the right with gradient ``slope``.
    The ellipse is rolled forward to `rest_angle` so that its center stands straight
    above the contact point (at the origin), pressed into the wall by the static overlap
    ``m g cos(theta) / k_n``, and its contact is preloaded with the tangential spring
    force ``m g sin(theta)`` pointing upslope on the grain. Contact force and weight then
    cancel, with no torque: started from this state the grain does not move at all.

    The defaults are the paper's 3:2 ellipse on a 3:10 slope (resting 15.8 degrees from
    lying flat), with a = 1.5 cm and b = 1.0 cm (the paper gives no size; the grain size
    of its 500-grain models) and `preset_material`.

    Args:
        a: semi-axis along the body x-axis [m].
        b: semi-axis along the body y-axis [m] (either may be the larger).
        slope: gradient of the wall, rise over run [-], >= 0.
        material: the grain's (and the wall's) material; default `preset_material`.
        wall_material: the wall's own material, if different.
        dt: time step [s]; None: `resolved_time_step` (5e-5 s for the defaults).
        gravity: magnitude of gravity [m/s^2], pointing down.
        excitation: the base shaking (default none).

    Raises:
        ValueError: no rest state (see `rest_angle`), or ``slope`` above the friction
            coefficient of the contact, where the grain slips.

    >>> scene = ellipse_on_slope()
    >>> round(scene.particles[0].x, 6)  # center straight above the contact point
    0.0
    """
    material = preset_material() if material is None else material
    psi = rest_angle(a, b, slope)
    theta = math.atan(slope)
    pair = material.mix(wall_material)  # the grain-wall contact
    stiffness, friction = pair.normal_stiffness, pair.friction
    if slope > friction:
        raise ValueError(
            f"slope must be at most the friction coefficient {friction} for the grain to "
            f"rest (steeper, it slips), got {slope}"
        )
    # The body x-axis: along the major axis, or across it when b is the larger.
    angle = psi if a >= b else psi - 0.5 * math.pi
    e1 = np.array([math.cos(angle), math.sin(angle)])
    e2 = np.array([-math.sin(angle), math.cos(angle)])
    m = np.array([-math.sin(theta), math.cos(theta)])
    v = a * a * (m @ e1) * e1 + b * b * (m @ e2) * e2
    h2 = float(m @ v)  # h(m)^2
    mass, _ = mass_and_inertia(material.density, a, b)
    weight = mass * _positive("ellipse_on_slope", "gravity", gravity)
    overlap = weight * math.cos(theta) / stiffness
    d = math.sqrt(h2) - overlap
    # The contact point c - d v / h^2 is the origin; v_x = 0 up to rounding.
    center = d * v / h2
    upslope = np.array([math.cos(theta), math.sin(theta)])
    spring = weight * math.sin(theta) * upslope
    return _with_time_step(
        Scene(
            particles=[Ellipse(0.0, float(center[1]), a, b, angle=angle)],
            walls=[Wall(point=(0.0, 0.0), normal=tuple(m), material=wall_material)],
            material=material,
            dt=1.0 if dt is None else dt,
            gravity=(0.0, -gravity),
            excitation=NoExcitation() if excitation is None else excitation,
            preloads=[Preload(0, 0, (float(spring[0]), float(spring[1])), wall=True)],
        ),
        dt,
    )


def disk_on_slope(
    r: float = 0.0125,
    slope: float = 0.3,
    *,
    material: Material | None = None,
    wall_material: Material | None = None,
    dt: float | None = None,
    gravity: float = 9.81,
    excitation: Excitation | None = None,
) -> Scene:
    """A disk on an inclined wall in its exact state of pure rolling from rest.

    A disk cannot rest on a slope: its contact force passes through the center only
    when it is normal to the wall, so nothing balances the downslope weight. This
    builder starts it rolling without slip: at the static overlap
    ``delta = m g cos(theta) / k_n``, with the tangential spring preloaded with the
    friction force of pure rolling, so the contact point never slips and the spring
    keeps its load. The force acts at the contact point, the chord midpoint at
    ``d = r - delta`` from the center (DESIGN.md section 2): rolling about it with
    ``I = m r^2 / 2``, with ``k = r^2 / (2 d^2)``, the disk accelerates at
    ``g sin(theta) / (1 + k)`` (the textbook ``2/3 g sin(theta)`` to a relative
    ``delta / r``) under the friction force ``m g sin(theta) k / (1 + k)`` upslope. On a
    flat wall (``slope = 0``) the disk rests.

    The default radius 1.25 cm has the area of the default ellipse of
    `ellipse_on_slope`. Arguments as for `ellipse_on_slope`.

    Raises:
        ValueError: ``slope / 3`` above the friction coefficient (the disk slips).
    """
    material = preset_material() if material is None else material
    r = _positive("disk", "r", r)
    theta = math.atan(_non_negative("disk_on_slope", "slope", slope))
    pair = material.mix(wall_material)  # the grain-wall contact
    stiffness, friction = pair.normal_stiffness, pair.friction
    if slope / 3.0 > friction:
        raise ValueError(
            f"slope must be at most 3 times the friction coefficient {friction} for the "
            f"disk to roll without slipping, got {slope}"
        )
    mass, _ = mass_and_inertia(material.density, r, r)
    weight = mass * _positive("disk_on_slope", "gravity", gravity)
    d = r - weight * math.cos(theta) / stiffness
    m = (-math.sin(theta), math.cos(theta))
    k = r * r / (2.0 * d * d)
    spring = weight * math.sin(theta) * k / (1.0 + k)
    return _with_time_step(
        Scene(
            particles=[Disk(d * m[0], d * m[1], r)],
            walls=[Wall(point=(0.0, 0.0), normal=m, material=wall_material)],
            material=material,
            dt=1.0 if dt is None else dt,
            gravity=(0.0, -gravity),
            excitation=NoExcitation() if excitation is None else excitation,
            preloads=[
                Preload(0, 0, (spring * math.cos(theta), spring * math.sin(theta)), wall=True)
            ],
        ),
        dt,
    )


# --- time step ---------------------------------------------------------------------


def resolved_time_step(scene: Scene) -> float:
    """The largest 1, 2 or 5 x 10^k [s] within a tenth of the scene's damped critical step
    (`deem.checks.critical_time_step`, rounded by `deem.checks.round_down`), the limit
    below which the scene check finds the contact oscillation resolved. Builders use it
    when no ``dt`` is given."""
    from deem.checks import RESOLVED_FRACTION, critical_time_step, round_down

    return round_down(RESOLVED_FRACTION * critical_time_step(scene))


def _with_time_step(scene: Scene, dt: float | None) -> Scene:
    """``scene`` with ``dt``, or with `resolved_time_step` when ``dt`` is None."""
    return scene if dt is not None else scene.replace(dt=resolved_time_step(scene))


# --- grain size distributions ------------------------------------------------------

_MAX_DRAWS = 100  # rounds of redrawing a truncated distribution before giving up


def _truncated(draw, rng: np.random.Generator, n: int, low: float, high: float, what: str):
    """``n`` draws of ``draw(rng, k)`` inside [low, high], redrawing those outside."""
    out = np.empty(0)
    for _ in range(_MAX_DRAWS):
        batch = draw(rng, max(n - out.size, 16))
        out = np.concatenate([out, batch[(batch >= low) & (batch <= high)]])
        if out.size >= n:
            return out[:n]
    raise ValueError(f"{what}: the interval [{low}, {high}] holds too little of the distribution")


@dataclass(frozen=True)
class Uniform:
    """Uniform on [``low``, ``high``].

    >>> Uniform(0.01, 0.02).sample(np.random.default_rng(0), 3).round(4)
    array([0.0164, 0.0127, 0.0104])
    """

    low: float
    high: float

    def __post_init__(self) -> None:
        _non_negative("uniform", "low", self.low)
        if not (math.isfinite(_number("uniform", "high", self.high)) and self.high >= self.low):
            raise ValueError(
                f"uniform.high must be finite and >= low = {self.low}, got {self.high}"
            )

    def sample(self, rng: np.random.Generator, n: int) -> np.ndarray:
        """``n`` values."""
        return rng.uniform(self.low, self.high, n)


@dataclass(frozen=True)
class Normal:
    """Normal with ``mean`` and standard deviation ``std``, truncated to
    [``low``, ``high``] (values outside are drawn again).
    """

    mean: float
    std: float
    low: float = 0.0
    high: float = math.inf

    def __post_init__(self) -> None:
        _positive("normal", "mean", self.mean)
        _non_negative("normal", "std", self.std)
        _non_negative("normal", "low", self.low)
        if not self.high > self.low:
            raise ValueError(f"normal.high must be > low = {self.low}, got {self.high}")

    def sample(self, rng: np.random.Generator, n: int) -> np.ndarray:
        """``n`` values."""
        draw = lambda r, k: r.normal(self.mean, self.std, k)  # noqa: E731
        return _truncated(draw, rng, n, self.low, self.high, "normal")


@dataclass(frozen=True)
class LogNormal:
    """Log-normal: ``log(value)`` is normal with mean ``log(median)`` and standard
    deviation ``sigma``; truncated to [``low``, ``high``] (values outside are drawn
    again). Sieve curves of gravels are often close to it."""

    median: float
    sigma: float
    low: float = 0.0
    high: float = math.inf

    def __post_init__(self) -> None:
        _positive("lognormal", "median", self.median)
        _non_negative("lognormal", "sigma", self.sigma)
        _non_negative("lognormal", "low", self.low)
        if not self.high > self.low:
            raise ValueError(f"lognormal.high must be > low = {self.low}, got {self.high}")

    def sample(self, rng: np.random.Generator, n: int) -> np.ndarray:
        """``n`` values."""
        draw = lambda r, k: r.lognormal(math.log(self.median), self.sigma, k)  # noqa: E731
        return _truncated(draw, rng, n, self.low, self.high, "lognormal")


Distribution = Uniform | Normal | LogNormal | float | Sequence[float]


def _draw(name: str, value: Distribution, rng: np.random.Generator, n: int) -> np.ndarray:
    if isinstance(value, Uniform | Normal | LogNormal):
        return value.sample(rng, n)
    if isinstance(value, Real) and not isinstance(value, bool):
        return np.full(n, float(value))
    values = np.asarray(value, dtype=np.float64)
    if values.ndim != 1 or values.size != n:
        raise ValueError(f"grains.{name} must hold {n} values (one per grain), got {values.size}")
    return values


@dataclass(frozen=True)
class Grains:
    """What a pile is made of: the shape and the distributions of size and aspect ratio.

    Each of ``minor_axis`` and ``aspect_ratio`` is a distribution (`Uniform`, `Normal`,
    `LogNormal`), a number (every grain the same) or an explicit sequence of values,
    one per grain (then both explicit sequences must have the same length, and the
    pile is made of exactly these grains).

    Args:
        shape: ``"ellipse"`` or ``"disk"``.
        minor_axis: the full minor axis [m] (twice the minor semi-axis; a disk's
            diameter), the size a sieve sees and the one the paper's Figs. 9-10 plot.
        aspect_ratio: minor over major axis, in (0, 1] (the paper's definition); 1 for
            disks.

    >>> Grains("ellipse", Uniform(0.01, 0.02), Uniform(0.5, 0.9)).semi_axes(
    ...     2, np.random.default_rng(1)).round(4)
    array([[0.0136, 0.0076],
           [0.0111, 0.0098]])
    """

    shape: str
    minor_axis: Distribution
    aspect_ratio: Distribution = 1.0

    def __post_init__(self) -> None:
        if self.shape not in ("ellipse", "disk"):
            raise ValueError(f"grains.shape must be 'ellipse' or 'disk', got {self.shape!r}")
        if self.shape == "disk" and not (
            isinstance(self.aspect_ratio, Real) and self.aspect_ratio == 1.0
        ):
            raise ValueError(f"grains.aspect_ratio of disks must be 1, got {self.aspect_ratio!r}")
        for name in ("minor_axis", "aspect_ratio"):
            value = getattr(self, name)
            if isinstance(value, str) or not isinstance(
                value, Uniform | Normal | LogNormal | Real | Sequence | np.ndarray
            ):
                raise TypeError(
                    f"grains.{name} must be a distribution, a number or a sequence, got {value!r}"
                )
        sizes = {len(v) for v in (self.minor_axis, self.aspect_ratio) if isinstance(v, Sequence)}
        if len(sizes) > 1:
            raise ValueError(
                f"grains: explicit minor_axis and aspect_ratio differ in length, {sizes}"
            )

    @property
    def count(self) -> int | None:
        """The number of grains of an explicit list, None for distributions."""
        for v in (self.minor_axis, self.aspect_ratio):
            if isinstance(v, Sequence | np.ndarray):
                return len(v)
        return None

    def semi_axes(self, n: int, rng: np.random.Generator) -> np.ndarray:
        """``n`` grains' semi-axes [n, 2] (major, minor) [m]; disks have equal columns."""
        minor = 0.5 * _draw("minor_axis", self.minor_axis, rng, n)
        ratio = _draw("aspect_ratio", self.aspect_ratio, rng, n)
        if not np.all(np.isfinite(minor) & (minor > 0.0)):
            bad = minor[~(np.isfinite(minor) & (minor > 0.0))][0]
            raise ValueError(f"grains.minor_axis must be finite and > 0, got {2.0 * bad}")
        if not np.all((ratio > 0.0) & (ratio <= 1.0)):
            bad = ratio[~((ratio > 0.0) & (ratio <= 1.0))][0]
            raise ValueError(f"grains.aspect_ratio must be in (0, 1], got {bad}")
        return np.stack([minor / ratio, minor], axis=1)

    def particle(self, x: float, y: float, a: float, b: float, angle: float) -> Particle:
        """One grain of this shape (a disk takes ``b`` as its radius, angle 0)."""
        if self.shape == "disk":
            return Disk(x, y, b)
        return Ellipse(x, y, a, b, angle=angle)


# --- settling ----------------------------------------------------------------------

SETTLE_ENERGY = 1e-6
"""Default settling threshold: the kinetic energy of the free grains (translational plus
rotational) must stay below this fraction of ``sum m g L``, their potential energy for
a lift by the mean minor axis ``L``, at every record (every ``dt * 100``) of a 0.05 s
window. For 1.5 cm grains it is an rms speed of about 0.5 mm/s."""

_SETTLE_WINDOW = 0.05  # [s] simulated time over which the kinetic energy must stay low
_KINETIC_CHUNK = 5  # records per run between kinetic-damping checks (how late a peak is seen)


def settle(
    scene: Scene,
    *,
    energy: float = SETTLE_ENERGY,
    max_time: float = 10.0,
) -> Scene:
    """Run ``scene`` (without its shaking) until it comes to rest, and return the state.

    Settled means: the kinetic energy of the free grains stays below ``energy`` times
    ``sum m g L`` (see `SETTLE_ENERGY`) at every record of a 0.05 s window. On the way
    the velocities are set to zero whenever the kinetic energy has just passed a peak:
    kinetic damping, the velocity reset of dynamic relaxation (Cundall 1976; Barnes
    1999, Int. J. Space Struct. 14, 89-104), which takes a mode's energy out where its
    potential energy is lowest. This contact law barely damps rocking (neither dashpot
    moves in pure rolling), so without it a pile can hold a grain rocking for tens of
    seconds, or pass the window in a trough of a slow rocking, and which piles do
    depends on the last bits of the arithmetic. A reset leaves positions, angles and
    contact springs as they are, so the pile ends in a static state of the same law.
    The returned scene carries the contact history,
    and keeps the clock and the displacement references of ``scene`` advanced
    (`Scene.rezero` starts an experiment from it).

    Raises:
        RuntimeError: still moving after ``max_time`` seconds, naming the energy reached.
    """
    from deem.simulation import Simulation

    energy = _positive("settle", "energy", energy)
    max_time = _positive("settle", "max_time", max_time)
    excitation = scene.excitation
    sim = Simulation(scene.replace(excitation=NoExcitation()))
    flat = sim.scene.to_flat()
    semi = flat["semi_axes"]
    free = ~flat["bonded"]
    mass, _ = mass_and_inertia(flat["materials"][flat["material"], 0], semi[:, 0], semi[:, 1])
    g = math.hypot(*scene.gravity)
    size = float(2.0 * semi.min(axis=1).mean())
    limit = energy * float(mass[free].sum()) * g * size
    every = 100 * scene.dt
    per_window = max(1, round(_SETTLE_WINDOW / every))
    started = sim.time
    recent: list[float] = []  # the kinetic energy at the records of the last window
    span = _KINETIC_CHUNK * every
    while True:
        steps = sim.run(span, record_every=every, progress=False).steps
        steps = steps.filter(steps["time"] > sim.time - span + 0.5 * scene.dt)
        new = (steps["kinetic_translational"] + steps["kinetic_rotational"]).to_list()
        recent = (recent + new)[-per_window:]
        kinetic = max(recent)
        if len(recent) == per_window and kinetic < limit:
            return sim.state().replace(excitation=excitation)
        if sim.time - started >= max_time:
            raise RuntimeError(
                f"the scene did not settle in max_time = {max_time} s: kinetic energy "
                f"{kinetic:.3g} J/m, threshold {limit:.3g} J/m"
            )
        if len(new) > 1 and new[-1] < new[-2]:
            # Just past a peak of the kinetic energy: near the bottom of the potential.
            state = sim.state()
            at_rest = [dataclasses.replace(p, vx=0.0, vy=0.0, omega=0.0) for p in state.particles]
            sim = Simulation(state.replace(particles=at_rest, continuation=state.continuation))


# --- deposition --------------------------------------------------------------------

PACKING = 0.8
"""Solid fraction assumed when sizing a deposit (random 2D packings of frictional disks
and ellipses settle at 0.75-0.85); the deposit is checked, not trusted, afterwards."""

DEPOSITION_DAMPING = 0.3
"""Damping ratio of the normal and tangential dashpots during deposition, for a grain
of mean mass against a fixed body (restitution 0.37: a bounce keeps 14 % of its
energy, against about 30 % with the paper's 5 kg/s for a preset grain). More damping
also lowers the stable time step (the dashpot's limit falls like 1 / zeta): at 0.7 a
test pile settled in fewer steps but no sooner. The stiffnesses and the friction
stay the final material's, so a deposit settled with it is also a static state of the
final material: switching to it (and its lighter damping) disturbs nothing."""

DEPOSITION_STEP = 0.3
"""Time step of the deposition as a fraction of the critical step
(`deem.checks.critical_time_step`): the fall and the settling need stability, not
accuracy; the settled state is a static state whatever the step. The estimate is taken
on the stacked grains, which touch nothing yet, so it is that of a single contact; a
grain in the packing has several, which stiffens it: at 0.5 of the estimate before its
damping factor was corrected (12 Dec 2026; the corrected one is 0.57-0.76 of it for
these damping ratios) the disk deposit of `model_b` heated up numerically and never
settled, at 0.3 every deposit tried settled."""

BOTTOM_LAYER = 0.25
"""A grain belongs to the bottom layer, bonded to the base, when its lowest point is
less than this fraction of the deposit's mean minor axis above the floor (those touching it and
those all but touching it)."""


def _half_extents(semi: np.ndarray, angle: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Half-width and half-height [m] of grains with semi-axes [n, 2] at ``angle`` [n]."""
    c, s = np.cos(angle), np.sin(angle)
    a, b = semi[:, 0], semi[:, 1]
    return np.hypot(a * c, b * s), np.hypot(a * s, b * c)


def deposition_material(material: Material, mass: float) -> Material:
    """``material`` with its dashpots raised to the damping ratio `DEPOSITION_DAMPING`
    for a grain of mass ``mass`` [kg] (``c = 2 zeta sqrt(k m)``); never lowered."""
    normal = 2.0 * DEPOSITION_DAMPING * math.sqrt(material.normal_stiffness * mass)
    tangential = 2.0 * DEPOSITION_DAMPING * math.sqrt(material.tangential_stiffness * mass)
    return dataclasses.replace(
        material,
        normal_damping=max(material.normal_damping, normal),
        tangential_damping=max(material.tangential_damping, tangential),
    )


def deposit(
    grains: Grains,
    *,
    width: float,
    depth: float,
    material: Material | None = None,
    dt: float | None = None,
    energy: float = SETTLE_ENERGY,
    max_time: float = 10.0,
    seed: int = 0,
) -> Scene:
    """Grains deposited under gravity into a box until settled.

    The box is the floor ``y = 0`` and two walls at ``x = -width/2`` and ``width/2``.
    Grains are drawn from ``grains`` until their area fills the box to ``depth`` at the
    solid fraction `PACKING` (an explicit list is used whole), turned at random with
    their major axes within 45 degrees of the horizontal, and stacked without overlap in
    rows just above the floor (a loose shelf packing, solid fraction about 0.6, so that
    no grain falls far). They settle with the dashpots
    of `deposition_material` (the same stiffnesses and friction as ``material``) until
    still (`settle`), and the state is carried, contact history included, into
    ``material`` and settled again.

    Args:
        grains: what the deposit is made of.
        width: inner width of the box [m].
        depth: depth the deposit should reach [m] (about; the grains are drawn to fill it).
        material: of the grains and the walls; default `preset_material`.
        dt: time step [s]; None: `DEPOSITION_STEP` of the critical step while the
            grains fall and settle, and `resolved_time_step` for the returned scene.
        energy: settling threshold (`SETTLE_ENERGY`).
        max_time: the longest settling allowed [s], per stage.
        seed: of the random sizes, shapes and orientations.

    Returns:
        The settled deposit at rest, clock at zero, with its contact history.

    Raises:
        ValueError: a grain wider than the box.
        RuntimeError: the deposit did not settle (see `settle`).
    """
    material = preset_material() if material is None else material
    scene = settle(
        _stacked(grains, width, depth, material, dt, seed), energy=energy, max_time=max_time
    )
    scene = settle(scene.replace(material=material), energy=energy, max_time=max_time)
    return _with_time_step(scene.rezero(), dt)


def _stacked(
    grains: Grains,
    width: float,
    depth: float,
    material: Material,
    dt: float | None,
    seed: int,
) -> Scene:
    """The deposit before it falls: grains in a box in rows, with the deposition
    material (see `deposit`)."""
    width, depth = _positive("deposit", "width", width), _positive("deposit", "depth", depth)
    rng = np.random.default_rng(seed)
    if grains.count is not None:
        semi = grains.semi_axes(grains.count, rng)
    else:
        # Draw in batches until the grains' area fills the box to the depth.
        target = PACKING * width * depth
        parts: list[np.ndarray] = []
        area = 0.0
        while area < target:
            part = grains.semi_axes(64, rng)
            area += float(np.pi * (part[:, 0] * part[:, 1]).sum())
            parts.append(part)
        semi = np.concatenate(parts)
        cumulative = np.cumsum(np.pi * semi[:, 0] * semi[:, 1])
        semi = semi[: int(np.searchsorted(cumulative, target)) + 1]
    n = semi.shape[0]
    tilt = 0.25 * np.pi  # major axes within 45 degrees of the horizontal
    angle = rng.uniform(-tilt, tilt, n) if grains.shape == "ellipse" else np.zeros(n)
    half_w, half_h = _half_extents(semi, angle)
    gap = 0.05 * float(semi[:, 1].mean())
    if 2.0 * half_w.max() + 2.0 * gap > width:
        raise ValueError(
            f"deposit.width must exceed the widest grain {2 * half_w.max()}, got {width}"
        )
    # Shelf packing: left to right along a row, a new row above the tallest grain.
    particles: list[Particle] = []
    x, row, row_height = -0.5 * width + gap, gap, 0.0
    for k in range(n):
        if x + 2.0 * half_w[k] + gap > 0.5 * width:
            x, row, row_height = -0.5 * width + gap, row + row_height + gap, 0.0
        particles.append(
            grains.particle(x + half_w[k], row + half_h[k], semi[k, 0], semi[k, 1], angle[k])
        )
        x += 2.0 * half_w[k] + gap
        row_height = max(row_height, 2.0 * half_h[k])
    mean_mass = material.density * float(np.pi * (semi[:, 0] * semi[:, 1]).mean())
    walls = [
        Wall(point=(0.0, 0.0), normal=(0.0, 1.0)),
        Wall(point=(-0.5 * width, 0.0), normal=(1.0, 0.0)),
        Wall(point=(0.5 * width, 0.0), normal=(-1.0, 0.0)),
    ]
    scene = Scene(
        particles=particles,
        walls=walls,
        material=deposition_material(material, mean_mass),
        dt=1.0 if dt is None else dt,
    )
    if dt is not None:
        return scene
    from deem.checks import critical_time_step

    return scene.replace(dt=DEPOSITION_STEP * critical_time_step(scene))


# --- embankments -------------------------------------------------------------------


def _inside(scene: Scene, height: float, run: float, top_width: float) -> np.ndarray:
    """Mask [n] of grains whose centers lie in the trapezoid ``0 <= y <= height``,
    ``|x| <= top_width / 2 + run (height - y)`` (``run`` per unit rise)."""
    xy = scene.to_flat()["position"]
    x, y = xy[:, 0], xy[:, 1]
    return (y <= height) & (np.abs(x) <= 0.5 * top_width + run * (height - y))


EMBANKMENT_SETTLE_TIME = 30.0
"""Default longest settling of each stage of `embankment` [s]. Most trimmed piles settle
in 1-2 s, but in some a pair of grains inside the pile rocks in its pocket, the two
counter-rotating and rolling on each other and on their neighbours: rolling without
slip works the dashpots hardly at all, and the pair's kinetic energy decays with an
e-folding time of 5-7 s. Model A's seeds 1 and 3 (one such pair each, 4-13 mm/s, with
98-99 % of the kinetic energy) settled after 13 and 20 s of the trimmed pile's stage,
and not in 10 s (docs/sweeps.md); `settle`'s kinetic damping now stops such a pair."""


def embankment(
    grains: Grains,
    *,
    height: float,
    slope: float = 0.5,
    count: int | None = None,
    top_width: float | None = None,
    material: Material | None = None,
    dt: float | None = None,
    energy: float = SETTLE_ENERGY,
    max_time: float = EMBANKMENT_SETTLE_TIME,
    seed: int = 0,
) -> Scene:
    """An embankment: grains deposited into a box, trimmed to a trapezoid, the bottom
    layer bonded to the base, settled.

    1. Grains are deposited (as in `deposit`, with the deposition dashpots) into a box
       as wide as the embankment's base plus two of the largest grains on each side,
       to ``height`` plus two mean minor axes, and settle roughly (kinetic energy below
       ``100 * energy``: the trimming disturbs the state anyway).
    2. The bottom layer (`BOTTOM_LAYER`) is bonded to the base across the whole box,
       a rough base that reaches beyond the toes to the box walls.
    3. Trimming removes every grain but the bonded ones and those whose centers lie
       inside the trapezoid of ``height``, side slopes of gradient ``slope`` and
       top width ``top_width``, centred on ``x = 0``; surface grains stick out of it by
       up to their half-size.
    4. The state, contact history included, settles with the deposition dashpots, then
       with ``material`` (`settle`, threshold ``energy``), and the clock and the
       displacement references are set to zero.

    The box walls stay: a grain rolling off the slope onto a smooth floor would roll
    on forever (pure rolling is undamped, DESIGN.md section 3); the rough base and the
    walls stop it. Give either ``top_width``, or ``count``: then the top width is fitted
    so that the scene holds exactly ``count`` grains (the bonded base included).

    Args:
        grains: what the embankment is made of.
        height: height of the trapezoid the grain centers fill [m].
        slope: gradient of the side slopes, rise over run (0.5 for the paper's 1:2).
        count: the number of grains wanted.
        top_width: width of the crest [m].
        material: of the grains and the walls; default `preset_material`.
        dt: time step [s]; None: as for `deposit`.
        energy: settling threshold (`SETTLE_ENERGY`).
        max_time: the longest settling allowed per stage [s] (`EMBANKMENT_SETTLE_TIME`).
        seed: of the deposit (`deposit`).

    Raises:
        ValueError: neither or both of ``count`` and ``top_width``; a ``count`` too
            small to reach the height or larger than the deposit holds; an explicit
            list of grains too short to reach the height.
        RuntimeError: a stage did not settle.
    """
    material = preset_material() if material is None else material
    height, slope = (
        _positive("embankment", "height", height),
        _positive("embankment", "slope", slope),
    )
    run = 1.0 / slope
    if (count is None) == (top_width is None):
        raise ValueError("embankment needs either count or top_width, not both or neither")
    rng = np.random.default_rng(seed)
    probe = grains.semi_axes(grains.count or 4096, rng)
    mean_area = float(np.pi * (probe[:, 0] * probe[:, 1]).mean())
    largest = float(2.0 * probe[:, 0].max())
    if count is not None:
        if isinstance(count, bool) or not isinstance(count, int) or count < 1:
            raise ValueError(f"embankment.count must be an integer >= 1, got {count!r}")
        estimate = count * mean_area / (PACKING * height) - run * height
        if estimate < 0.0:
            raise ValueError(
                f"embankment.count must be at least about "
                f"{math.ceil(PACKING * run * height**2 / mean_area)} to fill a "
                f"{height} m high embankment with slopes {slope} (a triangle), got {count}"
            )
        base = estimate + 2.0 * run * height
    else:
        top_width = _non_negative("embankment", "top_width", top_width)
        base = top_width + 2.0 * run * height
    size = 2.0 * float(probe[:, 1].mean())
    box = settle(
        _stacked(grains, base + 4.0 * largest, height + 2.0 * size, material, dt, seed),
        energy=100.0 * energy,
        max_time=max_time,
    )
    flat = box.to_flat()
    xy = flat["position"]
    if xy[:, 1].max() < height:
        raise ValueError(
            f"embankment.height = {height} m is above the deposit, whose highest center "
            f"lies at {xy[:, 1].max():.3g} m: give more grains"
        )
    _, half_h = _half_extents(flat["semi_axes"], flat["angle"])
    bottom = xy[:, 1] - half_h < BOTTOM_LAYER * 2.0 * float(flat["semi_axes"][:, 1].mean())
    if count is not None:
        # A grain above the base is inside for every top width >= need[k]: take the
        # top width between the last one needed and the next.
        below = ~bottom & (xy[:, 1] <= height)
        need = np.sort(2.0 * (np.abs(xy[below, 0]) - run * (height - xy[below, 1])))
        wanted = count - int(bottom.sum())
        if not 0 < wanted < need.size:
            raise ValueError(
                f"embankment.count = {count} must lie between the {int(bottom.sum())} "
                f"grains of the base and the {int(bottom.sum()) + need.size} of the deposit"
            )
        top_width = float(0.5 * (need[wanted - 1] + need[wanted]))
        if top_width < 0.0:
            raise ValueError(
                f"embankment.count = {count} is too few to reach {height} m with slopes "
                f"{slope}: the fitted top width is {top_width:.3g} m"
            )
    scene = box.bond(bottom)
    scene = scene.remove(~(bottom | _inside(scene, height, run, top_width)))
    scene = settle(scene, energy=energy, max_time=max_time)
    scene = settle(scene.replace(material=material), energy=energy, max_time=max_time)
    return _with_time_step(scene.rezero(), dt)


# --- the paper's models ------------------------------------------------------------

MODEL_HEIGHT = 0.25
"""Height of the paper's embankments [m] ("about 25 cm")."""

MODEL_SLOPE = 0.5
"""Their side slopes, 1:2 (rise over run)."""

MODEL_COUNT = 500
"""Grains per model (bonded bottom layer included)."""

MODEL_A_GRAINS = Grains("ellipse", minor_axis=Uniform(0.010, 0.020), aspect_ratio=Uniform(0.5, 0.9))
"""Model A's grains. The paper's Figs. 9 and 11 (the distributions) are not in its text.
Minor axes uniform on 1-2 cm: 500 grains of that size fill a 25 cm embankment with 1:2
slopes (the paper's numbers) with a crest of about 19 cm, where much smaller grains
would not reach the height and much larger ones would leave fewer than ten grains
across the crest. Aspect ratios (minor/major) uniform on 0.5-0.9 around the paper's
single-grain 2:3, the range of crushed glass and gravel; the mean grain area is
2.7 cm^2."""

MODEL_B_GRAINS = Grains("disk", minor_axis=Uniform(0.0125, 0.024))
"""Model B's grains: disk diameters uniform on 1.25-2.4 cm (Fig. 10 is not in the
paper's text), chosen so that the mean grain area (2.7 cm^2) equals model A's: the two
embankments then have the same size and grain count and differ in grain shape only."""


def model_a(seed: int = 0, **options: object) -> Scene:
    """The paper's model A: 500 ellipses (`MODEL_A_GRAINS`) in a 25 cm embankment with
    1:2 slopes, bottom layer bonded, settled, in `preset_material` (whose density says
    why not the printed one). ``options`` go to `embankment` (e.g. ``material``).

    About 1100 grains are deposited and trimmed to 500 (about 65 of them the bonded
    base); the build takes 14-16 s for seeds 0 and 1 (12 Dec 2026, idle machine), so build
    it once and `Scene.save` it. Some seeds hold a slowly decaying rocking pair of
    grains, which the kinetic damping of `settle` stops (seeds 1 and 3). Its time step is
    `resolved_time_step`, 5e-6 s for seeds 0 and 1 and 2e-6 s for seed 3 (a tenth of the
    damped critical step, 4.4e-5 .. 5.2e-5 s, set by an elongated grain in several contacts;
    `deem.checks.critical_time_step`). ``scene.check()`` finds no error; it warns that a
    few force-chain contacts start at several times the mean static overlap (about
    0.1 mm against a mean of 0.05 mm): they carry their share of the weight, held by
    their contact history, and launch nothing."""
    return embankment(
        MODEL_A_GRAINS,
        height=MODEL_HEIGHT,
        slope=MODEL_SLOPE,
        count=MODEL_COUNT,
        seed=seed,
        **options,  # type: ignore[arg-type]
    )


def model_b(seed: int = 0, **options: object) -> Scene:
    """The paper's model B: 500 disks (`MODEL_B_GRAINS`), otherwise as `model_a`.

    About 1060 disks are deposited; the build takes about 7 s on two busy cores (the
    deposition about 3.5 s); time step 1e-5 s for seed 0 (a tenth of the damped
    critical step 1.32e-4 s, set by a disk in five contacts)."""
    return embankment(
        MODEL_B_GRAINS,
        height=MODEL_HEIGHT,
        slope=MODEL_SLOPE,
        count=MODEL_COUNT,
        seed=seed,
        **options,  # type: ignore[arg-type]
    )
