"""How the two ellipse contact methods differ in physics: the paper's single-ellipse
roll/slip threshold (Figs. 6-7), on a rough slope made of bonded ellipses.

    python examples/contact_methods.py --frequencies 2 10

The paper's scene (`deem.builders.ellipse_on_slope`) has one ellipse on a wall: its only
contact is ellipse-wall, a closed form, so both methods run it bit for bit the same (this
script checks that too). Here the slope is a row of bonded 3:2 ellipses (15 x 10 mm,
lying along the 3:10 incline, tip to tip), and the same 3:2 grain rests in the groove
between two of them, touching both: every contact is ellipse-ellipse. The grain
settles under each method (its own rest state), then is shaken horizontally by the
paper's growing sine (1.97 m/s^3) until the amplitude reaches 10 m/s^2. For each method
and frequency: the threshold (`deem.measure.onset`, a tenth of the minor axis) and the
mode (`deem.measure.motion`) until the grain has moved one minor axis. Material:
`deem.builders.preset_material` (Table 1 with density 37.5 kg/m^2: static overlaps of
about 2e-4 of the minor axis), or with ``--density 2e4`` Table 1 as printed (the
paper's, overlaps of about 0.3 of the minor axis, where the two definitions of the
normal part most); dt 5e-5 s.

Writes contact_methods.csv / .md under --out.
"""

from __future__ import annotations

import argparse
import dataclasses
import math
from pathlib import Path

import numpy as np
import polars as pl

import deem
from deem import builders, measure

A, B = 0.015, 0.010  # semi-axes [m]
SLOPE = 0.3  # rise over run
RATE = 1.97  # m/s^3
DT = 5e-5  # s
MAX_AMPLITUDE = 10.0  # m/s^2
RECORD = 1e-3  # s
BASE = 15  # bonded ellipses in the slope
METHODS = ("chord", "perram-wertheim")


def rough_slope(method: str, density: float | None = None) -> deem.Scene:
    """The grain settled in the middle groove of the bonded row, by ``method``."""
    theta = math.atan(SLOPE)
    t = np.array([math.cos(theta), math.sin(theta)])
    n = np.array([-math.sin(theta), math.cos(theta)])
    base = [
        deem.Ellipse(*(k * 2.0 * A * t), a=A, b=B, angle=theta, bonded=True)
        for k in range(-(BASE // 2), BASE // 2 + 1)
    ]
    # Dropped from just above the groove between the row's two middle grains.
    grain = deem.Ellipse(*(0.5 * 2.0 * A * t + (2.0 * B + 1e-3) * n), a=A, b=B, angle=theta)
    material = builders.preset_material()
    if density is not None:
        material = dataclasses.replace(material, density=density)
    mass = material.density * math.pi * A * B
    scene = deem.Scene(
        particles=[*base, grain],
        material=builders.deposition_material(material, mass),
        dt=DT,
        contact_method=method,
    )
    scene = builders.settle(scene)
    return builders.settle(scene.replace(material=material)).rezero()


def run(start: deem.Scene, frequency: float) -> dict:
    """Shake ``start`` at ``frequency``; threshold and mode of the free grain."""
    scene = start.replace(excitation=deem.GrowingSine(RATE, frequency, (1.0, 0.0)))
    result = deem.Simulation(scene).run(
        MAX_AMPLITUDE / RATE, record_every=RECORD, particles_every=RECORD, progress=False
    )
    grain = len(scene.particles) - 1
    onset = measure.onset(result, grain)
    travelled = measure.onset(result, grain, fraction=1.0)
    mode = None
    if onset is not None:
        end = travelled.time if travelled is not None else None
        mode = measure.motion(result, grain, start=onset.time, end=end)
    return {
        "frequency": frequency,
        "threshold_gal": onset.amplitude * 100 if onset else None,
        "mode": mode.mode if mode else "still",
        "slip_share": mode.slip_share if mode else None,
        "travelled_gal": travelled.amplitude * 100 if travelled else None,
    }


def rest(scene: deem.Scene) -> dict:
    """The grain's rest state: position relative to the groove and its angle."""
    g = scene.particles[-1]
    return {"rest_x_mm": g.x * 1e3, "rest_y_mm": g.y * 1e3, "rest_angle_deg": math.degrees(g.angle)}


def wall_runs_are_identical(frequency: float) -> bool:
    """The paper's ellipse on a wall: 1 s of shaking under both methods, same records."""
    runs = []
    for method in METHODS:
        scene = builders.ellipse_on_slope(
            A, B, SLOPE, excitation=deem.GrowingSine(RATE, frequency, (1.0, 0.0))
        ).replace(contact_method=method)
        runs.append(deem.Simulation(scene).run(1.0, record_every=RECORD, progress=False).steps)
    return runs[0].equals(runs[1])


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--frequencies", type=float, nargs="+", default=[2.0, 10.0])
    parser.add_argument("--density", type=float, default=None, help="kg/m^2 (default 37.5)")
    parser.add_argument("--out", type=Path, default=Path("out/contact_methods"))
    args = parser.parse_args()
    args.out.mkdir(parents=True, exist_ok=True)
    print("paper's wall scene identical under both methods:", wall_runs_are_identical(4.0))
    rows = []
    for method in METHODS:
        start = rough_slope(method, args.density)
        for f in args.frequencies:
            rows.append({"method": method, **rest(start), **run(start, f)})
            print(rows[-1], flush=True)
    table = pl.DataFrame(rows)
    name = "contact_methods" if args.density is None else f"contact_methods_{args.density:g}"
    table.write_csv(args.out / f"{name}.csv")
    (args.out / f"{name}.md").write_text(str(table) + "\n")
    print(table)


if __name__ == "__main__":
    main()
