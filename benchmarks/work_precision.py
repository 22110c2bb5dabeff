"""Work-precision diagram: the error of tracked quantities against wall time over a
ladder of time steps, for the paper's single ellipse on a slope and for a small pile.

    python benchmarks/work_precision.py --out out/work_precision
    python benchmarks/work_precision.py --scenes ellipse ratchet --methods chord,perram-wertheim

Each scene runs at every rung of a ladder of time steps (halving from the largest) and
once at a reference step ``--refine`` times smaller than the smallest rung. The error of
a quantity at a rung is its distance to the reference run's value over the quantity's
scale (the ``scale`` column: a grain size, 1 rad, or the reference value itself); the
observed order between successive rungs is ``log2(e_k / e_k+1)``, and a least-squares
fit ``e = C (dt / dt_crit)^p`` over the rungs, with ``dt_crit`` the scene check's
critical step (`deem.checks.critical_time_step`), gives the step for a target error.
Wall time is that of `deem.Simulation.run` on one thread (the fastest of three runs
where a run takes under 1 s). Writes ``table.csv``,
``table.md``, ``fits.csv``, ``fits.md`` and ``work_precision.png`` under ``--out``; the
pile is deposited once and cached there (``pile.json``).

The scenes (docs/accuracy.md says why these quantities and times):

- ``ellipse``: Fig. 6: a 3:2 ellipse (a = 15, b = 10 mm) at its rest state on a 3:10
  slope, Table 1 as printed (as examples/fig06_07_single_ellipse.py), shaken
  horizontally by 1.97 t sin(2 pi 4 t) m/s^2. It rocks until its rolling threshold
  (216 gal, t = 1.1 s), then rolls and tumbles. Tracked: its displacement along the
  slope and its rotation (each over its reference value) at t = 1.0 s (rocking) and
  1.5 s (rolling, with bounces); later the tumbling run diverges between time steps.
- ``ratchet``: the same grain with mu = 10, shaken at 20 Hz up to 10 m/s^2 (t = 5.08 s):
  it rocks without ever sliding or leaving the slope, so the error of its displacement
  along the slope at the end is the ratchet of the tangential increment's staging
  (issue 6). Tracked: that displacement at t = 5.05 s (9.95 m/s^2), over 1 mm.
- ``model_a``, ``model_b``: the paper's embankments (`deem.builders.model_a` / ``model_b``,
  seed 0, cached as ``model_a.json`` / ``model_b.json``), shaken from their built state by
  1.97 t sin(2 pi 5 t) m/s^2. Tracked: U_ov and Phi_ov at 0.125 and 0.25 s (over their
  reference values). Not in the default ``--scenes``: each reference
  is 200,000 steps of 500 grains.
- ``pile``: 58 ellipses of model A's grains (`deem.builders.MODEL_A_GRAINS`) deposited
  in a 20 cm box, preset material, shaken by 1.97 t sin(2 pi 5 t) m/s^2. Tracked:
  U_ov and Phi_ov (over their reference values) and the dilation area_ratio - 1 (over
  its reference value) at t = 0.25 and 0.5 s; by 1 s the grain-by-grain trajectories
  have diverged between time steps (a pile is chaotic) and even these sums do not
  converge.

``--methods`` is the contact-method axis (``deem.Scene(contact_method=...)``); only
``chord`` exists until that field lands, and asking for another says so. ``--dashpots``
is the dashpot axis (``deem.Scene(dashpot=...)``, docs/design.md section 18), each
measured against the same reference run (the first dashpot's); ``--coarser N`` adds N
rungs above the ladder (twice, four times ... its largest step), where only a dashpot
stable beyond the damped limit is expected to converge; ``--ladder`` replaces the
scenes' ladders by the steps given. Beside the wall time each run's
CPU time (``time.process_time``, one thread) is kept: on a loaded machine it is the
fairer cost. ``work_precision_panels.png``: one panel per scene, the largest error over
the scene's quantities against CPU time, one line per method and dashpot.
"""

