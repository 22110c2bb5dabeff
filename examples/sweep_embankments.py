"""The DEM counterpart of Fig. 16 for the 500-grain models: threshold against frequency
for models A and B over several seeds, with eq. 9 beside it.

    python examples/sweep_embankments.py --out out/sweep_embankments [--seeds 0 1 2 3 4]

Each point shakes one pile (`deem.builders.model_a` / `model_b` of one seed, built once
and cached) under the paper's growing sine, 1.97 m/s^3 x t, at one frequency; frequency 0
is the quasi-static ramp of the same rate (examples/fig08_14_embankments.py: `ramp`,
`shaken`, and the measures `thresholds`, which the sweep adds as columns). Four
thresholds per run: the surface onset at a tenth and at a half of the mean minor axis,
and the period-mean area ratio passing 1.005 and 1.01.

Eq. 9, ``a = s sqrt(1 + L w^2 / g)`` with ``s = g (theta0 - theta)``
(`deem.theory.failure_acceleration_from_threshold`), is drawn for each threshold with:
- s = that threshold's mean over the seeds under the ramp (frequency 0), the DEM's own
  static threshold of the pile: the paper states its static value the same way (25 and
  30 gal), and theta0 follows from it: theta0 = theta + s / g, theta = atan(0.5);
- L = the middle of the grain size range, as the paper takes for Fig. 16: 15 mm for
  model A (minor axes 10-20 mm), 18.25 mm for model B (diameters 12.5-24 mm).

Writes summary.parquet and runs/ (the sweep), scenes/ (the piles, unless --scenes),
fig16_embankments.png (thresholds against frequency), fig16_progress.png (U_ov at
4 m/s^2 and U_ov / (r Phi_ov) against frequency), embankments_sweep.md (per point and
per model and frequency: mean, spread over the seeds) and embankments_sweep.csv.
"""

from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
import polars as pl

sys.path.insert(0, str(Path(__file__).resolve().parent))

import deem  # noqa: E402
import fig08_14_embankments as emb  # noqa: E402
from deem import builders, theory  # noqa: E402

FREQUENCIES = [0.0, 2.0, 4.0, 6.0, 8.0, 10.0]
SEEDS = [0, 1, 2, 3, 4]
THETA = math.atan(builders.MODEL_SLOPE)
GRAIN_SIZE = {  # [m]: the middle of the range of minor axes (A) and diameters (B)
    "a": 0.5 * (builders.MODEL_A_GRAINS.minor_axis.low + builders.MODEL_A_GRAINS.minor_axis.high),
    "b": 0.5 * (builders.MODEL_B_GRAINS.minor_axis.low + builders.MODEL_B_GRAINS.minor_axis.high),
}
THRESHOLDS = {
    "onset_tenth": "surface onset, 0.1 of a grain",
    "onset_half": "surface onset, 0.5 of a grain",
    "dilation_0.5pct": "dilation +0.5 %",
    "dilation_1pct": "dilation +1 %",
}


def make_scene(
    model: str, seed: int, frequency: float, rate: float, scenes: str, quick: bool
) -> deem.Scene:
    """The cached pile of ``model`` and ``seed`` under the growing sine (0: the ramp)."""
    return emb.shaken(emb.base_scene(model, seed, Path(scenes), quick=quick), frequency, rate=rate)


def statistics(table: pl.DataFrame) -> pl.DataFrame:
    """Per model and frequency: for each threshold the median over the seeds (a seed
    that did not reach the level counts as above every other; null when half or more
    did not), the mean and the standard deviation over those that reached it, and how
    many did."""
    columns = []
    for name in THRESHOLDS:
        median = pl.col(name).fill_null(math.inf).median()
        columns += [
            pl.when(median.is_infinite()).then(None).otherwise(median).alias(f"{name}_median"),
            pl.col(name).mean().alias(f"{name}_mean"),
            pl.col(name).std().alias(f"{name}_std"),
            pl.col(name).count().alias(f"{name}_n"),
        ]
    columns += [
        pl.col("u_ov_at_4").mean().alias("u_ov_at_4_mean"),
        pl.col("u_ov_at_4").std().alias("u_ov_at_4_std"),
        pl.col("u_over_r_phi").mean().alias("u_over_r_phi_mean"),
        pl.col("u_over_r_phi").std().alias("u_over_r_phi_std"),
        pl.len().alias("seeds"),
    ]
    return table.group_by("model", "frequency").agg(columns).sort("model", "frequency")


