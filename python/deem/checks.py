"""The scene check of docs/design.md section 5: what makes a run wrong before it starts.

`check(scene)` returns `Finding` s, most severe first. An ``error`` makes the run
meaningless (an unstable step, grains behind walls or deeply inside each other) and
`deem.Simulation` refuses it; a ``warning`` is a physical problem worth a decision (the
paper's Table 1 triggers some); a ``note`` states the numbers behind a passed check.
Estimates are vectorised numpy over the arrays of an `deem.assembly.Assembly`; the
initial contacts come from the kernel's own broadphase and contact geometry, the
critical step from `deem.timestep`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from deem import geometry
from deem.assembly import Assembly
from deem.material import mix_rows
from deem.timestep import (
    ACCURACY_CONSTANT,
    RESOLVED_FRACTION,
    advised_step,
    error_model_step,
    expected_error,
    round_down,
    scene_critical_step,
    stability,
    time_step_for,
)

if TYPE_CHECKING:
    from deem.scenario import Scene

__all__ = [
    "ACCURACY_CONSTANT",
    "INITIAL_OVERLAP_FRACTION",
    "RESOLVED_FRACTION",
    "RESONANCE_FRACTION",
    "SEVERITIES",
    "STATIC_OVERLAP_FRACTION",
    "Finding",
    "check",
    "critical_time_step",
    "expected_error",
    "round_down",
    "scene_critical_step",
    "time_step_for",
]

critical_time_step = scene_critical_step
"""The former name of `deem.timestep.scene_critical_step`, kept as an alias."""

SEVERITIES = ("error", "warning", "note")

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
    assembly = Assembly(scene)
    findings = _outside_walls(assembly)
    if not assembly.free.any():
        findings.append(
            Finding("warning", "free_particles", "every particle is bonded: nothing moves")
        )
    else:
        steps = stability(assembly)
        findings += _time_step(assembly, steps)
        findings += _frequency(assembly)
        findings += _accuracy(assembly, steps)
    findings += _static_overlap(assembly)
    findings += _initial_overlaps(assembly)
    findings += _fluid(assembly)
    return sorted(findings, key=lambda f: SEVERITIES.index(f.severity))


def _fmt(value: float) -> str:
    return f"{value:.3g}"


def _time_step(assembly: Assembly, steps: tuple[float, float, int, float]) -> list[Finding]:
    """dt against the critical step of the stiffest, lightest contact, rotation included."""
    critical, undamped, worst, zeta = steps
    m, a, b = assembly.mass[worst], assembly.a[worst], assembly.b[worst]
    dt = assembly.scene.dt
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


def _accuracy(assembly: Assembly, steps: tuple[float, float, int, float]) -> list[Finding]:
    """The expected error at the scene's dt, and the dt for 1e-3 (`time_step_for`)."""
    dt = assembly.scene.dt
    critical, undamped, _, zeta = steps
    # The error model's step, whatever the scene's dashpot (`accuracy_step`).
    reference = error_model_step(undamped, zeta)
    error = ACCURACY_CONSTANT * dt / reference
    better = advised_step(critical, 1e-3, reference)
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


