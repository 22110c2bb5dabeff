"""The paper's experiments (section 2, Figs. 4, 5 and 16): LAT embankments under liquid.

    python examples/lat_embankments.py --out out/lat [--size medium] [--seeds 0 1]
        [--frequencies 2 5 10] [--rate 1.97] [--variants still dry cm0 cm1.1] [--top 3.0]

Builds (once, cached under out/piles) `deem.builders.lat_embankment` piles of crushed
glass, 90 mm high with 1:2.72 slopes, dry and settled again under the LAT liquid
(`deem.builders.lat_liquid`), shakes each with a growing sine at ``--rate`` [m/s^3]
(the experiments' 4 gal/s is 0.04; the paper's DEM 1.97) up to ``--top`` [m/s^2] at
each frequency, several seeds per point (`deem.sweep`), and measures (the measures of
examples/fig08_14_embankments.py, `thresholds`):

- ``onset_tenth``: the surface slip onset, the amplitude at which the period-mean
  displacement of the surface grains passes a tenth of their mean minor axis (Fig. 16's
  lower curve, "surface failure initiated");
- ``onset_half``: half of it, the whole surface sliding (Fig. 16's open circles);
- ``dilation_0.5pct``, ``dilation_1pct``: the amplitude at which the cross-section's
  area ratio first exceeds 1.005 and 1.01 (Fig. 5's dilation).

Variants: ``still`` (the experiment: potential-flow added mass, still tank), ``dry``
(the same pile without liquid), ``cm0`` and ``cm1.1`` (isotropic added mass, eq. 10's
C_m = 0 and 1.1), ``with_base`` (a closed box: the liquid moves with the base),
``nodrag`` (the still liquid without viscosity or form drag: buoyancy, push and added
mass only), ``hindered`` (the still liquid with Di Felice's hindered drag over cells of
twice the widest grain, the least the scene check accepts).

Writes out/lat/<tag>/ (the sweep), lat_thresholds.csv / .md (each run and the mean and
scatter per point), fig05_dilation.png, fig16_thresholds.png (deem's thresholds beside
eq. 9 with g'(theta0 - theta) = 25 gal fine, 30 gal medium, C_m = 0 and 1.1).
"""

from __future__ import annotations

import argparse
import sys
import time as clock
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
import polars as pl

import deem
from deem import builders, checks, measure, theory
from deem.assembly import Assembly

sys.path.insert(0, str(Path(__file__).resolve().parent))
import fig08_14_embankments as fig08_14  # noqa: E402

DT = 5e-6  # [s]: a third of the piles' damped critical step (1.4e-5 .. 1.5e-5 s)
RECORD = 0.005  # [s] step records
SNAPSHOT = 0.01  # [s] particle snapshots: a tenth of the period at 10 Hz
STATIC = {"fine": 0.25, "medium": 0.30}  # [m/s^2]: the paper's g'(theta0 - theta)
LIQUID_GAMMA = builders.lat.LAT_LIQUID_DENSITY / 1000.0  # specific gravity of the liquid
GLASS_GAMMA = builders.lat.GLASS_DENSITY / 1000.0
VARIANTS = {
    "still": {},
    "cm0": {"added_mass": "isotropic", "added_mass_coefficient": 0.0},
    "cm1.1": {"added_mass": "isotropic", "added_mass_coefficient": 1.1},
    "with_base": {"motion": "with_base"},
    "nodrag": {"viscosity": 0.0, "form_drag": 0.0},
    "hindered": {},  # hindered_cell: twice the pile's widest grain, `hindered_cell`
}


def pile(
    size: str, seed: int, piles: Path, wet: bool, settle_dt: float | None = None
) -> deem.Scene:
    """The seed's pile, dry or settled under the LAT liquid, built once. The liquid's
    settling is stepped at the dry pile's deposition step, or at ``settle_dt`` [s] if
    given (the fine pile's deposition step, 2e-7 s, makes it hours long)."""
    name = "dry" if not wet else "wet" if settle_dt is None else f"wet_dt{settle_dt:g}"
    path = piles / f"{size}_seed{seed}_{name}.toml"
    if not path.exists():
        path.parent.mkdir(parents=True, exist_ok=True)
        dry = pile(size, seed, piles, False) if wet else builders.lat_embankment(size, seed=seed)
        scene = dry
        if wet:
            liquid = dry.replace(fluid=builders.lat_liquid(size), dt=settle_dt or dry.dt)
            scene = builders.settle(liquid).rezero()
        scene.save(path)
    return deem.Scene.load(path)


