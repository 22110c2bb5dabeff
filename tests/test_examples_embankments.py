"""Smoke tests of the embankment examples (examples/fig08_14_embankments.py and
examples/sweep_embankments.py) on their --quick piles: 60 grains, 8 cm high."""

from __future__ import annotations

import math
import sys
from pathlib import Path

import numpy as np
import polars as pl
import pytest

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "examples"))

import deem  # noqa: E402
import fig08_14_embankments as emb  # noqa: E402
import sweep_embankments  # noqa: E402

# Fast enough to pass every threshold of the small piles within 1.5 s (7.5 m/s^2).
SHORT = ["--quick", "--frequencies", "0", "5", "--duration", "1.5", "--rate", "5"]


@pytest.fixture(scope="module")
def scenes(tmp_path_factory) -> Path:
    path = tmp_path_factory.mktemp("scenes")
    for model in emb.MODELS:
        emb.base_scene(model, 0, path, quick=True)
    return path


@pytest.fixture(scope="module")
def figures(tmp_path_factory, scenes) -> tuple[Path, pl.DataFrame]:
    out = tmp_path_factory.mktemp("fig08_14")
    emb.main([*SHORT, "--out", str(out), "--scenes", str(scenes)])
    return out, pl.read_csv(out / "embankments.csv")


def test_figures_and_table_are_written(figures):
    out, table = figures
    names = ["fig08_piles", "fig09_11_distributions", "fig12_field_a", "fig12_field_b"]
    names += ["fig13_dilation", "fig13_progress", "fig14_uov_phiov"]
    for name in names:
        assert (out / f"{name}.png").stat().st_size > 10_000, name
    assert (out / "embankments.md").read_text().count("\n") == 2 + table.height
    assert sorted(zip(table["model"], table["frequency"], strict=True)) == [
        ("a", 0.0),
        ("a", 5.0),
        ("b", 0.0),
        ("b", 5.0),
    ]


def test_onsets_are_reached_in_order(figures):
    _, table = figures
    for row in table.iter_rows(named=True):
        tenth, half = row["onset_tenth"], row["onset_half"]
        assert math.isfinite(tenth) and math.isfinite(half), row
        # Past a tenth of a grain before half a grain, both before the end of the run.
        assert 0.0 < tenth <= half <= row["end_amplitude"], row
        assert 0 < row["surface"] < row["free"] < row["grains"]


def test_ramp_pushes_the_left_face_down_its_slope(figures):
    # The base accelerates towards +x: in its frame the grains are pushed towards -x,
    # down the left face (which descends towards -x), and only that face is watched.
    out, _ = figures
    for model in emb.MODELS:
        result = deem.Result.load(next((out / "runs").glob(f"quick_{model}_seed0_0Hz_*")))
        ids = emb.loaded_surface(result)
        assert np.all(result.scene.to_flat()["position"][ids, 0] < 0.0)
        last = result.particles.filter(pl.col("time") == result.particles["time"].max())
        ux = last.filter(pl.col("id").is_in(ids.tolist()))["ux"].to_numpy()
        # Well past the onset at half a grain: the face has slid by more than a grain.
        size = float(2.0 * result.scene.to_flat()["semi_axes"][ids].min(axis=1).mean())
        assert ux.mean() < -size


def test_sweep_rows_equal_the_single_runs(tmp_path, scenes, figures):
    # The sweep's worker builds the same scene and runs it alone: its measures are the
    # example's own, bit for bit.
    _, single = figures
    out = tmp_path / "sweep"
    table = sweep_embankments.main(
        [*SHORT, "--out", str(out), "--scenes", str(scenes), "--models", "b", "--seeds", "0"]
        + ["--workers", "1"]
    )
    assert table["status"].to_list() == ["ok", "ok"]
    assert (out / "fig16_embankments.png").stat().st_size > 10_000
    assert (out / "fig16_progress.png").stat().st_size > 10_000
    columns = [*emb.ONSETS, *emb.DILATIONS, "u_ov_end", "u_over_r_phi"]
    expected = single.filter(pl.col("model") == "b").sort("frequency").select(columns)
    assert table.sort("frequency").select(columns).equals(expected)