def _line(x: np.ndarray, y: np.ndarray, groups: np.ndarray) -> tuple[float, float, float]:
    """Least-squares slope of ``y`` on ``x`` with one intercept per group, its standard
    error, and the residual scatter."""
    dx, dy = x.astype(float).copy(), y.astype(float).copy()
    for g in np.unique(groups):
        k = groups == g
        dx[k] -= dx[k].mean()
        dy[k] -= dy[k].mean()
    slope = float(dx @ dy / (dx @ dx))
    dof = x.size - np.unique(groups).size - 1
    scatter = float(np.sqrt(np.sum((dy - slope * dx) ** 2) / dof))
    return slope, scatter / math.sqrt(float(dx @ dx)), scatter


def trends(table: pl.DataFrame) -> pl.DataFrame:
    """Per model and threshold, over the runs under the sine (the ramp left out) that
    reached it: the slope against frequency [m/s^2 per Hz] with its standard error and
    the scatter about the line, fitted once with one line for every pile ("pooled") and
    once with each pile its own intercept ("within piles": every pile compared with
    itself, so that a pile that is weak at every frequency does not count as scatter)."""
    rows = []
    for model in table["model"].unique().sort():
        for name in THRESHOLDS:
            runs = table.filter(
                (pl.col("model") == model)
                & (pl.col("frequency") > 0.0)
                & pl.col(name).is_not_null()
            )
            row: dict = {"model": model, "threshold": name, "runs": runs.height}
            x, y = runs["frequency"].to_numpy(), runs[name].to_numpy()
            seeds = runs["seed"].to_numpy()
            for fit, groups in (("pooled", np.zeros_like(seeds)), ("within", seeds)):
                enough = x.size - np.unique(groups).size - 1 > 0 and np.unique(x).size > 1
                slope, error, scatter = _line(x, y, groups) if enough else (None, None, None)
                row |= {f"{fit}_slope": slope, f"{fit}_error": error, f"{fit}_scatter": scatter}
            rows.append(row)
    return pl.DataFrame(rows)


def static_threshold(stats: pl.DataFrame, model: str, name: str) -> float | None:
    """The ramp's (frequency 0) median of threshold ``name``: eq. 9's s."""
    row = stats.filter((pl.col("model") == model) & (pl.col("frequency") == 0.0))
    return row[f"{name}_median"][0] if row.height else None


