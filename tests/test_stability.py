"""The scene check's critical step against the measured stability limit (issue 7).

benchmarks/stability.py bisects the largest stable step of many scenes
(docs/robustness.md); here a few cheap ones: the check refuses a step beyond the
estimate (beyond the undamped bound; it warns beyond the damped one), the run is stable
at half of it, and it blows up at five times it undamped, ten times it with Table 1's
dashpots, so the estimate is neither optimistic nor uselessly conservative. Stable:
20,000 steps without `deem.UnstableError` and the kinetic energy below ten times
``m g L`` at every record. (With dashpots the damped estimate is the limit where the
damped modes turn unstable, rust/tests/stability.rs; bounded by the Coulomb cap and the
no-tension clamp, they jitter and blow up only later: 8 times the estimate for the 3:1
column, docs/robustness.md.)
"""

from __future__ import annotations

import dataclasses
import math

import pytest

import deem
from deem import builders, checks
from deem.scenario import mass_and_inertia

RADIUS, TILT, STEPS = 0.0075, math.radians(30.0), 20_000


def column(aspect: float, count: int, material: deem.Material) -> deem.Scene:
    """``count`` grains of the area of a 7.5 mm disk (a disk for aspect 0), tilted by
    +-30 degrees and stacked on a floor, each just touching the one below."""
    particles, y = [], 0.0
    for k in range(count):
        angle = TILT if k % 2 == 0 else -TILT
        if aspect:
            a, b = RADIUS * math.sqrt(aspect), RADIUS / math.sqrt(aspect)
            h = math.hypot(a * math.sin(angle), b * math.cos(angle))
        else:
            a = b = h = RADIUS
        y += h - 1e-3 * b
        grain = deem.Ellipse(0.0, y, a, b, angle=angle) if aspect else deem.Disk(0.0, y, RADIUS)
        particles.append(grain)
        y += h
    return deem.Scene(particles=particles, walls=[deem.Wall()], material=material, dt=1e-5)


def stable(scene: deem.Scene, dt: float) -> bool:
    semi = scene.to_flat()["semi_axes"]
    mass, _ = mass_and_inertia(scene.material.density, semi[:, 0], semi[:, 1])
    bound = 10.0 * float((mass * semi.max(axis=1)).sum()) * 9.81
    sim = deem.Simulation(scene.replace(dt=dt), check=False)
    try:
        steps = sim.run(STEPS * dt, 100 * dt, progress=False).steps
    except deem.UnstableError:
        return False
    return bool((steps["kinetic_translational"] + steps["kinetic_rotational"]).max() < bound)


PRESET = builders.preset_material()
UNDAMPED = dataclasses.replace(PRESET, normal_damping=0.0, tangential_damping=0.0)


@pytest.mark.parametrize(
    ("aspect", "count", "material"),
    [(0.0, 1, PRESET), (0.0, 3, UNDAMPED), (10.0, 1, UNDAMPED), (3.0, 3, PRESET)],
    ids=["disk-floor-preset", "disk-column-undamped", "10:1-floor-undamped", "3:1-column-preset"],
)
def test_check_refuses_beyond_the_estimate_which_brackets_the_measured_limit(
    aspect, count, material
):
    scene = column(aspect, count, material)
    critical = checks.critical_time_step(scene)
    undamped = checks.critical_time_step(scene, damped=False)
    severity = lambda dt: {f.topic: f.severity for f in scene.replace(dt=dt).check()}  # noqa: E731
    # Refused beyond 2/omega; beyond the damped step only warned (it may still run).
    assert undamped >= critical
    assert severity(1.01 * undamped)["time_step"] == "error"
    assert severity(1.01 * critical)["time_step"] == (
        "error" if undamped < 1.01 * critical else "warning"
    )
    assert severity(0.5 * critical)["time_step"] == "warning"
    assert stable(scene, 0.5 * critical)
    assert not stable(scene, (5.0 if material is UNDAMPED else 10.0) * critical)
