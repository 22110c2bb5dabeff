"""Whole runs: the paper's models A (500 ellipses) and B (500 disks) shaken for a fixed
time, at dt = 1e-4 s and at the step their preset needs, on 1 and 2 threads.

    python benchmarks/whole_run.py --out out/whole_run [--duration 2] [--threads 1 2]
        [--dt 1e-4 5e-5] [--dashpots predicted implicit]

The models are built once (`deem.builders.model_a` / `model_b`, 20-40 s each) and
cached as ``model_a.json`` / ``model_b.json`` under ``--out``. Each run starts from the
built state under the growing sine ``--rate`` t sin(2 pi ``--frequency`` t) m/s^2,
horizontal, records every 0.01 s, and is timed around `deem.Simulation.run` alone, with
each of ``--dashpots`` (`deem.Scene(dashpot=...)`, default the scene's own).
ns per particle-step counts all 500 grains (the bonded base too), in wall time and in
the process's CPU time over all threads (on a shared machine the CPU figure is what an
idle core would take); the 20 s wall time is extrapolated from the wall figure (issue
6's target: model A for 20 s at dt = 1e-4 s in under 30 s). A step the scene check
refuses (above the critical step) is reported as refused, not run. Writes
``table.csv``, ``table.md`` and ``whole_run.png``.
"""

from __future__ import annotations

import argparse
import os
import time
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import polars as pl

import deem
from deem import builders, checks

MODELS = {"A": builders.model_a, "B": builders.model_b}
TARGET_TIME = 20.0  # s of shaking, issue 6
FIXED_DT = 1e-4  # s, Table 1


def model(name: str, out: Path) -> deem.Scene:
    """Model ``name``, built once and cached under ``out``."""
    path = out / f"model_{name.lower()}.json"
    if not path.exists():
        started = time.perf_counter()
        MODELS[name]().save(path)
        print(f"built model {name} in {time.perf_counter() - started:.1f} s -> {path}")
    return deem.Scene.load(path)