from __future__ import annotations

import argparse
import dataclasses
import math
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import matplotlib
import matplotlib.ticker

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
import polars as pl

import deem
from deem import builders, checks
from deem.scenario import DASHPOTS

SLOPE = 0.3
UPSLOPE = np.array([1.0, SLOPE]) / math.hypot(1.0, SLOPE)
RATE = 1.97  # m/s^3, the paper's growing sine


@dataclass(frozen=True)
class Quantity:
    """A tracked number: ``name`` at ``time`` [s], its error over ``scale``
    (None: over the reference value)."""

    name: str
    time: float
    scale: float | None


@dataclass(frozen=True)
class Case:
    """A scene of the diagram.

    Attributes:
        name: the ``--scenes`` name.
        build: the scene (any ``dt``; the ladder replaces it), given the out directory.
        ladder: time steps [s], largest first.
        duration: simulated time of a run [s].
        quantities: what is tracked.
        measure: the values of ``quantities`` from a run's result.
    """

    name: str
    build: Callable[[Path], deem.Scene]
    ladder: tuple[float, ...]
    duration: float
    quantities: tuple[Quantity, ...]
    measure: Callable[[deem.Result, tuple[Quantity, ...]], list[float]]


def _snapshot(result: deem.Result, t: float) -> dict:
    """Particle 0's snapshot row nearest to ``t``."""
    p = result.particles.filter(pl.col("id") == 0)
    k = int(np.argmin(np.abs(p["time"].to_numpy() - t)))
    return p.row(k, named=True)


def _record(result: deem.Result, t: float) -> dict:
    s = result.steps
    k = int(np.argmin(np.abs(s["time"].to_numpy() - t)))
    return s.row(k, named=True)


def _grain_measure(result: deem.Result, quantities: tuple[Quantity, ...]) -> list[float]:
    values = []
    for q in quantities:
        row = _snapshot(result, q.time)
        if q.name.startswith("displacement"):
            values.append(float(UPSLOPE @ (row["ux"], row["uy"])))
        else:
            values.append(float(row["rotation"]))
    return values


def _pile_measure(result: deem.Result, quantities: tuple[Quantity, ...]) -> list[float]:
    values = []
    for q in quantities:
        row = _record(result, q.time)
        values.append(row["area_ratio"] - 1.0 if q.name == "dilation" else row[q.name])
    return values


def ellipse_scene(_: Path, friction: float = 1.0, frequency: float = 4.0) -> deem.Scene:
    """The Fig. 6 grain, Table 1 as printed, shaken at ``frequency``."""
    material = dataclasses.replace(deem.Material.konagai1996(), friction=friction)
    return builders.ellipse_on_slope(
        0.015,
        0.010,
        SLOPE,
        material=material,
        dt=1e-4,
        excitation=deem.GrowingSine(RATE, frequency, (1.0, 0.0)),
    )


def pile_scene(out: Path) -> deem.Scene:
    """58 ellipses deposited in a 20 cm box (cached in ``out/pile.json``), shaken."""
    path = out / "pile.json"
    if not path.exists():
        builders.deposit(builders.MODEL_A_GRAINS, width=0.2, depth=0.1, seed=1).save(path)
    return deem.Scene.load(path).replace(excitation=deem.GrowingSine(RATE, 5.0, (1.0, 0.0)))


def embankment_scene(out: Path, model: str) -> deem.Scene:
    """The paper's model A or B, seed 0 (cached in ``out/model_<model>.json``), shaken
    from its built state by 1.97 t sin(2 pi 5 t) m/s^2."""
    path = out / f"model_{model}.json"
    if not path.exists():
        getattr(builders, f"model_{model}")(0).save(path)
    scene = deem.Scene.load(path).replace(continuation=None)
    return scene.replace(excitation=deem.GrowingSine(RATE, 5.0, (1.0, 0.0)))


EMBANKMENT_QUANTITIES = (
    Quantity("u_ov", 0.125, None),
    Quantity("phi_ov", 0.125, None),
    Quantity("u_ov", 0.25, None),
    Quantity("phi_ov", 0.25, None),
)

