"""The stable time step, measured, against the scene check's estimate (issue 7).

For disks and for ellipses of aspect 1 (through the chord method), 1.5, 2, 3, 5 and 10,
all of the same area (equivalent radius 7.5 mm), in three scenes:

- ``floor``: one grain tilted by 30 degrees, just touching a floor, under gravity: it
  rocks down onto its flat side through contacts with every lever arm;
- ``between``: a column of three such grains on the floor (alternating tilts): the
  middle one is held between two free neighbours;
- ``pile``: a small deposit (`deem.builders.deposit`, some 40 grains settled in a box)
  shaken by a sine of 0.5 g at 10 Hz, so that every grain has several contacts.

Stable means: ``steps`` steps (default 20,000) without `deem.UnstableError` (a non-finite
state or a contained pair) and the kinetic energy at every record below ten times the
scene's ``sum m g L`` (L the largest semi-axis): a grain released from rest by its own
weight cannot gain that much, an integration that blows up passes it within a few steps.
The largest stable dt is bisected (to 1 %) between a stable and an unstable step,
assuming that stability is monotonic in dt, and compared with the critical step that
`deem.checks.critical_time_step` estimates for the same scene, for two materials: the
preset (Table 1 springs and dashpots, `deem.builders.preset_material`) and the same
undamped.

    nice -n 10 .venv/bin/python benchmarks/stability.py --out out/stability

writes ``stability.csv`` and ``stability.png`` and prints a markdown table
(docs/robustness.md has the last one).
"""

from __future__ import annotations

import argparse
import dataclasses
import math
from pathlib import Path

import polars as pl

import deem
from deem import builders
from deem.checks import critical_time_step
from deem.scenario import mass_and_inertia

RADIUS = 0.0075  # equivalent radius of every grain [m]
TILT = math.radians(30.0)
ASPECTS = (1.0, 1.5, 2.0, 3.0, 5.0, 10.0)
BLOW_UP = 10.0  # kinetic energy bound, in units of sum m g L


def semi_axes(aspect: float) -> tuple[float, float]:
    """Semi-axes of an ellipse of ``aspect`` with the area of a disk of `RADIUS`."""
    return RADIUS * math.sqrt(aspect), RADIUS / math.sqrt(aspect)


def grain(shape: str, aspect: float, x: float, y: float, angle: float):
    if shape == "disk":
        return deem.Disk(x, y, RADIUS)
    a, b = semi_axes(aspect)
    return deem.Ellipse(x, y, a, b, angle=angle)


def height(shape: str, aspect: float, angle: float) -> float:
    """Half-height of the grain at ``angle``."""
    if shape == "disk":
        return RADIUS
    a, b = semi_axes(aspect)
    return math.hypot(a * math.sin(angle), b * math.cos(angle))


def floor_scene(shape: str, aspect: float, material: deem.Material, count: int) -> deem.Scene:
    """``count`` grains stacked on a floor, tilted by +-TILT, each just touching the one
    below (overlap 0.1 % of the minor semi-axis)."""
    particles, y = [], 0.0
    for k in range(count):
        angle = TILT if k % 2 == 0 else -TILT
        h = height(shape, aspect, angle)
        touch = 1e-3 * (RADIUS if shape == "disk" else semi_axes(aspect)[1])
        y += h - touch
        particles.append(grain(shape, aspect, 0.0, y, angle))
        y += h
    return deem.Scene(
        particles=particles,
        walls=[deem.Wall(point=(0.0, 0.0), normal=(0.0, 1.0))],
        material=material,
        gravity=(0.0, -9.81),
        dt=1e-5,
    )


def pile_scene(shape: str, aspect: float, material: deem.Material) -> deem.Scene:
    """A deposit of about 40 grains in a box 10 grain sizes wide, settled, then shaken."""
    # Sizes within +-10 %: a monodisperse pile would crystallise.
    if shape == "disk":
        grains = builders.Grains("disk", minor_axis=builders.Uniform(1.8 * RADIUS, 2.2 * RADIUS))
    else:
        a, b = semi_axes(aspect)
        size = builders.Uniform(1.8 * b, 2.2 * b)
        grains = builders.Grains("ellipse", minor_axis=size, aspect_ratio=b / a)
    width = 20.0 * RADIUS * max(1.0, math.sqrt(aspect))
    depth = 40 * math.pi * RADIUS**2 / (builders.PACKING * width)
    # Dense, not necessarily still: elongated grains settle slowly.
    scene = builders.deposit(
        grains,
        width=width,
        depth=depth,
        material=material,
        energy=10.0 * builders.SETTLE_ENERGY,
        max_time=30.0,
    )
    return scene.replace(excitation=deem.Sine(amplitude=0.5 * 9.81, frequency=10.0))


