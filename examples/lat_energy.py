"""The energy balance of a LAT medium pile shaken under the LAT liquid (docs/liquid.md,
"Energy under a liquid"): the pile settled in the still liquid, shaken by the paper's
DEM ramp (197 gal/s, 5 Hz) from rest with the energy accounting, and where the energy
put in went, the liquid's work and the drag's dissipation included; the residual of
`deem.measure.energy_balance` as a fraction of the energy put in.

    python examples/lat_energy.py [--pile out/lat/piles/medium_seed0_wet.toml]
        [--duration 0.3] [--dt 5e-6] [--cost]

Without ``--pile`` (or if the file is missing) the pile is built and settled first
(`builders.lat_embankment("medium", seed=0)`, then settled under `builders.lat_liquid`,
as examples/lat_embankments.py does; several minutes). Read-only: it writes nothing.
"""

from __future__ import annotations

import argparse
import time as clock
from pathlib import Path

import deem
from deem import builders
from deem.measure import energy_balance


def wet_pile(path: Path | None) -> deem.Scene:
    """The medium seed-0 pile settled under the LAT liquid, from ``path`` if it exists
    (a dry pile there is run dry, for comparison)."""
    if path is not None and path.exists():
        return deem.Scene.load(path)
    dry = builders.lat_embankment("medium", seed=0)
    return builders.settle(dry.replace(fluid=builders.lat_liquid("medium"))).rezero()


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--pile", type=Path, default=None, help="a settled wet pile (.toml)")
    parser.add_argument("--duration", type=float, default=0.3, help="shaking [s]")
    parser.add_argument("--dt", type=float, default=5e-6, help="time step [s]")
    parser.add_argument(
        "--cost", action="store_true", help="also run it without the accounting: CPU time"
    )
    args = parser.parse_args(argv)
    pile = wet_pile(args.pile)
    scene = pile.replace(
        excitation=deem.GrowingSine(1.97, 5.0, (1.0, 0.0)), dt=args.dt, time=0.0, energy=True
    )
    start = clock.process_time()
    result = deem.Simulation(scene, threads=1).run(args.duration, 0.005, progress=False)
    cpu = clock.process_time() - start
    balance = energy_balance(result)
    last = result.steps.row(-1, named=True)
    put_in = balance["input"][-1]
    worst = balance["residual"].abs().max()
    print(
        f"{len(scene.particles)} grains, {args.duration} s at dt = {args.dt:g} s: {cpu:.1f} s CPU"
    )
    print(f"energy put in {put_in:.4e} J/m; residual {balance['residual'][-1]:.3e} J/m at the end,")
    print(f"  largest {worst:.3e} J/m = {worst / put_in:.2e} of the input")
    for column in (
        "base_work",
        "fluid_work",
        "drag_dissipation",
        "normal_dashpot_dissipation",
        "tangential_dashpot_dissipation",
        "friction_dissipation",
    ):
        if column not in last:  # a dry pile
            continue
        print(f"  {column}: {last[column]:.4e} J/m ({last[column] / put_in:+.3f} of the input)")
    if args.cost:
        start = clock.process_time()
        plain = deem.Simulation(scene.replace(energy=False), threads=1)
        plain.run(args.duration, 0.005, progress=False)
        print(f"without the accounting: {clock.process_time() - start:.1f} s CPU")


if __name__ == "__main__":
    main()