CASES = {
    "ellipse": Case(
        "ellipse",
        ellipse_scene,
        (4e-4, 2e-4, 1e-4, 5e-5, 2.5e-5),
        1.5,
        (
            Quantity("displacement (rocking)", 1.0, None),
            Quantity("rotation (rocking)", 1.0, None),
            Quantity("displacement (rolling)", 1.5, None),
            Quantity("rotation (rolling)", 1.5, None),
        ),
        _grain_measure,
    ),
    "ratchet": Case(
        "ratchet",
        lambda out: ellipse_scene(out, friction=10.0, frequency=20.0),
        (4e-4, 2e-4, 1e-4, 5e-5, 2.5e-5),
        10.0 / RATE,
        (Quantity("displacement (ratchet)", 5.05, 1e-3),),
        _grain_measure,
    ),
    "pile": Case(
        "pile",
        pile_scene,
        (8e-5, 4e-5, 2e-5, 1e-5, 5e-6),
        0.5,
        (
            Quantity("u_ov", 0.25, None),
            Quantity("phi_ov", 0.25, None),
            Quantity("dilation", 0.25, None),
            Quantity("u_ov", 0.5, None),
            Quantity("phi_ov", 0.5, None),
            Quantity("dilation", 0.5, None),
        ),
        _pile_measure,
    ),
    # The paper's embankments over a short horizon (docs/accuracy.md, issue 19).
    "model_a": Case(
        "model_a",
        lambda out: embankment_scene(out, "a"),
        (8e-5, 4e-5, 2e-5, 1e-5),
        0.25,
        EMBANKMENT_QUANTITIES,
        _pile_measure,
    ),
    "model_b": Case(
        "model_b",
        lambda out: embankment_scene(out, "b"),
        (1.6e-4, 8e-5, 4e-5, 2e-5, 1e-5),
        0.25,
        EMBANKMENT_QUANTITIES,
        _pile_measure,
    ),
}


def with_method(scene: deem.Scene, method: str) -> deem.Scene:
    """``scene`` with contact method ``method``; a clear error while deem has only one."""
    if "contact_method" not in {f.name for f in dataclasses.fields(deem.Scene)}:
        if method == "chord":
            return scene
        raise SystemExit(
            f"--methods {method}: this deem has no deem.Scene(contact_method=...) yet "
            "(only the paper's chord method); run with --methods chord"
        )
    return scene.replace(contact_method=method)


def run(scene: deem.Scene, case: Case, dt: float) -> tuple[list[float], float, int, float]:
    """Values of ``case``'s quantities at step ``dt``, the wall time of the run [s], its
    step count and its CPU time [s]. A run that fails (`deem.UnstableError`) gives NaN
    values."""
    scene = scene.replace(dt=dt)
    walls, cpus = [], []
    # Runs under a second are repeated (three in all) and the fastest kept: on a shared
    # machine a single short run's time is mostly noise.
    while not walls or (len(walls) < 3 and max(walls) < 1.0):
        # The check refuses only beyond 2/omega; a step beyond the damped limit is the
        # point of the coarser rungs.
        sim = deem.Simulation(scene, threads=1, check=False)
        started, cpu = time.perf_counter(), time.process_time()
        try:
            result = sim.run(case.duration, record_every=0.01, particles_every=0.05, progress=False)
        except deem.UnstableError:
            return [math.nan] * len(case.quantities), math.nan, sim.step, math.nan
        walls.append(time.perf_counter() - started)
        cpus.append(time.process_time() - cpu)
    return case.measure(result, case.quantities), min(walls), sim.step, min(cpus)