def stable(scene: deem.Scene, dt: float, steps: int) -> bool:
    """Whether ``scene`` runs ``steps`` steps of ``dt`` without blowing up."""
    flat = scene.to_flat()
    semi = flat["semi_axes"]
    mass, _ = mass_and_inertia(flat["materials"][flat["material"], 0], semi[:, 0], semi[:, 1])
    free = ~flat["bonded"]
    bound = BLOW_UP * float((mass[free] * semi[free].max(axis=1)).sum()) * 9.81
    sim = deem.Simulation(scene.replace(dt=dt), check=False)
    try:
        result = sim.run(steps * dt, max(1, steps // 200) * dt, progress=False)
    except deem.UnstableError:
        return False
    kinetic = result.steps["kinetic_translational"] + result.steps["kinetic_rotational"]
    return bool(kinetic.max() < bound)


def limit(scene: deem.Scene, guess: float, steps: int, tolerance: float = 0.01) -> float:
    """The largest stable dt, bisected in log between a stable and an unstable one."""
    low, high = guess, guess
    while not stable(scene, low, steps):
        low /= 2.0
    while stable(scene, high, steps):
        high *= 2.0
    low = max(low, high / 2.0)
    while high / low > 1.0 + tolerance:
        mid = math.sqrt(low * high)
        low, high = (mid, high) if stable(scene, mid, steps) else (low, mid)
    return low


def undamped(material: deem.Material) -> deem.Material:
    return dataclasses.replace(material, normal_damping=0.0, tangential_damping=0.0)


def cases(which: list[str]):
    """(shape, aspect) pairs: the disk, then the ellipses."""
    yield "disk", 1.0
    for aspect in ASPECTS:
        yield "ellipse", aspect


def measure(scenes: list[str], steps: int, materials: list[str]) -> pl.DataFrame:
    rows = []
    for name in materials:
        material = builders.preset_material()
        if name == "undamped":
            material = undamped(material)
        for shape, aspect in cases(scenes):
            for kind in scenes:
                if kind == "pile":
                    scene = pile_scene(shape, aspect, material)
                else:
                    scene = floor_scene(shape, aspect, material, 1 if kind == "floor" else 3)
                estimate = critical_time_step(scene)
                measured = limit(scene, estimate, steps)
                row = {
                    "material": name,
                    "scene": kind,
                    "shape": shape,
                    "aspect": aspect,
                    "grains": len(scene.particles),
                    "measured": measured,
                    "estimate": estimate,
                    "ratio": measured / estimate,
                }
                print(row, flush=True)
                rows.append(row)
    return pl.DataFrame(rows)


def plot(table: pl.DataFrame, path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 2, figsize=(10, 4), sharey=True)
    for ax, name in zip(axes, ("preset", "undamped")):
        part = table.filter(pl.col("material") == name)
        for kind, marker in (("floor", "o"), ("between", "s"), ("pile", "^")):
            rows = part.filter((pl.col("scene") == kind) & (pl.col("shape") == "ellipse"))
            if rows.height:
                ax.plot(rows["aspect"], rows["ratio"], marker=marker, label=kind)
        ax.axhline(1.0, color="k", lw=0.8)
        ax.set_xscale("log")
        ax.set_xlabel("aspect ratio a/b")
        ax.set_title(f"{name} material")
    axes[0].set_ylabel("measured stable dt / estimated critical dt")
    axes[0].legend()
    fig.tight_layout()
    fig.savefig(path, dpi=120)


def markdown(table: pl.DataFrame) -> str:
    lines = [
        "| material | scene | shape | aspect | measured dt [s] | estimate [s] | ratio |",
        "|---|---|---|---:|---:|---:|---:|",
    ]
    for r in table.iter_rows(named=True):
        lines.append(
            f"| {r['material']} | {r['scene']} | {r['shape']} | {r['aspect']:g} | "
            f"{r['measured']:.3g} | {r['estimate']:.3g} | {r['ratio']:.2f} |"
        )
    return "\n".join(lines)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--out", type=Path, default=Path("out/stability"))
    parser.add_argument("--steps", type=int, default=20_000)
    parser.add_argument("--scenes", nargs="+", default=["floor", "between", "pile"])
    parser.add_argument("--materials", nargs="+", default=["preset", "undamped"])
    args = parser.parse_args()
    args.out.mkdir(parents=True, exist_ok=True)
    table = measure(args.scenes, args.steps, args.materials)
    table.write_csv(args.out / "stability.csv")
    if set(args.materials) == {"preset", "undamped"}:
        plot(table, args.out / "stability.png")
    print(markdown(table))


if __name__ == "__main__":
    main()
