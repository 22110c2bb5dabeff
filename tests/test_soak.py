"""Short versions of benchmarks/soak.py (``pytest -m slow``): a settled pile at rest does
not drift, heat up or creep; an undamped, frictionless box of ellipses keeps its energy.
The full runs (1e6 and 1e7 steps) and their numbers are in docs/robustness.md."""

from __future__ import annotations

import pathlib
import sys

import pytest

sys.path.insert(0, str(pathlib.Path(__file__).parents[1] / "benchmarks"))
import soak  # noqa: E402


@pytest.mark.slow
def test_a_settled_pile_stays_at_rest():
    # model_b (432 free disks) for 50,000 steps (0.5 s): the full run (1e6 steps, 10 s)
    # measured a drift of 1.2e-5 m, a kinetic energy below 3e-7 of m g L and no creep
    # after 5 s.
    numbers = soak.rest("b", 50_000)
    assert numbers["max_drift_over_L"] < 2e-3
    assert numbers["max_kinetic_over_mgL"] < 1e-5
    # The pile relaxes by micrometres in its first seconds (the full run: U_ov of the 432
    # grains 7.76e-4 m at 1 s, 7.471e-4 m at 5 s, 7.475e-4 m at 10 s).
    assert numbers["u_ov_end"] / numbers["grains"] < 5e-6


@pytest.mark.slow
def test_an_undamped_box_of_ellipses_keeps_its_energy():
    # 30 grains for 1e6 steps; the full run (1e7 steps) stayed within 1.3e-4.
    numbers = soak.energy(1_000_000)
    assert numbers["max_relative_energy_error"] < 2e-4
    assert numbers["mean_contacts"] > 0.0