def ladder_table(
    case: Case,
    method: str,
    out: Path,
    refine: int,
    dashpots: tuple[str, ...] = ("predicted",),
    coarser: int = 0,
) -> pl.DataFrame:
    """One row per dashpot, rung and quantity: dt, dt / dt_crit, value, reference, error,
    wall and CPU time."""
    scene = with_method(case.build(out), method).replace(dashpot=dashpots[0])
    critical = checks.critical_time_step(scene)
    reference, ref_wall, _, _ = run(scene, case, case.ladder[-1] / refine)
    print(
        f"{case.name} / {method}: reference at dt = {case.ladder[-1] / refine:.3g} s "
        f"in {ref_wall:.1f} s"
    )
    ladder = tuple(case.ladder[0] * 2**k for k in range(coarser, 0, -1)) + case.ladder
    rows = []
    for dashpot, dt in ((d, dt) for d in dashpots for dt in ladder):
        values, wall, steps, cpu = run(scene.replace(dashpot=dashpot), case, dt)
        for q, value, ref in zip(case.quantities, values, reference, strict=True):
            scale = q.scale if q.scale is not None else abs(ref)
            rows.append(
                {
                    "scene": case.name,
                    "method": method,
                    "dashpot": dashpot,
                    "quantity": q.name,
                    "time": q.time,
                    "dt": dt,
                    "dt_over_critical": dt / critical,
                    "value": value,
                    "reference": ref,
                    "scale": scale,
                    "error": abs(value - ref) / scale,
                    "wall": wall,
                    "cpu": cpu,
                    "steps": steps,
                    "reference_dt": case.ladder[-1] / refine,
                }
            )
        print(f"  {dashpot}, dt = {dt:.3g} s: {wall:.2f} s wall, {cpu:.2f} s CPU")
    table = pl.DataFrame(rows)
    # Observed order between this rung and the next smaller one.
    order = ("dashpot", "quantity", "time", "dt")
    return table.sort(order, descending=[False, False, False, True]).with_columns(
        (pl.col("error") / pl.col("error").shift(-1))
        .log(2.0)
        .over("dashpot", "quantity", "time")
        .alias("order")
    )


def fits(table: pl.DataFrame) -> pl.DataFrame:
    """``e = C (dt / dt_crit)^p`` by least squares in log-log per quantity, and the
    ``dt / dt_crit`` that gives errors of 1e-2, 1e-3 and 1e-4."""
    rows = []
    keys = table.select("scene", "method", "dashpot", "quantity", "time").unique(
        maintain_order=True
    )
    for key in keys.iter_rows(named=True):
        part = table.filter(**key).filter(pl.col("error") > 0, pl.col("error").is_finite())
        if part.height < 2:
            continue
        x, y = np.log(part["dt_over_critical"].to_numpy()), np.log(part["error"].to_numpy())
        p, log_c = np.polyfit(x, y, 1)
        row = {**key, "order": float(p), "constant": float(math.exp(log_c))}
        for e in (1e-2, 1e-3, 1e-4):
            row[f"dt_over_critical_for_{e:g}"] = float(math.exp((math.log(e) - log_c) / p))
        rows.append(row)
    return pl.DataFrame(rows)


def plot(table: pl.DataFrame, path: Path) -> None:
    """Error against wall time (top) and against dt / dt_crit (bottom), one column per
    scene, a line per quantity and method."""
    scenes = table["scene"].unique(maintain_order=True).to_list()
    fig, axes = plt.subplots(2, len(scenes), figsize=(5.5 * len(scenes), 8.5), squeeze=False)
    for column, scene in enumerate(scenes):
        part = table.filter(pl.col("scene") == scene)
        keys = part.select("method", "dashpot", "quantity", "time").unique(maintain_order=True)
        for key in keys.iter_rows(named=True):
            line = part.filter(**key).sort("dt", descending=True)
            label = f"{key['quantity']} at {key['time']:g} s [{key['method']}, {key['dashpot']}]"
            fitted = fits(line)
            if fitted.height:
                label += f", fitted order {fitted['order'][0]:.1f}"
            for ax, x in zip(axes[:, column], ("wall", "dt_over_critical"), strict=True):
                ax.loglog(line[x], line["error"], "o-", label=label)
            for w, e, dt in zip(line["wall"], line["error"], line["dt"], strict=True):
                axes[0, column].annotate(
                    f"{dt:.2g}", (w, e), fontsize=6, xytext=(3, 3), textcoords="offset points"
                )
        axes[0, column].set_xlabel("wall time [s] (1 thread; labels: dt [s])")
        axes[1, column].set_xlabel("dt / critical step")
        axes[0, column].set_title(scene)
        for ax in axes[:, column]:
            ax.set_ylabel("error / scale (docs/accuracy.md)")
            ax.grid(alpha=0.3, which="both")
        axes[0, column].legend(fontsize=6)
    fig.suptitle("deem work-precision: error against a reference run")
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


