"""Hypothesis strategies for deem's dataclasses, for deem's own tests and for yours.

``scenes()`` draws any valid `Scene` (for properties such as file round trips);
``runnable_scenes()`` draws small scenes that pass the scene check without errors
(grains side by side above a floor, a time step well below the critical one), for
properties of runs. Needs ``hypothesis`` (``pip install deem[test]``).

>>> from hypothesis import given, settings
>>> @settings(max_examples=20, deadline=None)  # a check takes milliseconds, not micro
... @given(runnable_scenes())
... def test_checks(scene):
...     assert not [f for f in scene.check() if f.severity == "error"]
>>> test_checks()
"""

from __future__ import annotations

import math

import numpy as np
from hypothesis import strategies as st

from deem.checks import critical_time_step
from deem.scenario import (
    CONTACT_METHODS,
    Accelerogram,
    Disk,
    Ellipse,
    GrowingSine,
    HalfSinePulse,
    Material,
    NoExcitation,
    Preload,
    Scene,
    Sine,
    Wall,
)

__all__ = [
    "disks",
    "ellipses",
    "excitations",
    "materials",
    "runnable_scenes",
    "scenes",
    "walls",
]


def _finite(low: float = -1e3, high: float = 1e3) -> st.SearchStrategy[float]:
    return st.floats(low, high, allow_nan=False, allow_infinity=False)


def _positive(low: float, high: float) -> st.SearchStrategy[float]:
    return st.floats(low, high, allow_nan=False, allow_infinity=False, exclude_min=low == 0.0)


def _directions() -> st.SearchStrategy[tuple[float, float]]:
    return st.floats(0.0, 2.0 * math.pi).map(lambda t: (math.cos(t), math.sin(t)))


def materials() -> st.SearchStrategy[Material]:
    """Materials with values over several decades (SI units, areal density)."""
    return st.builds(
        Material,
        density=_positive(1.0, 1e5),
        normal_stiffness=_positive(1e2, 1e8),
        tangential_stiffness=_positive(0.0, 1e8),
        normal_damping=_positive(0.0, 1e2),
        tangential_damping=_positive(0.0, 1e2),
        friction=_positive(0.0, 2.0),
    )


def _motion() -> dict[str, st.SearchStrategy]:
    return {
        "angle": _finite(-10.0, 10.0),
        "vx": _finite(-1.0, 1.0),
        "vy": _finite(-1.0, 1.0),
        "omega": _finite(-10.0, 10.0),
        "bonded": st.booleans(),
        "material": st.none() | materials(),
    }


def ellipses(size: tuple[float, float] = (1e-3, 0.1)) -> st.SearchStrategy[Ellipse]:
    """Ellipses with semi-axes in ``size`` [m], anywhere within 1 km of the origin."""
    axis = _positive(*size)
    return st.builds(Ellipse, x=_finite(), y=_finite(), a=axis, b=axis, **_motion())


def disks(size: tuple[float, float] = (1e-3, 0.1)) -> st.SearchStrategy[Disk]:
    """Disks with radii in ``size`` [m]."""
    return st.builds(Disk, x=_finite(), y=_finite(), r=_positive(*size), **_motion())


def walls() -> st.SearchStrategy[Wall]:
    """Walls through any point, any direction."""
    return st.builds(
        Wall,
        point=st.tuples(_finite(), _finite()),
        normal=_directions(),
        material=st.none() | materials(),
    )


def excitations() -> st.SearchStrategy:
    """Every kind of excitation with values in a plausible range."""
    frequency = _positive(0.1, 50.0)
    return st.one_of(
        st.just(NoExcitation()),
        st.builds(
            GrowingSine, rate=_positive(1e-3, 10.0), frequency=frequency, direction=_directions()
        ),
        st.builds(
            Sine, amplitude=_positive(1e-3, 20.0), frequency=frequency, direction=_directions()
        ),
        st.builds(
            HalfSinePulse,
            amplitude=_positive(1e-3, 20.0),
            duration=_positive(1e-3, 1.0),
            start=_positive(0.0, 1.0),
            direction=_directions(),
        ),
        st.integers(1, 20).flatmap(
            lambda k: st.builds(
                Accelerogram,
                time=st.lists(_positive(1e-3, 1.0), min_size=k, max_size=k).map(
                    lambda steps: np.cumsum(steps)
                ),
                acceleration=st.lists(
                    st.tuples(_finite(-20.0, 20.0), _finite(-20.0, 20.0)),
                    min_size=k,
                    max_size=k,
                ),
            )
        ),
    )


