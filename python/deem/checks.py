"""The scene check of DESIGN.md section 5: what makes a run wrong before it starts.

`check(scene)` returns `Finding` s, most severe first. An ``error`` makes the run
meaningless (an unstable step, grains behind walls or deeply inside each other) and
`deem.Simulation` refuses it; a ``warning`` is a physical problem worth a decision (the
paper's Table 1 triggers some); a ``note`` states the numbers behind a passed check.
Estimates are vectorised numpy over the flat arrays of `Scene.to_flat`; overlaps come
from the kernel's own contact geometry (`deem.geometry`).
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass
from numbers import Real
from typing import TYPE_CHECKING

import numpy as np

from deem import geometry, theory
from deem.scenario import mass_and_inertia, mix_rows

if TYPE_CHECKING:
    from deem.scenario import Scene

SEVERITIES = ("error", "warning", "note")

# Steps per contact oscillation below which contact forces are poorly resolved:
# omega dt > 0.2, i.e. dt above a tenth of the critical step 2/omega.
RESOLVED_FRACTION = 0.1
# A base-excited oscillator amplifies the base motion by 1 / (1 - (f/f1)^2): 12 % at
# f = f1/3, where we start to warn.
RESONANCE_FRACTION = 1.0 / 3.0
# Expected static overlap, as a fraction of the mean minor semi-axis, worth a warning.
STATIC_OVERLAP_FRACTION = 0.05
# Initial overlaps worth a warning: beyond this fraction of the pair's smallest
# semi-axis and beyond twice the expected static overlap (rest states are fine).
INITIAL_OVERLAP_FRACTION = 0.01


@dataclass(frozen=True)
class Finding:
    """One result of the scene check.

    Args:
        severity: ``"error"`` (refused by `deem.Simulation`), ``"warning"`` or ``"note"``.
        topic: what was checked: ``time_step``, ``frequency``, ``static_overlap``,
            ``initial_overlap``, ``outside_walls``, ``preload``, ``free_particles``,
            ``accuracy``.
        message: a sentence with the numbers.
    """

    severity: str
    topic: str
    message: str

    def __str__(self) -> str:
        return f"{self.severity}: {self.topic}: {self.message}"


def check(scene: Scene) -> list[Finding]:
    """All findings for ``scene``, errors first."""
    grains = _Grains(scene)
    findings = _outside_walls(grains)
    if not grains.free.any():
        findings.append(
            Finding("warning", "free_particles", "every particle is bonded: nothing moves")
        )
    else:
        findings += _time_step(grains)
        findings += _frequency(grains)
        findings += _accuracy(grains)
    findings += _static_overlap(grains)
    findings += _initial_overlaps(grains)
    return sorted(findings, key=lambda f: SEVERITIES.index(f.severity))


class _Grains:
    """The arrays the checks need, from the scene's flat dict."""

    def __init__(self, scene: Scene) -> None:
        flat = scene.to_flat()
        self.scene = scene
        self.n = len(scene.particles)
        self.position = flat["position"]
        self.a = flat["semi_axes"][:, 0]
        self.b = flat["semi_axes"][:, 1]
        self.angle = flat["angle"]
        self.ellipse = flat["shape"] == 1
        self.free = ~flat["bonded"]
        materials = flat["materials"]
        mat = flat["material"]
        self.mass, self.inertia = mass_and_inertia(materials[mat, 0], self.a, self.b)
        # Pair parameters mix the two sides (`mix_rows`): bound them by pairing each grain
        # with the stiffest material in use.
        used = np.union1d(mat, flat["wall_material"])
        self.pair = mix_rows(materials[mat], materials[used].max(axis=0))
        self.normal_stiffness = self.pair[:, 1]
        self.tangential_stiffness = self.pair[:, 2]
        self.normal_damping = self.pair[:, 3]
        self.tangential_damping = self.pair[:, 4]
        self.wall_point = flat["wall_point"]
        self.wall_normal = flat["wall_normal"]
        self.preload_pairs = list(zip(flat["history_i"].tolist(), flat["history_j"].tolist()))
        gravity = np.asarray(scene.gravity)
        self.g = float(np.hypot(*gravity))
        self.up = -gravity / self.g if self.g > 0.0 else np.array([0.0, 1.0])
        self._contacts: tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray] | None = None

    def support(self, k: np.ndarray | slice, u: np.ndarray) -> np.ndarray:
        """Support function ``h_k(u)`` of grains ``k`` along unit vectors ``u`` [..., 2]."""
        c, s = np.cos(self.angle[k]), np.sin(self.angle[k])
        along = u[..., 0] * c + u[..., 1] * s
        across = -u[..., 0] * s + u[..., 1] * c
        return np.sqrt((self.a[k] * along) ** 2 + (self.b[k] * across) ** 2)

    def contacts(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """``(i, j, status, overlap)`` of every pair the kernel tests at the start
        (`contacts`; ``j >= n`` names wall ``j - n``), computed once."""
        if self._contacts is None:
            radius = np.maximum(self.a, self.b)
            i, j = candidate_pairs(self.position, radius)
            tested = self.free[i] | self.free[j]  # two bonded grains are never tested
            i, j = i[tested], j[tested]
            # Free grains against every wall (bonded ones never are).
            free = np.flatnonzero(self.free)
            walls = np.arange(len(self.wall_point))
            i = np.concatenate([i, np.tile(free, walls.size)])
            j = np.concatenate([j, np.repeat(self.n + walls, free.size)])
            self._contacts = (i, j, *contacts(self, i, j))
        return self._contacts

    @functools.cached_property
    def stability(self) -> tuple[float, float, int, float]:
        """`_stability` of these grains, computed once for all the findings."""
        return _stability(self)

    def layers(self) -> tuple[int, float]:
        """Grain layers stacked along gravity, and the mean grain height along it."""
        h = self.support(slice(None), np.broadcast_to(self.up, (self.n, 2)))
        heights = self.position @ self.up
        extent = float((heights + h).max() - (heights - h).min())
        mean_height = float(2.0 * h.mean())
        return max(1, round(extent / mean_height)), mean_height


def _fmt(value: float) -> str:
    return f"{value:.3g}"


def critical_time_step(scene: Scene, damped: bool = True) -> float:
    """Estimated critical time step [s] of ``scene`` (see `_stability`): with its
    dashpots (``damped``, the step the check resolves and warns at), or the undamped
    bound ``2/omega`` beyond which the check refuses the scene."""
    critical, undamped, _, _ = _Grains(scene).stability
    return critical if damped else undamped


def _stability(grains: _Grains) -> tuple[float, float, int, float]:
    """Critical step with damping, the undamped bound ``2/omega``, the grain that sets
    them, and the damping ratio of its mode.

    Linearised, a contact is a spring ``k_n`` along the normal ``n`` and ``k_t`` along
    the tangent ``t`` at the contact point ``r`` (from the grain's center), and the
    point moves by ``v + omega x r``. Against a fixed body the squared frequencies are
    the eigenvalues of ``S = K^1/2 Q K^1/2``, ``K = diag(k_n, k_t)``, ``Q = G M^-1 G^T``
    with ``G = [(n, r x n), (t, r x t)]``: ``q_nn = 1/m + (r x n)^2/I``,
    ``q_tt = 1/m + (r . n)^2/I``, ``q_nt = (r x n)(r . n)/I``. For a disk ``r x n = 0``
    and this gives ``max(k_n/m, 3 k_t/m)``; an elongated ellipse adds the lever arm of
    the normal force (up to ``a - b``), the rotational mode that makes it the tight one.
    The largest over the boundary is the grain's ``lambda``.

    Several contacts stiffen a grain. Split each grain's mass equally among its ``z``
    contacts: a contact then sees masses ``m/z``, and the largest frequency of the whole
    assembly is at most the largest of a single contact's (Irons' element eigenvalue
    bound; Hughes, The Finite Element Method, 2000, section 9.2):
    ``omega^2 <= z_i lambda_i + z_j lambda_j`` (the second term for a free grain only).
    ``z`` counts the contacts the scene starts with (`contacts`, at least 1), and the
    bound is never below two free grains in single contact, ``lambda_1 + lambda_2``. A
    scene that packs later (a deposit starting loose) stiffens beyond it (see
    docs/robustness.md).

    Damping lowers the limit to ``2/omega (sqrt(1 + 4 zeta^2) - 2 zeta)``: deem's
    dashpots read the predicted end-of-step velocity ``v(t) + dt a(t)`` (which keeps the
    step second order; rust/src/world/pairs.rs), and for the damped oscillator
    ``x'' = -omega^2 x - 2 zeta omega x'`` that velocity Verlet's characteristic
    polynomial ``r^3 + (w^2 + 3 w zeta - 2) r^2 + (1 - 4 w zeta) r + w zeta``
    (``w = omega dt``) has its root ``r = -1`` at ``w^2 + 8 w zeta = 4``. Central
    differences with the lagged velocity allow ``2/omega (sqrt(1 + zeta^2) - zeta)``
    (Belytschko, Liu & Moran, Nonlinear Finite Elements, 2000, section 6.3): the
    predicted velocity doubles damping's effect on the limit, and an over-damped mode
    needs ``2 zeta omega dt < 1`` where central differences allow 2. Such a mode does not
    blow up: the Coulomb cap bounds the tangential forces, and the grains jitter and spin
    instead, so a pile never comes to rest (rust/tests/stability.rs measures the limit).
    ``zeta`` is the larger of the normal and tangential dashpots' ratios at the
    single-contact frequency ``sqrt(lambda_1 + lambda_2)``, not at the packing's.
    Measured (docs/robustness.md): a clamped disk's limit is this to 3 % for damping
    ratios 0 to 3; the step bench's tile and model A jitter beyond it and stay at rest
    below it (model A: at rest at 0.99 of it, a burst of jitter at 1.99). Blow-up
    (benchmarks/stability.py, with the earlier factor) comes later, at 0.82 to 5.6 times
    the estimate: below 1 only for undamped grains bouncing on a floor (the integration
    error at a contact's entry pumps energy in). So the check warns beyond this damped
    step and refuses only beyond the undamped ``2/omega``.
    """
    free = np.flatnonzero(grains.free)
    s = np.linspace(0.0, 0.5 * np.pi, 33)[:, None]  # the quarter suffices by symmetry
    a, b = grains.a[free], grains.b[free]
    m, inertia = grains.mass[free], grains.inertia[free]
    kn, kt = grains.normal_stiffness[free], grains.tangential_stiffness[free]
    rx, ry = a * np.cos(s), b * np.sin(s)
    nx, ny = np.cos(s) / a, np.sin(s) / b
    norm = np.hypot(nx, ny)
    nx, ny = nx / norm, ny / norm
    cross, dot = rx * ny - ry * nx, rx * nx + ry * ny
    q_nn = 1.0 / m + cross**2 / inertia
    q_tt = 1.0 / m + dot**2 / inertia
    q_nt = cross * dot / inertia
    trace = kn * q_nn + kt * q_tt
    det = kn * kt * (q_nn * q_tt - q_nt**2)
    lam = (0.5 * (trace + np.sqrt(np.maximum(trace**2 - 4.0 * det, 0.0)))).max(axis=0)
    # Contacts per grain, and the largest z_i lambda_i + z_j lambda_j over the contacts.
    i, j, status, _ = grains.contacts()
    touching = status == geometry.TOUCHING
    z = np.bincount(i[touching], minlength=grains.n) + np.bincount(
        j[touching & (j < grains.n)], minlength=grains.n
    )
    z = np.maximum(z, 1).astype(float)
    per_grain = np.zeros(grains.n)
    per_grain[free] = lam
    load = z * per_grain
    order = np.argsort(lam)[::-1]
    omega2 = single = lam[order[0]] + (lam[order[1]] if free.size > 1 else 0.0)
    worst = free[order[0]]
    if touching.any():
        ci, cj = i[touching], j[touching]
        other = np.where(cj < grains.n, load[np.minimum(cj, grains.n - 1)], 0.0)
        bound = load[ci] + other
        k = int(bound.argmax())
        if bound[k] > omega2:
            omega2 = float(bound[k])
            worst = ci[k] if load[ci[k]] >= other[k] else cj[k]
    w = int(np.searchsorted(free, worst))
    omega = math.sqrt(single)
    zeta = max(
        grains.normal_damping[worst] * omega / (2.0 * kn[w]),
        grains.tangential_damping[worst] * omega / (2.0 * kt[w]) if kt[w] else 0.0,
    )
    undamped = theory.critical_time_step(kn[w] / omega2, kn[w])
    damped = undamped * (math.sqrt(1.0 + 4.0 * zeta**2) - 2.0 * zeta)
    return damped, undamped, int(worst), zeta


def _time_step(grains: _Grains) -> list[Finding]:
    """dt against the critical step of the stiffest, lightest contact, rotation included."""
    critical, undamped, worst, zeta = grains.stability
    m, a, b = grains.mass[worst], grains.a[worst], grains.b[worst]
    dt = grains.scene.dt
    where = (
        f"particle {worst} ({_fmt(m)} kg, semi-axes {_fmt(a)} x {_fmt(b)} m, "
        f"damping ratio {zeta:.2f})"
    )
    if dt > undamped:
        return [
            Finding(
                "error",
                "time_step",
                f"dt = {_fmt(dt)} s exceeds the undamped critical step 2/omega = "
                f"{_fmt(undamped)} s of the stiffest contact of {where}: the integration "
                f"blows up; use dt <= {_fmt(RESOLVED_FRACTION * critical)} s",
            )
        ]
    if dt > critical:
        return [
            Finding(
                "warning",
                "time_step",
                f"dt = {_fmt(dt)} s exceeds the critical step {_fmt(critical)} s of {where} "
                f"(2/omega = {_fmt(undamped)} s lowered by the dashpots): the damped modes "
                "are unstable, grains jitter and a pile never comes to rest, or it blows up "
                f"(docs/robustness.md); use dt <= {_fmt(RESOLVED_FRACTION * critical)} s",
            )
        ]
    if dt > RESOLVED_FRACTION * critical:
        return [
            Finding(
                "warning",
                "time_step",
                f"dt = {_fmt(dt)} s is {dt / critical:.2f} of the critical step "
                f"{_fmt(critical)} s of {where}: fewer than "
                f"{int(math.pi / RESOLVED_FRACTION)} steps per contact oscillation, and contacts "
                "that form later stiffen the grains further; use dt <= "
                f"{_fmt(RESOLVED_FRACTION * critical)} s",
            )
        ]
    return [
        Finding(
            "note",
            "time_step",
            f"dt = {_fmt(dt)} s is {dt / critical:.2g} of the critical step "
            f"{_fmt(critical)} s ({where})",
        )
    ]


# The time-step error model of docs/accuracy.md (benchmarks/work_precision.py): the
# relative error of tracked quantities (a grain's displacement and rotation, a pile's
# U_ov, Phi_ov and dilation) over the first 0.5-1.5 s of shaking, against a run at a
# much smaller step, is at most about ACCURACY_CONSTANT * dt / dt_crit. First order:
# contacts that open and close (impacts, rolling, rattling grains) cost O(dt) per event.
# The largest measured constant was 0.071 (the rolling, bouncing ellipse); contacts that
# stay closed (rocking) converge at second order, 0.67 (dt / dt_crit)^2, below this for
# dt <= 0.15 dt_crit.
ACCURACY_CONSTANT = 0.1


def expected_error(scene: Scene) -> float:
    """Expected relative error [-] of displacements, rotations and dilation at the
    scene's ``dt``: ``ACCURACY_CONSTANT * dt / critical_time_step(scene)``, the error
    model measured in docs/accuracy.md. A chaotic assembly (a pile shaken for seconds)
    diverges grain by grain whatever the step; this is the error before it does."""
    return ACCURACY_CONSTANT * scene.dt / critical_time_step(scene)


def round_down(value: float) -> float:
    """The largest 1, 2 or 5 x 10^k at or below ``value`` (> 0).

    >>> round_down(3.7e-5)
    2e-05
    """
    exponent = math.floor(math.log10(value))
    # The decimal literal, so that 5e-06 comes out as such and not as 5 * 1e-06.
    steps = (float(f"{m}e{exponent}") for m in (1, 2, 5))
    return max(step for step in steps if step <= value * (1 + 1e-12))


def time_step_for(scene: Scene, error: float = 1e-3) -> float:
    """The time step [s] for a relative error ``error`` of displacements, rotations and
    dilation (`expected_error`), rounded down to 1, 2 or 5 x 10^k, and never above the
    resolved limit ``RESOLVED_FRACTION`` of the critical step that the check asks for.

    Raises:
        ValueError: ``error`` is not a finite number > 0.

    >>> import deem
    >>> scene = deem.builders.ellipse_on_slope(material=deem.Material.konagai1996(), dt=1e-4)
    >>> time_step_for(scene, error=1e-3)
    0.0002
    """
    if isinstance(error, bool) or not isinstance(error, Real) or not 0.0 < error < math.inf:
        raise ValueError(f"time_step_for.error must be a finite number > 0, got {error!r}")
    return _advised(critical_time_step(scene), float(error))


def _advised(critical: float, error: float) -> float:
    """`time_step_for` given the critical step [s]."""
    return round_down(min(error / ACCURACY_CONSTANT, RESOLVED_FRACTION) * critical)


def _accuracy(grains: _Grains) -> list[Finding]:
    """The expected error at the scene's dt, and the dt for 1e-3 (`time_step_for`)."""
    dt, critical = grains.scene.dt, grains.stability[0]
    error = ACCURACY_CONSTANT * dt / critical
    better = _advised(critical, 1e-3)
    return [
        Finding(
            "note",
            "accuracy",
            f"dt = {_fmt(dt)} s ({dt / critical:.2g} of the critical step): expected "
            f"relative error of displacements, rotations and dilation about {error:.1g} "
            f"(first order in dt; docs/accuracy.md); dt = {_fmt(better)} s for 1e-3 "
            "(deem.checks.time_step_for)",
        )
    ]


def _frequency(grains: _Grains) -> list[Finding]:
    """The excitation frequency against the lowest natural frequency of the assembly.

    A grain of mass m on a fixed contact vibrates at ``f_c = sqrt(k_n/m) / (2 pi)``; a
    column of N such grains (fixed base, free top) has its lowest mode at
    ``f_1 = 2 f_c sin(pi / (2 (2N + 1)))``. The heaviest free grain and the number of
    layers along gravity give the estimate.
    """
    frequency = grains.scene.excitation.frequency
    if frequency is None:
        return []
    free = np.flatnonzero(grains.free)
    heavy = free[np.argmax(grains.mass[free])]
    contact = math.sqrt(grains.normal_stiffness[heavy] / grains.mass[heavy]) / (2.0 * math.pi)
    layers, _ = grains.layers()
    lowest = 2.0 * contact * math.sin(math.pi / (2.0 * (2 * layers + 1)))
    numbers = (
        f"the lowest natural frequency of the assembly is about {_fmt(lowest)} Hz "
        f"(contact frequency {_fmt(contact)} Hz of the heaviest free grain, "
        f"{_fmt(grains.mass[heavy])} kg, {layers} layer{'s' if layers > 1 else ''})"
    )
    if frequency > RESONANCE_FRACTION * lowest:
        return [
            Finding(
                "warning",
                "frequency",
                f"the excitation at {_fmt(frequency)} Hz is not far below resonance: "
                f"{numbers}; the grains bounce on their contact springs instead of "
                "following the base (stiffer contacts or lighter grains raise it)",
            )
        ]
    return [Finding("note", "frequency", f"excitation at {_fmt(frequency)} Hz; {numbers}")]


def _expected_static_overlap(grains: _Grains) -> float:
    """Overlap [m] at the bottom of a column of the scene's layers: ``N m g / k_n``."""
    if grains.g == 0.0:
        return 0.0
    layers, _ = grains.layers()
    return float(layers * grains.mass.mean() * grains.g / grains.normal_stiffness.mean())


def _static_overlap(grains: _Grains) -> list[Finding]:
    overlap = _expected_static_overlap(grains)
    if overlap == 0.0:
        return []
    minor = float(np.minimum(grains.a, grains.b).mean())
    layers, _ = grains.layers()
    text = (
        f"the weight of {layers} layer{'s' if layers > 1 else ''} presses the bottom "
        f"contacts by about {_fmt(overlap)} m, {overlap / minor:.2g} of the mean minor "
        f"semi-axis {_fmt(minor)} m"
    )
    if overlap > STATIC_OVERLAP_FRACTION * minor:
        return [
            Finding(
                "warning",
                "static_overlap",
                f"{text}: the grains sink into each other (stiffer contacts or lighter "
                "grains reduce it)",
            )
        ]
    return [Finding("note", "static_overlap", text)]


def _outside_walls(grains: _Grains) -> list[Finding]:
    findings = []
    for w, (point, normal) in enumerate(zip(grains.wall_point, grains.wall_normal)):
        behind = np.flatnonzero((grains.position - point) @ normal < 0.0)
        if behind.size:
            k = int(behind[0])
            x, y = grains.position[k]
            findings.append(
                Finding(
                    "error",
                    "outside_walls",
                    f"{behind.size} particle center{'s lie' if behind.size > 1 else ' lies'} "
                    f"behind wall {w} (through {tuple(point.tolist())}, normal "
                    f"{tuple(normal.tolist())}), e.g. particle {k} at ({_fmt(x)}, {_fmt(y)})",
                )
            )
    return findings


def candidate_pairs(position: np.ndarray, radius: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Pairs ``i < j`` whose bounding circles overlap, by sort and sweep along x."""
    n = position.shape[0]
    order = np.argsort(position[:, 0], kind="stable")
    x = position[order, 0]
    hi = np.searchsorted(x, x + radius[order] + radius.max(), side="right")
    counts = hi - np.arange(n) - 1
    first = np.repeat(np.arange(n), counts)
    offsets = np.arange(counts.sum()) - np.repeat(np.cumsum(counts) - counts, counts)
    i, j = order[first], order[first + 1 + offsets]
    gap = np.hypot(*(position[i] - position[j]).T)
    close = gap < radius[i] + radius[j]
    i, j = i[close], j[close]
    return np.minimum(i, j), np.maximum(i, j)


def _rows(grains: _Grains, k: np.ndarray, kind: str) -> np.ndarray:
    """`deem.geometry.contact_batch` rows of grains ``k``."""
    if kind == "disk":
        return np.column_stack([grains.position[k], grains.a[k]])
    return np.column_stack([grains.position[k], grains.a[k], grains.b[k], grains.angle[k]])


def contacts(grains: _Grains, i: np.ndarray, j: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Status (`deem.geometry.SEPARATED`, ``TOUCHING``, ``CONTAINED``) and overlap [m]
    of grain pairs, by the kernel's own contact geometry (NaN unless touching); ``j``
    at or past the number of particles names wall ``j - n``."""
    status = np.zeros(i.size, dtype=np.int8)
    overlap = np.full(i.size, np.nan)
    kind = np.where(grains.ellipse, "ellipse", "disk")
    wall = j >= grains.n
    for first in ("disk", "ellipse"):
        for second in ("disk", "ellipse", "wall"):
            if second == "wall":
                for w in np.unique(j[wall]):
                    sel = np.flatnonzero((kind[i] == first) & (j == w))
                    if sel.size:
                        k = w - grains.n
                        other = np.concatenate([grains.wall_point[k], grains.wall_normal[k]])
                        res = geometry.contact_batch(
                            first, _rows(grains, i[sel], first), "wall", other[None, :]
                        )
                        status[sel], overlap[sel] = res.status, res.overlap
                continue
            sel = np.flatnonzero(
                ~wall & (kind[i] == first) & (kind[np.where(wall, 0, j)] == second)
            )
            if sel.size:
                res = geometry.contact_batch(
                    first, _rows(grains, i[sel], first), second, _rows(grains, j[sel], second)
                )
                status[sel], overlap[sel] = res.status, res.overlap
    return status, overlap


def _initial_overlaps(grains: _Grains) -> list[Finding]:
    i, j, status, overlap = grains.contacts()
    minor = np.minimum(grains.a, grains.b)
    wall = j >= grains.n
    other = np.where(wall, 0, j)
    smallest = np.where(wall, minor[i], np.minimum(minor[i], minor[other]))
    inv_mass = np.where(grains.free[i], 1.0 / grains.mass[i], 0.0) + np.where(
        ~wall & grains.free[other], 1.0 / grains.mass[other], 0.0
    )
    stiffness = mix_rows(grains.pair[i], grains.pair[other])[:, 1]

    def label(k: int) -> str:
        if wall[k]:
            return f"particle {i[k]} and wall {j[k] - grains.n}"
        return f"particles {i[k]} and {j[k]}"

    touching = status == geometry.TOUCHING
    findings = _preloads(grains, set(zip(i[touching].tolist(), j[touching].tolist())))
    contained = np.flatnonzero(status == geometry.CONTAINED)
    if contained.size:
        k = contained[0]
        findings.append(
            Finding(
                "error",
                "initial_overlap",
                f"{contained.size} pair{'s' if contained.size > 1 else ''} start with one "
                f"shape wholly inside the other, e.g. {label(k)}",
            )
        )
    if not touching.any():
        return findings
    k_touch = np.flatnonzero(touching)
    depth, ratio = overlap[k_touch], overlap[k_touch] / smallest[k_touch]
    speed = depth * np.sqrt(stiffness[k_touch] * inv_mass[k_touch])  # released spring
    static = _expected_static_overlap(grains)
    deep = np.flatnonzero(ratio >= 1.0)
    large = np.flatnonzero((ratio > INITIAL_OVERLAP_FRACTION) & (depth > 2.0 * static))
    if deep.size:
        k = deep[np.argmax(ratio[deep])]
        findings.append(
            Finding(
                "error",
                "initial_overlap",
                f"{deep.size} contact{'s' if deep.size > 1 else ''} start deeper than the "
                f"smallest semi-axis, e.g. {label(k_touch[k])} by {_fmt(depth[k])} m "
                f"({ratio[k]:.2g} of it): the contact geometry breaks down there",
            )
        )
    elif large.size:
        k = large[np.argmax(ratio[large])]
        findings.append(
            Finding(
                "warning",
                "initial_overlap",
                f"{large.size} contact{'s' if large.size > 1 else ''} start with an overlap "
                f"above {INITIAL_OVERLAP_FRACTION:.0%} of the smallest semi-axis and twice "
                f"the expected static overlap, e.g. {label(k_touch[k])} by "
                f"{_fmt(depth[k])} m: the released springs launch grains at up to "
                f"{_fmt(speed.max())} m/s",
            )
        )
    elif not contained.size:
        k = int(np.argmax(ratio))
        findings.append(
            Finding(
                "note",
                "initial_overlap",
                f"{k_touch.size} contact{'s' if k_touch.size > 1 else ''} at the start, "
                f"deepest {label(k_touch[k])} by {_fmt(depth[k])} m ({ratio[k]:.2g} of the "
                "smallest semi-axis)",
            )
        )
    return findings


def _preloads(grains: _Grains, touching: set[tuple[int, int]]) -> list[Finding]:
    """Preloaded contacts whose grains do not touch: the kernel drops their spring."""
    loose = [pair for pair in grains.preload_pairs if pair not in touching]
    if not loose:
        return []
    i, j = loose[0]
    other = f"wall {j - grains.n}" if j >= grains.n else f"particle {j}"
    return [
        Finding(
            "warning",
            "preload",
            f"{len(loose)} preloaded contact{'s' if len(loose) > 1 else ''} join grains "
            f"that do not touch, e.g. particle {i} and {other}: the spring is dropped at "
            "the first step",
        )
    ]