def plot_thresholds(table: pl.DataFrame, stats: pl.DataFrame, ceiling: float, path: Path) -> None:
    """Rows: models; columns: onset thresholds, dilation thresholds. Seeds as dots (a
    triangle at ``ceiling``, the end of the runs, for a seed that never reached the
    level), medians joined, eq. 9 dashed from the ramp's median."""
    models = stats["model"].unique().sort().to_list()
    groups = [list(THRESHOLDS)[:2], list(THRESHOLDS)[2:]]
    fig, axes = plt.subplots(len(models), 2, figsize=(12, 4.2 * len(models)), squeeze=False)
    top = float(table["frequency"].max())
    smooth = np.linspace(0.0, top, 100)
    for row, model in zip(axes, models, strict=True):
        points = table.filter(pl.col("model") == model)
        means = stats.filter(pl.col("model") == model)
        for ax, names in zip(row, groups, strict=True):
            for name, colour in zip(names, ("tab:blue", "tab:red"), strict=True):
                ax.plot(points["frequency"], points[name], ".", color=colour, alpha=0.5)
                missed = points.filter(pl.col(name).is_null())
                ax.plot(
                    missed["frequency"], [ceiling] * missed.height, "^", color=colour, alpha=0.5
                )
                ax.plot(
                    means["frequency"],
                    means[f"{name}_median"],
                    "o-",
                    color=colour,
                    mfc="none",
                    label=f"{THRESHOLDS[name]}: median over seeds",
                )
                s = static_threshold(stats, model, name)
                if s is not None:
                    curve = theory.failure_acceleration_from_threshold(s, GRAIN_SIZE[model], smooth)
                    theta0 = math.degrees(THETA + s / theory.G)
                    ax.plot(
                        smooth,
                        curve,
                        "--",
                        color=colour,
                        lw=1.0,
                        label=f"eq. 9: s = {s:.2f} (theta0 = {theta0:.1f} deg), "
                        f"L = {1e3 * GRAIN_SIZE[model]:g} mm",
                    )
            ax.set_xlabel("frequency [Hz] (0: the quasi-static ramp)")
            ax.set_ylabel("threshold base acceleration [m/s$^2$]")
            ax.set_title(f"{emb.NAMES[model]}", fontsize=10)
            ax.set_ylim(0.0, None)
            ax.grid(alpha=0.3)
            ax.legend(fontsize=7, loc="upper left")
    seeds = table["seed"].n_unique()
    fig.suptitle(
        f"Threshold against frequency, growing sine {emb.RATE:g} m/s$^3$, {seeds} seeds "
        f"(dots: single runs; triangles: not reached by {ceiling:.1f} m/s$^2$)"
    )
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def plot_progress(table: pl.DataFrame, path: Path) -> None:
    """U_ov at 4 m/s^2 (how far the failure has gone) and U_ov / (r Phi_ov) at the end
    (the rolling-slipping ratio, 1 for pure rolling) against frequency, per model."""
    shaken_only = table.filter(pl.col("frequency") > 0.0)
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.0))
    for model, colour in zip(("a", "b"), ("tab:green", "tab:purple"), strict=True):
        rows = shaken_only.filter(pl.col("model") == model)
        if rows.height == 0:
            continue
        for ax, name in zip(axes, ("u_ov_at_4", "u_over_r_phi"), strict=True):
            ax.plot(rows["frequency"], rows[name], ".", color=colour, alpha=0.5)
            mean = rows.group_by("frequency").agg(pl.col(name).mean()).sort("frequency")
            ax.plot(
                mean["frequency"],
                mean[name],
                "o-",
                color=colour,
                mfc="none",
                label=emb.NAMES[model],
            )
    axes[0].set_ylabel("$U_{ov}$ when the amplitude passes 4 m/s$^2$ [m]")
    axes[1].set_ylabel(r"$U_{ov} / (r \Phi_{ov})$ at the end")
    axes[1].axhline(1.0, color="k", lw=0.8, ls="-.", label="pure rolling")
    for ax in axes:
        ax.set_xlabel("frequency [Hz]")
        ax.set_ylim(0.0, None)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    fig.suptitle("Progress of the failure and the rolling-slipping ratio against frequency")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def _number(value, digits=2) -> str:
    return (
        "-"
        if value is None or (isinstance(value, float) and math.isnan(value))
        else f"{value:.{digits}f}"
    )