def _frequency(assembly: Assembly) -> list[Finding]:
    """The excitation frequency against the lowest natural frequency of the assembly.

    A grain of mass m on a fixed contact vibrates at ``f_c = sqrt(k_n/m) / (2 pi)``; a
    column of N such grains (fixed base, free top) has its lowest mode at
    ``f_1 = 2 f_c sin(pi / (2 (2N + 1)))``. The heaviest free grain and the number of
    layers along gravity give the estimate.
    """
    frequency = assembly.scene.excitation.frequency
    if frequency is None:
        return []
    free = np.flatnonzero(assembly.free)
    heavy = free[np.argmax(assembly.mass[free])]
    contact = math.sqrt(assembly.normal_stiffness[heavy] / assembly.mass[heavy]) / (2.0 * math.pi)
    layers, _ = assembly.layers()
    lowest = 2.0 * contact * math.sin(math.pi / (2.0 * (2 * layers + 1)))
    numbers = (
        f"the lowest natural frequency of the assembly is about {_fmt(lowest)} Hz "
        f"(contact frequency {_fmt(contact)} Hz of the heaviest free grain, "
        f"{_fmt(assembly.mass[heavy])} kg, {layers} layer{'s' if layers > 1 else ''})"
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


GRAIN_DENSITY_RANGE = (1000.0, 20000.0)
"""3D grain densities [kg/m^3] a scene's liquid check calls plausible (material
density over the fluid's thickness): from plastics to tungsten."""

LIQUID_DENSITY_RANGE = (500.0, 3000.0)
"""Liquid densities [kg/m^3] it calls plausible: from light oils to heavy brines and
bromoform (2890)."""

LIQUID_VISCOSITY_RANGE = (1e-4, 10.0)
"""Dynamic viscosities [Pa s] it calls plausible (a viscosity of 0 is an inviscid
liquid, allowed): from below water's 1e-3 to honey's."""


def _fluid(assembly: Assembly) -> list[Finding]:
    """The liquid (`deem.Fluid`): grains lighter than it, drag times shorter than the
    step, densities or a viscosity out of the plausible ranges, and hindered-settling
    cells too small for their grains."""
    fluid = assembly.scene.fluid
    if fluid is None:
        return []
    findings = []
    free = assembly.free
    area = np.pi * assembly.a * assembly.b
    density = assembly.mass / area
    light = free & (density <= fluid.areal_density)
    if light.any():
        k = int(np.flatnonzero(light)[0])
        findings.append(
            Finding(
                "warning",
                "fluid",
                f"{int(light.sum())} free grain(s) are not heavier than the liquid (grain "
                f"{k}: areal density {_fmt(density[k])} kg/m^2 against the liquid's "
                f"{_fmt(fluid.areal_density)}): they float",
            )
        )
    grain_density = density[free] / fluid.thickness
    low, high = GRAIN_DENSITY_RANGE
    if grain_density.size and not (low <= grain_density.min() and grain_density.max() <= high):
        findings.append(
            Finding(
                "warning",
                "fluid",
                f"the grains' 3D density (areal density over the fluid's thickness "
                f"{_fmt(fluid.thickness)} m) spans {_fmt(grain_density.min())}.."
                f"{_fmt(grain_density.max())} kg/m^3, outside {_fmt(low)}..{_fmt(high)}: "
                "is the thickness the one the areal densities imply?",
            )
        )
    low, high = LIQUID_DENSITY_RANGE
    if fluid.density > 0.0 and not low <= fluid.density <= high:
        findings.append(
            Finding(
                "warning",
                "fluid",
                f"fluid.density {_fmt(fluid.density)} kg/m^3 is outside {_fmt(low)}.."
                f"{_fmt(high)} (it is the 3D density, not an areal one)",
            )
        )
    low, high = LIQUID_VISCOSITY_RANGE
    if fluid.viscosity > 0.0 and not low <= fluid.viscosity <= high:
        findings.append(
            Finding(
                "warning",
                "fluid",
                f"fluid.viscosity {_fmt(fluid.viscosity)} Pa s is outside {_fmt(low)}.."
                f"{_fmt(high)} (it is the dynamic viscosity)",
            )
        )
    linear = fluid.linear_drag * fluid.viscosity * fluid.thickness
    if linear > 0.0 and free.any():
        # The drag time (m + m_a) / c_lin, the added mass at its smallest (isotropic, or
        # along the major axis).
        if fluid.added_mass == "isotropic":
            added = fluid.added_mass_coefficient * fluid.areal_density * area
        else:
            added = fluid.areal_density * np.pi * assembly.b**2
        tau = (assembly.mass + added)[free] / linear
        if tau.min() < assembly.scene.dt:
            findings.append(
                Finding(
                    "warning",
                    "fluid",
                    f"the shortest drag time (m + m_a) / c_lin is {_fmt(tau.min())} s, "
                    f"shorter than the step {_fmt(assembly.scene.dt)} s: the kick solves "
                    "the drag exactly, but the motion relative to the liquid within it "
                    "is not resolved (a smaller step resolves it)",
                )
            )
    least = least_hindered_cell(assembly)
    widest = 0.5 * least
    if fluid.hindered_cell is not None and fluid.hindered_cell < least:
        findings.append(
            Finding(
                "warning",
                "fluid",
                f"fluid.hindered_cell {_fmt(fluid.hindered_cell)} m is less than twice the "
                f"widest grain ({_fmt(widest)} m): a cell holds a few grains, and its solid "
                "fraction jumps by a grain's area whenever one crosses its edge (take a "
                "few grain diameters)",
            )
        )
    return findings


def least_hindered_cell(assembly: Assembly) -> float:
    """The smallest `Fluid.hindered_cell` [m] the scene check accepts for these grains:
    twice the widest grain (its major axis), so that a cell holds a few grains."""
    return 2.0 * 2.0 * float(np.maximum(assembly.a, assembly.b).max(initial=0.0))


def _expected_static_overlap(assembly: Assembly) -> float:
    """Overlap [m] at the bottom of a column of the scene's layers: ``N m g / k_n``."""
    if assembly.g == 0.0:
        return 0.0
    if assembly.hertz_overlap is not None:  # Hertz's (N m g / K)^(2/3) at the least
        return float(assembly.hertz_overlap.min())
    layers, _ = assembly.layers()
    return float(layers * assembly.mass.mean() * assembly.g / assembly.normal_stiffness.mean())


def _static_overlap(assembly: Assembly) -> list[Finding]:
    overlap = _expected_static_overlap(assembly)
    if overlap == 0.0:
        return []
    minor = float(np.minimum(assembly.a, assembly.b).mean())
    layers, _ = assembly.layers()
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


def _outside_walls(assembly: Assembly) -> list[Finding]:
    findings = []
    for w, (point, normal) in enumerate(zip(assembly.wall_point, assembly.wall_normal)):
        # A bonded grain never meets a wall (the row of a heap's rough base beyond its
        # gate, `deem.builders.heap`).
        outside = (assembly.position - point) @ normal < 0.0
        behind = np.flatnonzero(outside & assembly.free)
        if behind.size:
            k = int(behind[0])
            x, y = assembly.position[k]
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


def _initial_overlaps(assembly: Assembly) -> list[Finding]:
    i, j, status, overlap = assembly.contacts()
    minor = np.minimum(assembly.a, assembly.b)
    wall = j >= assembly.n
    other = np.where(wall, 0, j)
    smallest = np.where(wall, minor[i], np.minimum(minor[i], minor[other]))
    inv_mass = np.where(assembly.free[i], 1.0 / assembly.mass[i], 0.0) + np.where(
        ~wall & assembly.free[other], 1.0 / assembly.mass[other], 0.0
    )
    stiffness = mix_rows(assembly.pair[i], assembly.pair[other])[:, 1]

    def label(k: int) -> str:
        if wall[k]:
            return f"particle {i[k]} and wall {j[k] - assembly.n}"
        return f"particles {i[k]} and {j[k]}"

    touching = status == geometry.TOUCHING
    findings = _preloads(assembly, i[touching], j[touching])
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
    static = _expected_static_overlap(assembly)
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


def _preloads(assembly: Assembly, touch_i: np.ndarray, touch_j: np.ndarray) -> list[Finding]:
    """Preloaded contacts whose grains do not touch (the touching pairs are ``(touch_i,
    touch_j)``): the kernel drops their spring."""
    pairs = assembly.preload_pairs
    if not len(pairs):
        return []
    # Both lists are sorted by (i, j), so their keys i (n + walls) + j are ascending.
    keys = assembly.n + len(assembly.wall_point)
    touching = touch_i * keys + touch_j
    wanted = pairs[:, 0] * keys + pairs[:, 1]
    at = np.minimum(np.searchsorted(touching, wanted), max(touching.size - 1, 0))
    found = touching[at] == wanted if touching.size else np.zeros(len(pairs), dtype=bool)
    loose = pairs[~found]
    if not len(loose):
        return []
    i, j = loose[0].tolist()
    other = f"wall {j - assembly.n}" if j >= assembly.n else f"particle {j}"
    return [
        Finding(
            "warning",
            "preload",
            f"{len(loose)} preloaded contact{'s' if len(loose) > 1 else ''} join grains "
            f"that do not touch, e.g. particle {i} and {other}: the spring is dropped at "
            "the first step",
        )
    ]