#: One colour per line of `plot_panels`, the same in every panel.
COLOURS = {"deem, predicted": "C0", "deem, implicit": "C1", "LAMMPS": "C2"}


def plot_panels(table: pl.DataFrame, path: Path, lammps: pl.DataFrame | None = None) -> None:
    """One panel per scene: the largest error over its quantities at each rung against
    the run's CPU time, one line per method and dashpot (a failed run leaves a gap),
    the steps halving along each line from the labelled largest. ``lammps``: the
    ``ladder.csv`` of benchmarks/work_precision_lammps.py, drawn as one more panel (the
    shaken disk pile, each engine's own error)."""
    scenes = table["scene"].unique(maintain_order=True).to_list()
    count = len(scenes) + (lammps is not None)
    fig, axes = plt.subplots(1, count, figsize=(4.6 * count, 4.2), squeeze=False)
    if lammps is not None:
        ax = axes[0, -1]
        for k, engine in enumerate(lammps["engine"].unique(maintain_order=True)):
            line = lammps.filter(pl.col("engine") == engine, pl.col("own error").is_finite())
            ax.loglog(line["cpu"], line["own error"], "o-", label=engine, color=COLOURS[engine])
            if k == 0:  # the steps are the same on every line: labelled once
                ax.annotate(
                    f"{line['dt'][0]:.2g} s",
                    (line["cpu"][0], line["own error"][0]),
                    fontsize=7,
                    xytext=(-8, -12),
                    textcoords="offset points",
                )
        ax.xaxis.set_minor_formatter(matplotlib.ticker.NullFormatter())
        ax.set_title("shaken disk pile (500 disks, 20 ms)")
        ax.set_xlabel("CPU time of the run [s] (one core)")
        ax.set_ylabel("rms distance from its engine's reference / mean radius", fontsize=8)
        ax.grid(alpha=0.3, which="both")
        ax.legend(fontsize=8, loc="upper right")
    for ax, scene in zip(axes[0], scenes, strict=False):
        part = table.filter(pl.col("scene") == scene)
        worst = (
            part.group_by("method", "dashpot", "dt", maintain_order=True)
            .agg(pl.col("error").max(), pl.col("cpu").first())
            .sort("dt", descending=True)
        )
        keys = worst.select("method", "dashpot").unique().sort("dashpot", descending=True)
        for k, key in enumerate(keys.iter_rows(named=True)):
            line = worst.filter(**key)
            name = f"deem, {key['dashpot']}"
            ax.loglog(line["cpu"], line["error"], "o-", label=name, color=COLOURS.get(name))
            # The largest step only, once (the steps halve along each line, the same on
            # every line), so that no labels overlap.
            if k == 0:
                ax.annotate(
                    f"{line['dt'][0]:.2g} s",
                    (line["cpu"][0], line["error"][0]),
                    fontsize=7,
                    xytext=(5, -3),
                    textcoords="offset points",
                )
        ax.xaxis.set_minor_formatter(matplotlib.ticker.NullFormatter())
        ax.set_title(scene)
        ax.set_xlabel("CPU time of the run [s] (1 thread)")
        ax.grid(alpha=0.3, which="both")
        ax.legend(fontsize=8, loc="upper right")
    axes[0, 0].set_ylabel("largest relative error over the scene's quantities")
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def markdown(table: pl.DataFrame, columns: list[str]) -> str:
    def cell(v) -> str:
        if v is None or (isinstance(v, float) and not math.isfinite(v)):
            return "-"
        return f"{v:.3g}" if isinstance(v, float) else str(v)

    lines = ["| " + " | ".join(columns) + " |", "|" + "---|" * len(columns)]
    lines += [
        "| " + " | ".join(cell(r[c]) for c in columns) + " |" for r in table.iter_rows(named=True)
    ]
    return "\n".join(lines) + "\n"


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--out", type=Path, default=Path("out/work_precision"))
    parser.add_argument(
        "--scenes", nargs="+", choices=list(CASES), default=["ellipse", "ratchet", "pile"]
    )
    parser.add_argument("--methods", default="chord", help="comma-separated contact methods")
    parser.add_argument(
        "--refine", type=int, default=8, help="reference dt = smallest rung / this (default 8)"
    )
    parser.add_argument(
        "--dashpots",
        default=DASHPOTS[0],
        help=f"comma-separated dashpots ({', '.join(DASHPOTS)}); the first gives the reference",
    )
    parser.add_argument("--coarser", type=int, default=0, help="rungs above the ladder")
    parser.add_argument(
        "--ladder",
        type=float,
        nargs="+",
        help="time steps [s], largest first, in place of each scene's ladder",
    )
    parser.add_argument(
        "--redraw",
        nargs="+",
        type=Path,
        help="only redraw work_precision_panels.png from these table.csv files",
    )
    parser.add_argument(
        "--lammps-ladder",
        type=Path,
        help="ladder.csv of benchmarks/work_precision_lammps.py, a panel of its own",
    )
    args = parser.parse_args(argv)
    args.out.mkdir(parents=True, exist_ok=True)
    lammps = pl.read_csv(args.lammps_ladder) if args.lammps_ladder else None
    if args.redraw:
        tables = pl.concat([pl.read_csv(p) for p in args.redraw], how="diagonal")
        plot_panels(tables, args.out / "work_precision_panels.png", lammps)
        return
    methods = [m.strip() for m in args.methods.split(",") if m.strip()]
    for method in methods:  # refuse an unknown method before any run
        with_method(ellipse_scene(args.out), method)
    dashpots = tuple(d.strip() for d in args.dashpots.split(",") if d.strip())
    unknown = set(dashpots) - set(DASHPOTS)
    if unknown:
        raise SystemExit(f"--dashpots: unknown {', '.join(sorted(unknown))}")
    cases = {name: CASES[name] for name in args.scenes}
    if args.ladder:
        ladder = tuple(sorted(args.ladder, reverse=True))
        cases = {name: dataclasses.replace(case, ladder=ladder) for name, case in cases.items()}
    tables = [
        ladder_table(cases[name], method, args.out, args.refine, dashpots, args.coarser)
        for name in cases
        for method in methods
    ]
    table = pl.concat(tables)
    fitted = fits(table)
    table.write_csv(args.out / "table.csv")
    fitted.write_csv(args.out / "fits.csv")
    (args.out / "table.md").write_text(
        markdown(
            table,
            [
                "scene",
                "method",
                "dashpot",
                "quantity",
                "time",
                "dt",
                "dt_over_critical",
                "error",
                "order",
                "wall",
                "cpu",
            ],
        )
    )
    (args.out / "fits.md").write_text(markdown(fitted, fitted.columns))
    plot(table, args.out / "work_precision.png")
    plot_panels(table, args.out / "work_precision_panels.png", lammps)
    with pl.Config(tbl_rows=-1, tbl_cols=-1, tbl_width_chars=250, float_precision=4):
        print(
            table.select(
                "scene", "method", "dashpot", "quantity", "time", "dt", "error", "order", "cpu"
            )
        )
        print(fitted)
    print(f"wrote {args.out}/{{table.csv,table.md,fits.csv,fits.md,work_precision.png}}")


if __name__ == "__main__":
    main()
