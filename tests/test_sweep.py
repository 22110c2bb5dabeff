"""deem.sweep: a small sweep of one ellipse on a shaking slope, locally and on Dask.

Each run is 0.9 s of simulated time (some 20 000 steps, milliseconds of kernel time),
long enough for the grain to roll off (its onset comes at 0.5-0.7 s): the cost of these
tests is the worker processes' start-up.
"""

from __future__ import annotations

import doctest
import functools
import io
import json
import math
import os
import pathlib
import signal
import subprocess
import sys
import time

import numpy as np
import polars as pl
import pytest

import deem
from deem import builders, measure
from deem._core import PanicException
from deem.sweep import RunCounter, point_id, points, run_point

DURATION, RECORD = 0.9, 0.01
GRID = {"frequency": [2.0, 4.0], "a": [0.0075, 0.015]}


def make_scene(frequency: float, a: float) -> deem.Scene:
    """A 3:2 ellipse on the 3:10 slope under a growing sine."""
    excitation = deem.GrowingSine(rate=1.97, frequency=frequency)
    return builders.ellipse_on_slope(a, a * 2.0 / 3.0, 0.3, excitation=excitation)


def serial(params: dict) -> deem.Result:
    scene = make_scene(**params)
    return deem.Simulation(scene).run(DURATION, RECORD, RECORD, progress=False)


def assert_equal_to_serial(table: pl.DataFrame) -> None:
    """Every run's saved tables equal the same scene run alone (default thread count),
    bit for bit (DataFrame.equals compares the floats exactly), and its row holds what
    deem.measure finds on that run."""
    for row in table.iter_rows(named=True):
        saved = deem.Result.load(row["path"])
        alone = serial({"frequency": row["frequency"], "a": row["a"]})
        assert saved.steps.equals(alone.steps), row["point"]
        assert saved.particles.equals(alone.particles), row["point"]
        assert saved.scene == alone.scene
        last = alone.steps.row(-1, named=True)
        mean = measure.dilation(alone)["area_ratio_mean"].to_numpy()
        assert (row["u_ov"], row["phi_ov"], row["dilation"]) == (
            last["u_ov"],
            last["phi_ov"],
            mean[np.isfinite(mean)][-1],  # the last period mean: the breathing removed
        )
        onset = measure.onset(alone, 0)
        assert onset is not None and row["threshold"] == onset.amplitude
        assert row["threshold_time"] == onset.time
        assert row["mode"] == measure.motion(alone, 0, start=onset.time).mode == "rolling"


def test_points_and_ids():
    grid = points({"f": [1, 2], "s": ["x", "y", "z"]})
    assert grid[:2] == [{"f": 1, "s": "x"}, {"f": 1, "s": "y"}] and len(grid) == 6
    ids = {point_id(p) for p in grid}
    assert len(ids) == 6
    # The id depends on the values, not on the order of the keys.
    assert point_id({"s": "x", "f": 1}) == point_id(grid[0])
    with pytest.raises(TypeError, match=r"grid\['f'\] must be a list of values, got 4"):
        points({"f": 4})
    with pytest.raises(ValueError, match="appears twice"):
        points([{"f": 1}, {"f": 1}])
    with pytest.raises(ValueError, match="grid parameter 'status' clashes"):
        points({"status": [1]})
    with pytest.raises(ValueError, match="grid parameter 'f' must be finite, got nan"):
        points({"f": [math.nan]})


def test_refuses_an_inline_function(tmp_path):
    with pytest.raises(TypeError, match="make_scene must be a module-level function"):
        deem.sweep(lambda **p: None, GRID, duration=0.1, record_every=0.01, out=tmp_path)


def test_local_sweep_equals_serial_runs_and_resumes(tmp_path):
    out = tmp_path / "sweep"
    table = deem.sweep(
        make_scene, GRID, duration=DURATION, record_every=RECORD, out=out, workers=2, progress=False
    )
    assert table.height == 4 and (table["status"] == "ok").all()
    assert table.select("frequency", "a").rows() == [
        (f, a) for f in GRID["frequency"] for a in GRID["a"]
    ]
    assert pl.read_parquet(out / "summary.parquet").equals(table)
    assert_equal_to_serial(table)

    # Delete one run: only that point runs again, the others keep their rows untouched.
    gone = table.row(1, named=True)
    rows = {p: (out / "runs" / p / "row.json") for p in table["point"]}
    stamps = {p: path.stat().st_mtime_ns for p, path in rows.items() if p != gone["point"]}
    for path in (out / "runs" / gone["point"]).iterdir():
        path.unlink()
    again = deem.sweep(
        make_scene, GRID, duration=DURATION, record_every=RECORD, out=out, workers=2, progress=False
    )
    assert {p: rows[p].stat().st_mtime_ns for p in stamps} == stamps
    assert rows[gone["point"]].exists()
    assert again.drop("wall_time").equals(table.drop("wall_time"))
    unchanged = again.filter(pl.col("point") != gone["point"])["wall_time"]
    assert unchanged.equals(table.filter(pl.col("point") != gone["point"])["wall_time"])

    # Another plan into the same directory is refused.
    with pytest.raises(ValueError, match="holds another sweep"):
        deem.sweep(make_scene, GRID, duration=0.3, record_every=RECORD, out=out, progress=False)