def make_scene(
    size: str,
    seed: int,
    variant: str,
    frequency: float,
    rate: float,
    start: float,
    piles: str,
    dt: float = DT,
    settle_dt: float | None = None,
) -> deem.Scene:
    """A sweep point: the seed's pile in ``variant`` under the growing sine, its clock
    started where the amplitude is ``start`` [m/s^2] (the pile at rest there), stepped
    at ``dt`` [s] (``settle_dt``: `pile`'s)."""
    base = pile(size, seed, Path(piles), variant != "dry", settle_dt)
    if variant != "dry":
        options = dict(VARIANTS[variant])
        if variant == "hindered":
            options["hindered_cell"] = hindered_cell(base)
        base = base.replace(fluid=builders.lat_liquid(size, **options))
    excitation = deem.GrowingSine(rate, frequency, (1.0, 0.0))
    return base.replace(excitation=excitation, dt=dt, time=start / rate)


def hindered_cell(scene: deem.Scene) -> float:
    """The smallest cell [m] the scene check accepts: twice the widest grain, so that
    a cell still holds a few grains' centres."""
    return checks.least_hindered_cell(Assembly(scene))


def thresholds(result: deem.Result) -> dict[str, float | None]:
    """examples/fig08_14_embankments.py's thresholds (a `deem.sweep` measure)."""
    return fig08_14.thresholds(result)


def eq9(size: str, frequency: float, c_m: float) -> float:
    """Eq. 9 with the paper's g'(theta0 - theta) and g' from eq. 10, L the mean grain."""
    g_prime = theory.effective_gravity(GLASS_GAMMA, LIQUID_GAMMA, c_m)
    grain = builders.LAT_THICKNESS[size]
    return float(
        theory.failure_acceleration_from_threshold(STATIC[size], grain, frequency, g_prime)
    )


def summary(table: pl.DataFrame) -> pl.DataFrame:
    """Mean, standard deviation and count over seeds per (variant, frequency, rate)."""
    measures = ["onset_tenth", "onset_half", "dilation_0.5pct", "dilation_1pct"]
    return (
        table.group_by(["variant", "frequency", "rate"])
        .agg(
            [pl.col(m).mean().alias(f"{m}_mean") for m in measures]
            + [pl.col(m).std().alias(f"{m}_std") for m in measures]
            + [pl.len().alias("seeds")]
        )
        .sort(["rate", "variant", "frequency"])
    )