@st.composite
def scenes(draw, max_particles: int = 5, max_walls: int = 3) -> Scene:
    """Any valid scene: grains anywhere (overlapping or not), walls, preloads,
    references and a clock. Valid means constructible, not physically sensible."""
    particles = draw(st.lists(ellipses() | disks(), min_size=1, max_size=max_particles))
    wall_list = draw(st.lists(walls(), max_size=max_walls))
    n = len(particles)
    candidates = [(i, j, False) for i in range(n) for j in range(i + 1, n)]
    candidates += [(i, w, True) for i in range(n) for w in range(len(wall_list))]
    candidates = [
        (i, j, wall)
        for i, j, wall in candidates
        if not particles[i].bonded or not (wall or particles[j].bonded)
    ]
    chosen = draw(st.lists(st.sampled_from(candidates), unique=True)) if candidates else []
    preloads = [
        Preload(i, j, draw(st.tuples(_finite(), _finite())), wall=wall) for i, j, wall in chosen
    ]
    carried = draw(st.booleans())
    return Scene(
        particles=particles,
        material=draw(materials()),
        dt=draw(_positive(1e-7, 1e-2)),
        walls=wall_list,
        gravity=draw(st.tuples(_finite(-20.0, 20.0), _finite(-20.0, 20.0))),
        excitation=draw(excitations()),
        preloads=preloads,
        time=draw(_finite(0.0, 100.0)) if carried else 0.0,
        step=draw(st.integers(0, 10**9)) if carried else 0,
        reference_position=np.array([(p.x, p.y) for p in particles]) + draw(_finite(-1, 1))
        if carried
        else None,
        reference_angle=np.array([p.angle for p in particles]) if carried else None,
        contact_method=draw(st.sampled_from(CONTACT_METHODS)),
    )


@st.composite
def runnable_scenes(draw, max_particles: int = 4) -> Scene:
    """Small sensible scenes: grains side by side just above a floor (not touching it
    or each other), gravity down, a single material, any excitation, and ``dt`` between
    1 % and 10 % of the scene's critical step (`deem.checks.critical_time_step`)."""
    material = draw(
        st.builds(
            Material,
            density=_positive(1e2, 1e4),
            normal_stiffness=_positive(1e4, 1e6),
            tangential_stiffness=_positive(1e3, 1e5),
            normal_damping=_positive(0.0, 10.0),
            tangential_damping=_positive(0.0, 10.0),
            friction=_positive(0.0, 1.0),
        )
    )
    count = draw(st.integers(1, max_particles))
    particles, x = [], 0.0
    for _ in range(count):
        gap = draw(_positive(1e-4, 1e-2))
        if draw(st.booleans()):
            a, b = draw(_positive(2e-3, 2e-2)), draw(_positive(2e-3, 2e-2))
            reach = max(a, b)
            particles.append(Ellipse(x + reach, reach + gap, a, b, angle=draw(_finite(-3, 3))))
        else:
            reach = draw(_positive(2e-3, 2e-2))
            particles.append(Disk(x + reach, reach + gap, reach))
        x += 2.0 * reach + gap
    scene = Scene(
        particles=particles,
        material=material,
        dt=1.0,
        walls=[Wall(point=(0.0, 0.0), normal=(0.0, 1.0))],
        excitation=draw(excitations()),
        contact_method=draw(st.sampled_from(CONTACT_METHODS)),
    )
    return scene.replace(dt=draw(_positive(0.01, 0.1)) * critical_time_step(scene))