def failing_scene(frequency: float, a: float) -> deem.Scene:
    """make_scene, except that a = 0.015 at 4 Hz raises and a = 0.015 at 2 Hz returns a
    scene the check refuses (a time step far above the critical one)."""
    if a == 0.015 and frequency == 4.0:
        raise RuntimeError("deliberately broken point")
    scene = make_scene(frequency, a)
    return scene.replace(dt=0.05) if a == 0.015 else scene


def peak_sliding(result: deem.Result) -> dict:
    """An extra column: the most contacts sliding at once."""
    return {"peak_sliding": int(result.steps["sliding_contacts"].max())}


def test_failed_points_are_recorded_and_rerun_on_request(tmp_path):
    sweep = functools.partial(
        deem.sweep,
        failing_scene,
        GRID,
        duration=DURATION,
        record_every=RECORD,
        out=tmp_path,
        progress=False,
        measure=peak_sliding,
    )
    table = sweep()
    assert table.columns[:4] == ["point", "frequency", "a", "peak_sliding"]
    failed = table.filter(pl.col("status") == "failed").sort("frequency")
    assert failed["a"].to_list() == [0.015, 0.015]
    assert failed["error"][0].startswith("scene: DeemError: the scene check failed")
    assert failed["error"][1] == "make_scene: RuntimeError: deliberately broken point"
    assert failed["path"].is_null().all() and failed["u_ov"].is_null().all()
    ok = table.filter(pl.col("status") == "ok")
    assert ok.height == 2 and ok["error"].is_null().all()
    assert_equal_to_serial(ok)
    for row in ok.iter_rows(named=True):
        alone = serial({"frequency": row["frequency"], "a": row["a"]})
        assert row["peak_sliding"] == alone.steps["sliding_contacts"].max()
    assert failed["peak_sliding"].is_null().all()
    row = json.loads((tmp_path / "runs" / failed["point"][1] / "row.json").read_text())
    assert row["status"] == "failed"
    # A resume skips failed points unless asked; asked, it runs them (and they fail again).
    stamp = (tmp_path / "runs" / failed["point"][1] / "row.json").stat().st_mtime_ns
    again = sweep()
    assert (tmp_path / "runs" / failed["point"][1] / "row.json").stat().st_mtime_ns == stamp
    assert again.equals(table)
    sweep(rerun_failed=True)
    assert (tmp_path / "runs" / failed["point"][1] / "row.json").stat().st_mtime_ns != stamp


def test_dask_local_cluster(tmp_path):
    distributed = pytest.importorskip(
        "dask.distributed", reason="dask.distributed not installed (pip install 'deem[dask]')"
    )
    with (
        distributed.LocalCluster(
            n_workers=2, processes=True, threads_per_worker=1, dashboard_address=None
        ) as cluster,
        distributed.Client(cluster) as client,
    ):
        table = deem.sweep(
            failing_scene,
            GRID,
            duration=DURATION,
            record_every=RECORD,
            out=tmp_path,
            client=client,
            progress=False,
        )
        assert table["status"].to_list() == ["ok", "failed", "ok", "failed"]
        assert table["error"][3] == "make_scene: RuntimeError: deliberately broken point"
        assert_equal_to_serial(table.filter(pl.col("status") == "ok"))
        # A scheduler address works too (sweep opens and closes its own client).
        again = deem.sweep(
            failing_scene,
            GRID,
            duration=DURATION,
            record_every=RECORD,
            out=tmp_path,
            client=cluster.scheduler_address,
            progress=False,
            rerun_failed=True,
        )
        assert again.drop("wall_time").equals(table.drop("wall_time"))


def test_docstring_examples():
    failed, _ = doctest.testmod(sys.modules["deem.sweep"])
    assert failed == 0


def test_run_counter_names_failures():
    stream = io.StringIO()  # not a terminal: a line per event
    counter = RunCounter(3, done=1, stream=stream)
    counter.update({"status": "failed", "point": "abc", "error": "make_scene: boom"})
    counter.update({"status": "ok", "point": "def", "error": None})
    lines = stream.getvalue().splitlines()
    assert lines[0].startswith("runs 1/3  failed 0")
    assert lines[1] == "point abc failed: make_scene: boom"
    assert lines[2].startswith("runs 2/3  failed 1") and lines[3].startswith("runs 3/3  failed 1")


