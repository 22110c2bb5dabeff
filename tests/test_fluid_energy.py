"""The energy accounting under a liquid (``Scene(fluid=..., energy=True)``, docs/design.md
section 16): the liquid's columns, a grain at its terminal velocity against the closed
form, an immersed shaken box of grains closing `energy_balance`, the continuation's
liquid totals and bad input. The kernel's closed-form tests are in
rust/tests/energy_balance.rs."""

from __future__ import annotations

import math

import numpy as np
import pytest

import deem
from deem import tables
from deem.measure import energy_balance

THICKNESS, G = 0.015, 9.81
OIL = deem.Fluid(thickness=THICKNESS, density=850.0, viscosity=0.02)
GLASS = deem.Material(37.5, 3.0e4, 1.0e4, 5.0, 5.0, 0.5)


def sinking(energy: bool = True, fluid: deem.Fluid = OIL) -> deem.Scene:
    """A glass disk of radius 3 mm released from rest in ``fluid``, nothing to touch."""
    return deem.Scene(
        particles=[deem.Disk(0.0, 0.0, r=0.003)],
        walls=[],
        material=GLASS,
        dt=1e-3,
        fluid=fluid,
        energy=energy,
    )


def shaken_box(motion: str) -> deem.Scene:
    """Twelve glass disks and ellipses dropped into a box of the LAT liquid (``motion``)
    and shaken at 5 m/s^2, 5 Hz, at 5e-5 s."""
    grains = []
    for k in range(12):
        x, y = 0.01 + 0.02 * (k % 4), 0.01 + 0.02 * (k // 4)
        if k % 2:
            grains.append(deem.Disk(x, y, r=0.008))
        else:
            grains.append(deem.Ellipse(x, y, a=0.009, b=0.006, angle=0.4 * k))
    walls = [
        deem.Wall(point=(0.0, 0.0), normal=(0.0, 1.0)),
        deem.Wall(point=(-0.002, 0.0), normal=(1.0, 0.0)),
        deem.Wall(point=(0.082, 0.0), normal=(-1.0, 0.0)),
    ]
    return deem.Scene(
        particles=grains,
        walls=walls,
        material=GLASS,
        dt=5e-5,
        excitation=deem.Sine(amplitude=5.0, frequency=5.0, direction=(1.0, 0.0)),
        fluid=deem.Fluid(thickness=THICKNESS, density=850.0, viscosity=0.02, motion=motion),
        energy=True,
    )


def test_the_liquids_columns_come_with_a_liquid_and_energy():
    def run(scene: deem.Scene) -> deem.Result:
        return deem.Simulation(scene, threads=1, check=False).run(0.01, 5e-3, progress=False)

    wet = run(sinking())
    assert wet.steps.columns == [
        c.name for c in tables.STEPS + tables.ENERGY + tables.LIQUID_ENERGY
    ]
    assert tuple(c.name for c in tables.LIQUID_ENERGY) == deem._core.LIQUID_ENERGY_COLUMNS
    assert run(sinking(energy=False)).steps.columns == [c.name for c in tables.STEPS]
    dry = run(sinking().replace(fluid=None))
    assert dry.steps.columns == [c.name for c in tables.STEPS + tables.ENERGY]
    # The accounting changes nothing of the run.
    assert wet.steps.select(run(sinking(energy=False)).steps.columns).equals(
        run(sinking(energy=False)).steps
    )


def test_a_grain_at_its_terminal_velocity_dissipates_its_buoyant_weights_power():
    # (m - m_f) g = c_lin u + c_q u^2 (docs/design.md section 16): the drag then takes
    # the buoyant weight's power (m - m_f) g u a second, and energy_balance closes.
    r = 0.003
    m, m_f = 37.5 * math.pi * r * r, 850.0 * THICKNESS * math.pi * r * r
    c_lin = OIL.linear_drag * OIL.viscosity * THICKNESS
    c_q = 0.5 * OIL.form_drag * 850.0 * THICKNESS * 2 * r
    weight = (m - m_f) * G
    u = (-c_lin + math.sqrt(c_lin**2 + 4 * c_q * weight)) / (2 * c_q)
    result = deem.Simulation(sinking(), threads=1, check=False).run(3.0, 1.0, progress=False)
    steps = result.steps
    power = steps["drag_dissipation"][3] - steps["drag_dissipation"][2]
    assert power == pytest.approx(weight * u, rel=1e-9)
    assert (steps["fluid_work"] == 0.0).all()
    balance = energy_balance(result)
    assert abs(balance["residual"][-1]) < 1e-6 * balance["input"][-1]


def worst_residual(scene: deem.Scene) -> float:
    """The largest `energy_balance` residual of 0.3 s of ``scene`` over the energy put in."""
    result = deem.Simulation(scene, threads=1, check=False).run(0.3, 0.01, progress=False)
    balance = energy_balance(result)
    return balance["residual"].abs().max() / balance["input"][-1]


@pytest.mark.parametrize("motion", ["still", "with_base"])
def test_an_immersed_shaken_box_closes_its_balance_as_the_dry_one(motion):
    # Measured 1.3e-3 (still) and 2.0e-3 (with the base) of the energy put in over 0.3 s,
    # dry 2.5e-3: velocity Verlet's error at the contacts (docs/design.md section 9),
    # 5.6e-4, 9.0e-4 and 9.9e-4 at dt = 2.5e-5.
    scene = shaken_box(motion)
    result = deem.Simulation(scene, threads=1, check=False).run(0.3, 0.3, progress=False)
    last = result.steps.row(-1, named=True)
    assert last["drag_dissipation"] > 0.1 * last["base_work"] and last["fluid_work"] != 0.0
    assert worst_residual(scene) < worst_residual(scene.replace(fluid=None))


def test_the_liquids_totals_continue_and_round_trip(tmp_path):
    scene = shaken_box("still")
    once = deem.Simulation(scene, threads=1, check=False)
    once.run(0.02, 0.01, progress=False)
    first = deem.Simulation(scene, threads=1, check=False)
    first.run(0.01, 0.01, progress=False)
    state = first.state()
    assert state.continuation["energy_totals_liquid"].shape == (2,)
    path = tmp_path / "state.toml"
    state.save(path)
    assert deem.Scene.load(path) == state
    resumed = deem.Simulation(deem.Scene.load(path), threads=1, check=False)
    resumed.run(0.01, 0.01, progress=False)
    for column in ("fluid_work", "drag_dissipation", "kinetic_translational"):
        assert resumed.result().steps[column][-1] == once.result().steps[column][-1]


def test_bad_liquid_totals_are_named():
    sim = deem.Simulation(sinking(), threads=1, check=False)
    sim.run(0.01, 0.01, progress=False)
    flat = sim.state().to_flat()
    flat["energy_totals_liquid"] = np.array([0.0, np.inf])
    with pytest.raises(deem.DeemError, match=r"energy_totals_liquid\[1\]"):
        deem._core.Simulation(flat)
    flat["energy_totals_liquid"] = np.zeros(3)
    with pytest.raises(deem.DeemError, match=r"energy_totals_liquid must have shape \[2\]"):
        deem._core.Simulation(flat)
    del flat["energy_totals_liquid"]
    with pytest.raises(deem.DeemError, match="no energy_totals_liquid"):
        deem._core.Simulation(flat)
    dry = deem.Simulation(sinking().replace(fluid=None), check=False)
    dry.run(0.01, 0.01, progress=False)
    flat = dry.state().to_flat()
    flat["energy_totals_liquid"] = np.zeros(2)
    with pytest.raises(deem.DeemError, match="energy_totals_liquid is given without a fluid"):
        deem._core.Simulation(flat)
