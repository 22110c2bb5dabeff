"""A pile's dilation under the two ellipse contact methods: the paper's model A (500
ellipses, 25 cm, 1:2 slopes, `deem.builders.model_a`) shaken by the growing sine.

    python examples/contact_methods_pile.py --frequency 4 --duration 2

The pile is built once (chord method), then settled again under Perram–Wertheim (its
own rest state). Both are shaken horizontally at 1.97 m/s^3 for ``--duration`` seconds;
for each method: ``V_dynamic / V_static`` (period mean, `deem.measure.dilation`) and
``U_ov`` at a few amplitudes, and the surface failure threshold (`deem.measure.onset`
of `deem.measure.surface_grains`).
"""

from __future__ import annotations

import argparse

import numpy as np

import deem
from deem import builders, measure

RATE = 1.97  # m/s^3


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--frequency", type=float, default=4.0)
    parser.add_argument("--duration", type=float, default=2.0)
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args()
    chord = builders.model_a(args.seed)
    starts = {
        "chord": chord,
        "perram-wertheim": builders.settle(
            chord.replace(contact_method="perram-wertheim")
        ).rezero(),
    }
    shaking = deem.GrowingSine(RATE, args.frequency, (1.0, 0.0))
    marks = np.linspace(0.25, 1.0, 4) * RATE * args.duration
    for method, start in starts.items():
        scene = start.replace(excitation=shaking)
        result = deem.Simulation(scene).run(
            args.duration, record_every=1e-3, particles_every=5e-3, progress=False
        )
        dil = measure.dilation(result)
        amp = dil["amplitude"].to_numpy()
        ratio = dil["area_ratio_mean"].to_numpy()
        u_ov = result.steps["u_ov"].to_numpy()
        at = [int(np.searchsorted(amp, m)) - 1 for m in marks]
        onset = measure.onset(result, measure.surface_grains(result))
        print(
            method,
            "area ratio",
            {f"{amp[k] * 100:.0f} gal": round(float(ratio[k]), 5) for k in at},
            "U_ov [m]",
            {f"{amp[k] * 100:.0f} gal": round(float(u_ov[k]), 4) for k in at},
            "surface onset",
            None if onset is None else f"{onset.amplitude * 100:.0f} gal",
            flush=True,
        )


if __name__ == "__main__":
    main()