def timed_run(scene: deem.Scene, duration: float, threads: int) -> dict:
    """Wall and CPU time of ``duration`` seconds of ``scene`` on ``threads`` threads."""
    sim = deem.Simulation(scene, threads=threads)
    wall, cpu = time.perf_counter(), time.process_time()
    result = sim.run(duration, record_every=0.01, progress=False)
    wall, cpu = time.perf_counter() - wall, time.process_time() - cpu
    steps = result.steps
    return {
        "steps": sim.step,
        "wall": wall,
        "cpu": cpu,
        "u_ov_end": steps["u_ov"][-1],
        "area_ratio_end": steps["area_ratio"][-1],
    }


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--out", type=Path, default=Path("out/whole_run"))
    parser.add_argument("--models", nargs="+", choices=list(MODELS), default=list(MODELS))
    parser.add_argument("--duration", type=float, default=2.0, help="shaking time [s]")
    parser.add_argument("--threads", type=int, nargs="+", default=[1, 2])
    parser.add_argument(
        "--dt",
        type=float,
        nargs="+",
        default=None,
        help="steps [s] (default 1e-4 and the preset's)",
    )
    parser.add_argument(
        "--dashpots", nargs="+", default=None, help="dashpot treatments (default the scene's)"
    )
    parser.add_argument("--frequency", type=float, default=5.0, help="[Hz]")
    parser.add_argument("--rate", type=float, default=1.97, help="[m/s^3]")
    args = parser.parse_args(argv)
    args.out.mkdir(parents=True, exist_ok=True)
    print(f"load average before: {os.getloadavg()}")
    rows = []
    for name in args.models:
        built = model(name, args.out)
        shaken = built.replace(excitation=deem.GrowingSine(args.rate, args.frequency, (1.0, 0.0)))
        critical = checks.critical_time_step(shaken)
        steps = sorted(set(args.dt or (FIXED_DT, built.dt)), reverse=True)
        for dashpot, dt in ((d, dt) for d in args.dashpots or [built.dashpot] for dt in steps):
            scene = shaken.replace(dt=dt, dashpot=dashpot)
            errors = [f for f in scene.check() if f.severity == "error"]
            for threads in args.threads:
                row = {
                    "model": name,
                    "particles": len(scene.particles),
                    "dashpot": dashpot,
                    "dt": dt,
                    "dt_over_critical": dt / critical,
                    "threads": threads,
                    "duration": args.duration,
                    "status": "ran",
                }
                if errors:
                    row["status"] = "refused: " + errors[0].message
                    rows.append(row)
                    print(f"model {name}, {dashpot}, dt = {dt:g}: refused ({errors[0].message})")
                    break
                try:
                    row |= timed_run(scene, args.duration, threads)
                except deem.UnstableError as error:
                    row["status"] = f"unstable: {error}"
                    rows.append(row)
                    print(f"model {name}, {dashpot}, dt = {dt:g}: {row['status']}")
                    break
                particle_steps = row["steps"] * row["particles"]
                row["ns_per_particle_step"] = row["wall"] / particle_steps * 1e9
                row["cpu_ns_per_particle_step"] = row["cpu"] / particle_steps * 1e9
                row["particle_steps_per_s"] = particle_steps / row["wall"]
                row["wall_for_20_s"] = row["wall"] * TARGET_TIME / args.duration
                row["load_average"] = os.getloadavg()[0]
                rows.append(row)
                print(
                    f"model {name}, {dashpot}, dt = {dt:g} s, {threads} thread(s): "
                    f"{row['wall']:.1f} s wall, {row['cpu']:.1f} s CPU, "
                    f"{row['ns_per_particle_step']:.0f} ns/particle-step, "
                    f"20 s of shaking ~ {row['wall_for_20_s']:.0f} s"
                )
    table = pl.DataFrame(rows, infer_schema_length=None)
    table.write_csv(args.out / "table.csv")
    columns = [
        c
        for c in (
            "model",
            "dashpot",
            "dt",
            "dt_over_critical",
            "threads",
            "duration",
            "wall",
            "ns_per_particle_step",
            "cpu_ns_per_particle_step",
            "particle_steps_per_s",
            "wall_for_20_s",
            "load_average",
            "status",
        )
        if c in table.columns
    ]

    def cell(v) -> str:
        return "-" if v is None else f"{v:.3g}" if isinstance(v, float) else str(v)

    lines = ["| " + " | ".join(columns) + " |", "|" + "---|" * len(columns)]
    lines += [
        "| " + " | ".join(cell(r[c]) for c in columns) + " |" for r in table.iter_rows(named=True)
    ]
    (args.out / "table.md").write_text("\n".join(lines) + "\n")
    plot(table.filter(pl.col("status") == "ran"), args.out / "whole_run.png")
    print("\n".join(lines))


def plot(table: pl.DataFrame, path: Path) -> None:
    """ns per particle-step per model, dashpot and step, bars per thread count."""

    def label(r: dict) -> str:
        return f"model {r['model']}\n{r['dashpot']}\ndt = {r['dt']:g} s"

    keys = ["model", "dashpot", "dt"]
    labels = [label(r) for r in table.unique(keys, maintain_order=True).iter_rows(named=True)]
    fig, ax = plt.subplots(figsize=(max(7.0, 1.3 * len(labels)), 4))
    threads = sorted(table["threads"].unique().to_list())
    width = 0.8 / max(1, len(threads))
    for k, n in enumerate(threads):
        part = table.filter(pl.col("threads") == n)
        ax.bar(
            [labels.index(label(r)) + k * width for r in part.iter_rows(named=True)],
            part["ns_per_particle_step"],
            width,
            label=f"{n} thread{'s' if n > 1 else ''}",
        )
    ax.set_xticks([i + 0.4 - width / 2 for i in range(len(labels))], labels)
    ax.set_ylabel("wall ns per particle-step")
    ax.legend()
    ax.grid(alpha=0.3, axis="y")
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


if __name__ == "__main__":
    main()