def plot_thresholds(table: pl.DataFrame, size: str, path: Path) -> None:
    """Each variant's onsets (filled) and whole-surface slides (open) against frequency,
    every run faint and the mean over seeds with its standard deviation, beside eq. 9."""
    fig, ax = plt.subplots(figsize=(6.5, 4.8))
    f = np.linspace(0.5, 10.5, 50)
    for c_m, style in ((0.0, "k-"), (1.1, "k--")):
        ax.plot(f, [eq9(size, x, c_m) for x in f], style, lw=1, label=f"eq. 9, C_m = {c_m}")
    variants = sorted(set(table["variant"]))
    for k, variant in enumerate(variants):
        shift = 0.25 * (k - 0.5 * (len(variants) - 1))  # [Hz], so the bars do not overlap
        rows = table.filter(pl.col("variant") == variant)
        for name, marker, filled in (("onset_tenth", "o", True), ("onset_half", "s", False)):
            runs = rows.drop_nulls(name)
            face = f"C{k}" if filled else "none"
            ax.scatter(
                runs["frequency"] + shift,
                runs[name],
                s=10,
                marker=marker,
                alpha=0.35,
                facecolors=face,
                edgecolors=f"C{k}",
            )
            means = runs.group_by("frequency").agg(
                pl.col(name).mean().alias("mean"), pl.col(name).std().alias("std")
            )
            ax.errorbar(
                means["frequency"] + shift,
                means["mean"],
                yerr=means["std"].fill_null(0.0),
                fmt=marker,
                color=f"C{k}",
                mfc=face,
                capsize=3,
                label=f"{variant}: {'onset' if filled else 'whole surface'}",
            )
    ax.set_xlabel("frequency [Hz]")
    ax.set_ylabel("base acceleration [m/s^2]")
    ax.set_title(f"{size} glass: surface slip onset and whole-surface slide")
    ax.legend(fontsize=7, ncol=3, loc="upper center", bbox_to_anchor=(0.5, -0.14))
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def plot_dilation(out: Path, table: pl.DataFrame, path: Path) -> None:
    fig, ax = plt.subplots(figsize=(6, 4))
    for k, row in enumerate(table.iter_rows(named=True)):
        result = deem.Result.load(out / "runs" / row["point"])
        d = measure.dilation(result)
        ax.plot(
            d["amplitude"],
            d["area_ratio_mean"],
            color=f"C{k % 10}",
            lw=0.8,
            label=f"{row['variant']} {row['frequency']:g} Hz seed {row['seed']}",
        )
    ax.set_xlabel("base acceleration amplitude [m/s^2]")
    ax.set_ylabel("area / static area")
    ax.legend(fontsize=6)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def main(argv: list[str] | None = None) -> pl.DataFrame:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=Path("out/lat"))
    parser.add_argument("--size", choices=sorted(builders.LAT_GRAINS), default="medium")
    parser.add_argument("--seeds", type=int, nargs="+", default=[0, 1])
    parser.add_argument("--frequencies", type=float, nargs="+", default=[2.0, 5.0, 10.0])
    parser.add_argument("--rate", type=float, default=builders.lat.PAPER_DEM_RATE)
    parser.add_argument("--variants", nargs="+", default=["still", "dry"])
    parser.add_argument("--top", type=float, default=3.0, help="last amplitude [m/s^2]")
    parser.add_argument("--start", type=float, default=0.0, help="first amplitude [m/s^2]")
    parser.add_argument("--piles", type=Path, default=None, help="default: OUT/piles")
    parser.add_argument("--dt", type=float, default=DT, help="time step [s]")
    parser.add_argument(
        "--settle-dt", type=float, default=None, help="step of the liquid's settling [s]"
    )
    parser.add_argument("--workers", type=int, default=None)
    args = parser.parse_args(argv)
    piles = args.piles or args.out / "piles"
    started = clock.perf_counter()
    for seed in args.seeds:  # built here once, not by every worker
        pile(args.size, seed, piles, True, args.settle_dt)
    built = clock.perf_counter() - started
    grid = {
        "size": [args.size],
        "seed": args.seeds,
        "variant": args.variants,
        "frequency": args.frequencies,
        "rate": [args.rate],
        "start": [args.start],
        "piles": [str(piles)],
        "dt": [args.dt],
        "settle_dt": [args.settle_dt],
    }
    tag = f"{args.size}_{args.rate:g}_{args.start:g}-{args.top:g}_{'-'.join(args.variants)}"
    if args.dt != DT:
        tag += f"_dt{args.dt:g}"
    started = clock.perf_counter()
    table = deem.sweep(
        make_scene,
        grid,
        duration=(args.top - args.start) / args.rate,
        record_every=RECORD,
        particles_every=SNAPSHOT,
        out=args.out / tag,
        workers=args.workers,
        measure=thresholds,
    )
    ran = clock.perf_counter() - started
    table.write_csv(args.out / f"{tag}_runs.csv")
    stats = summary(table)
    stats.write_csv(args.out / f"{tag}_thresholds.csv")
    with pl.Config(tbl_rows=-1, tbl_cols=-1, float_precision=3):
        print(stats)
    plot_thresholds(table, args.size, args.out / f"{tag}_fig16_thresholds.png")
    plot_dilation(args.out / tag, table, args.out / f"{tag}_fig05_dilation.png")
    print(f"piles {built:.0f} s, {len(table)} runs {ran:.0f} s wall")
    return table


if __name__ == "__main__":
    main()