def test_import_deem_does_not_import_dask():
    code = "import sys, deem; print(sorted(m for m in ('dask', 'distributed') if m in sys.modules))"
    output = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, check=True
    )
    assert output.stdout.strip() == "[]"


def unstable_scene(frequency: float, a: float) -> deem.Scene:
    """make_scene, except that a = 0.015 at 4 Hz is a scene the check passes but whose run
    goes unstable: a fast small disk shot into a large ellipse ends up inside it."""
    if a == 0.015 and frequency == 4.0:
        scene = deem.Scene(
            particles=[
                deem.Ellipse(0.0, 0.0, 0.05, 0.02),
                deem.Disk(-0.06, 0.0, 0.001, vx=200.0),
            ],
            material=builders.preset_material(),
            gravity=(0.0, 0.0),
            dt=1e-6,
        )
        assert not [f for f in scene.check() if f.severity == "error"]
        return scene
    return make_scene(frequency, a)


def test_an_unstable_point_is_recorded_as_failed_and_the_sweep_goes_on(tmp_path):
    table = deem.sweep(
        unstable_scene, GRID, duration=DURATION, record_every=RECORD, out=tmp_path, progress=False
    )
    assert table["status"].to_list() == ["ok", "ok", "ok", "failed"]
    failed = table.row(3, named=True)
    assert failed["error"].startswith("run: UnstableError: contained pair at step ")
    assert "particle 0 and 1" in failed["error"]
    # The records up to the failure are kept with the row.
    kept = deem.Result.load(failed["path"])
    assert kept.steps.height >= 1 and kept.steps["time"].max() < DURATION
    assert_equal_to_serial(table.filter(pl.col("status") == "ok"))


def hanging_scene(frequency: float, a: float) -> deem.Scene:
    """make_scene; with $DEEM_TEST_HANG set, the point a = 0.015 at 4 Hz announces itself
    by creating that file and then hangs (to be interrupted)."""
    flag = os.environ.get("DEEM_TEST_HANG")
    if flag and a == 0.015 and frequency == 4.0:
        pathlib.Path(flag).touch()
        time.sleep(120.0)
    return make_scene(frequency, a)


def test_ctrl_c_keeps_the_finished_runs_and_a_resume_completes_the_rest(tmp_path):
    out, flag = tmp_path / "sweep", tmp_path / "hanging"
    code = (
        "import sys; sys.path.insert(0, sys.argv[1]); import deem, test_sweep as t; "
        "deem.sweep(t.hanging_scene, t.GRID, duration=t.DURATION, record_every=t.RECORD, "
        "out=sys.argv[2], workers=1, progress=False)"
    )
    tests = str(pathlib.Path(__file__).parent)
    env = {**os.environ, "DEEM_TEST_HANG": str(flag)}
    # Its own process group, as a terminal's foreground job: Ctrl-C reaches every process.
    child = subprocess.Popen(
        [sys.executable, "-c", code, tests, str(out)],
        env=env,
        stderr=subprocess.PIPE,
        text=True,
        start_new_session=True,
    )
    rows = lambda: sorted((out / "runs").glob("*/row.json")) if (out / "runs").exists() else []  # noqa: E731
    deadline = time.monotonic() + 120.0
    while not (flag.exists() and len(rows()) == 3):
        assert child.poll() is None and time.monotonic() < deadline, child.stderr.read()
        time.sleep(0.05)
    os.killpg(child.pid, signal.SIGINT)
    _, err = child.communicate(timeout=60.0)
    assert child.returncode != 0 and "KeyboardInterrupt" in err
    finished = {path: path.stat().st_mtime_ns for path in rows()}
    assert len(finished) == 3 and not (out / "summary.parquet").exists()
    # The resume runs only the interrupted point; the finished rows stay untouched.
    table = deem.sweep(
        hanging_scene, GRID, duration=DURATION, record_every=RECORD, out=out, progress=False
    )
    assert {path: path.stat().st_mtime_ns for path in finished} == finished
    assert (table["status"] == "ok").all() and table.height == 4
    assert_equal_to_serial(table)


def panicking_scene(frequency: float, a: float) -> deem.Scene:
    """make_scene, except that a = 0.015 at 4 Hz raises what a panic in the kernel raises."""
    if a == 0.015 and frequency == 4.0:
        raise PanicException("index out of bounds (a stand-in for a kernel bug)")
    return make_scene(frequency, a)


def test_a_kernel_panic_fails_its_point_only():
    # pyo3's PanicException is a BaseException: `except Exception` would let one point's
    # panic end the whole sweep.
    assert not issubclass(PanicException, Exception)
    row, result = run_point(
        panicking_scene,
        {"frequency": 4.0, "a": 0.015},
        {"duration": DURATION, "record_every": RECORD, "particles_every": RECORD},
    )
    assert row["status"] == "failed" and result is None
    assert row["error"] == (
        "make_scene: PanicException: index out of bounds (a stand-in for a kernel bug)"
    )