def write_markdown(table: pl.DataFrame, stats: pl.DataFrame, path: Path) -> None:
    lines = [
        "| model | threshold | runs | pooled: slope [m/s^2 per Hz], scatter [m/s^2] "
        "| within piles: slope, scatter |",
        "|---|---|---|---|---|",
    ]
    for r in trends(table).iter_rows(named=True):
        fits = [
            f"{_number(r[f'{fit}_slope'], 3)} +- {_number(r[f'{fit}_error'], 3)}, "
            f"{_number(r[f'{fit}_scatter'])}"
            for fit in ("pooled", "within")
        ]
        lines.append(
            f"| {r['model'].upper()} | {THRESHOLDS[r['threshold']]} | {r['runs']} | "
            + " | ".join(fits)
            + " |"
        )
    lines += [
        "",
        "| model | f [Hz] | seeds | " + " | ".join(THRESHOLDS.values()) + " | U_ov at 4 m/s^2 [m] "
        "| U_ov / (r Phi_ov) | eq. 9 for onset 0.1 / dilation +1 % |",
        "|---|---|---|" + "---|" * len(THRESHOLDS) + "---|---|---|",
    ]
    for r in stats.iter_rows(named=True):
        cells = [
            f"{_number(r[f'{n}_median'])} ({_number(r[f'{n}_mean'])} +- "
            f"{_number(r[f'{n}_std'])}, {r[f'{n}_n']})"
            for n in THRESHOLDS
        ]
        eq9 = []
        for name in ("onset_tenth", "dilation_1pct"):
            s = static_threshold(stats, r["model"], name)
            value = (
                None
                if s is None
                else theory.failure_acceleration_from_threshold(
                    s, GRAIN_SIZE[r["model"]], r["frequency"]
                )
            )
            eq9.append(_number(value))
        f = "ramp" if r["frequency"] == 0.0 else f"{r['frequency']:g}"
        lines.append(
            f"| {r['model'].upper()} | {f} | {r['seeds']} | " + " | ".join(cells) + " | "
            f"{_number(r['u_ov_at_4_mean'], 1)} +- {_number(r['u_ov_at_4_std'], 1)} | "
            f"{_number(r['u_over_r_phi_mean'])} +- {_number(r['u_over_r_phi_std'])} | "
            + " / ".join(eq9)
            + " |"
        )
    lines += [
        "",
        "(thresholds in m/s^2: the median over the seeds, a seed that did not reach the level "
        "counting as above the others, '-' when half or more did not; in brackets the mean "
        "+- standard deviation over those that did, and their number)",
        "",
        "| model | seed | f [Hz] | onset 0.1 / 0.5 | dilation +0.5 % / +1 % | U_ov at 4 [m] "
        "| U_ov / (r Phi_ov) | status | wall [s] |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    for r in table.sort("model", "frequency", "seed").iter_rows(named=True):
        f = "ramp" if r["frequency"] == 0.0 else f"{r['frequency']:g}"
        lines.append(
            f"| {r['model'].upper()} | {r['seed']} | {f} "
            f"| {_number(r['onset_tenth'])} / {_number(r['onset_half'])} "
            f"| {_number(r['dilation_0.5pct'])} / {_number(r['dilation_1pct'])} "
            f"| {_number(r['u_ov_at_4'], 1)} | {_number(r['u_over_r_phi'])} | {r['status']} "
            f"| {_number(r['wall_time'], 0)} |"
        )
    path.write_text("\n".join(lines) + "\n")


def main(argv: list[str] | None = None) -> pl.DataFrame:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--out", type=Path, default=Path("out/sweep_embankments"))
    parser.add_argument("--models", nargs="+", choices=emb.MODELS, default=list(emb.MODELS))
    parser.add_argument("--seeds", type=int, nargs="+", default=SEEDS)
    parser.add_argument("--frequencies", type=float, nargs="+", default=FREQUENCIES, help="[Hz]")
    parser.add_argument("--duration", type=float, default=emb.DURATION, help="of each run [s]")
    parser.add_argument("--rate", type=float, default=emb.RATE, help="amplitude growth [m/s^3]")
    parser.add_argument("--scenes", type=Path, default=None, help="pile cache (default OUT/scenes)")
    parser.add_argument("--quick", action="store_true", help="60-grain piles (a smoke test)")
    parser.add_argument("--workers", type=int, default=None, help="local processes")
    parser.add_argument("--scheduler", default=None, help="a Dask scheduler address")
    args = parser.parse_args(argv)
    scenes = args.scenes or args.out / "scenes"
    # Build every pile here first: two workers must not build the same one at once. A
    # pile that does not settle within the builder's time is left out, and said so.
    grid = []
    for model in args.models:
        for seed in args.seeds:
            try:
                emb.base_scene(model, seed, scenes, quick=args.quick)
            except RuntimeError as error:
                print(f"model {model.upper()} seed {seed} left out: {error}", flush=True)
                continue
            grid += [
                {
                    "model": model,
                    "seed": seed,
                    "frequency": f,
                    "rate": args.rate,
                    "scenes": str(scenes),
                    "quick": args.quick,
                }
                for f in sorted(set(args.frequencies))
            ]
    table = deem.sweep(
        make_scene,
        grid,
        duration=args.duration,
        record_every=emb.RECORD,
        particles_every=emb.SNAPSHOT,
        out=args.out,
        workers=args.workers,
        client=args.scheduler,
        measure=emb.thresholds,
    )
    failed = table.filter(pl.col("status") != "ok")
    for r in failed.iter_rows(named=True):
        print(f"failed: model {r['model']} seed {r['seed']} {r['frequency']:g} Hz: {r['error']}")
    ok = table.filter(pl.col("status") == "ok")
    stats = statistics(ok)
    ok.drop("scenes").write_csv(args.out / "embankments_sweep.csv")
    write_markdown(ok, stats, args.out / "embankments_sweep.md")
    plot_thresholds(ok, stats, args.rate * args.duration, args.out / "fig16_embankments.png")
    plot_progress(ok, args.out / "fig16_progress.png")
    print((args.out / "embankments_sweep.md").read_text())
    return table


if __name__ == "__main__":
    main()
