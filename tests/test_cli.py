"""The ``springlegs`` command line, run as a user would (subprocess)."""

import json
import math
import subprocess
import sys

import numpy as np
import pytest
import xarray as xr

import springlegs as sl

CMD = [sys.executable, "-m", "springlegs.cli"]


def run(*args):
    return subprocess.run(CMD + [str(a) for a in args], capture_output=True, text=True, timeout=300)


def test_point_json_matches_library():
    r = run(
        "point",
        "--model",
        "jcurve",
        "--beta0",
        115,
        "--v0",
        29,
        "--k-tilde",
        25,
        "--alpha0",
        50,
        "--json",
    )
    assert r.returncode == 0, r.stderr
    out = json.loads(r.stdout)
    lib = sl.steps_to_fall(sl.leg("jcurve", 25.0, 115.0), 29.0, 50.0)
    assert out["steps"] == lib.steps
    assert out["fall"] == (None if lib.fall == 0 else lib.fall.name)
    assert out["apex_heights"][0] == 1.0
    np.testing.assert_allclose(out["apex_heights"], lib.apex_heights, rtol=0, atol=0)


def test_point_reports_fall_name():
    r = run("point", "--model", "slip", "--v0", 29, "--k-tilde", 10, "--alpha0", 40, "--json")
    out = json.loads(r.stdout)
    assert out["steps"] < 50 and out["fall"] in sl.Fall.__members__
    assert len(out["apex_heights"]) == out["steps"] + 1


def test_point_human_output():
    r = run(
        "point",
        "--model",
        "slip",
        "--beta0",
        140,
        "--v0",
        7,
        "--k-tilde",
        31.746,
        "--alpha0",
        65.238,
    )
    assert r.returncode == 0 and "steps: 50" in r.stdout


def test_force_json():
    r = run(
        "force",
        "--model",
        "constant",
        "--beta0",
        165,
        "--k-tilde",
        10,
        "--compression",
        0.1,
        "--json",
    )
    assert json.loads(r.stdout)["force"] == pytest.approx(10 * 80 * 9.81 * 0.1, rel=1e-12)


def test_returnmap_json():
    r = run(
        "returnmap",
        "--model",
        "jcurve",
        "--beta0",
        115,
        "--k-tilde",
        18.75,
        "--alpha0",
        50,
        "--energy",
        34424.8,
        "--json",
    )
    out = json.loads(r.stdout)
    assert out["fixed_points"]
    fp = out["fixed_points"][0]
    assert set(fp) == {"y", "slope", "stable", "stable_paper"}
    assert fp["stable"] == (abs(fp["slope"]) < 1)


def test_sweep_writes_store(tmp_path):
    out = tmp_path / "s.zarr"
    r = run(
        "sweep",
        "--model",
        "slip",
        "--v0",
        7,
        29,
        "--out",
        out,
        "--n-k",
        6,
        "--n-alpha",
        5,
        "--k-min",
        30,
        "--json",
    )
    assert r.returncode == 0, r.stderr
    ds = xr.open_zarr(out, consolidated=False)
    assert dict(ds.sizes) == {"v0": 2, "k_tilde": 6, "alpha0": 5}
    assert ds.steps.dtype.kind == "i" and ds.fall.dtype.kind == "i"
    assert ds.attrs["fall_codes"]["2"] == "OVER_COMPRESSION"
    steps, fall = sl.grid_at_speed("slip", None, 29.0, sl.Grid(30, 50, 6, 30, 90, 5))
    np.testing.assert_array_equal(ds.steps.sel(v0=29.0).values, steps)
    np.testing.assert_array_equal(ds.fall.sel(v0=29.0).values, fall)
    assert json.loads(r.stdout)["stable_cells"] == [
        int((ds.steps.sel(v0=v) == 50).sum()) for v in (7.0, 29.0)
    ]
    assert r.stderr == ""  # no progress bar when not on a terminal


@pytest.mark.parametrize(
    "args, option",
    [
        (["point", "--model", "jcurve", "--v0", "nan", "--k-tilde", 1, "--alpha0", 50], "--v0"),
        (["point", "--model", "jcurve", "--v0", "inf", "--k-tilde", 1, "--alpha0", 50], "--v0"),
        (["point", "--model", "jcurve", "--v0", -3, "--k-tilde", 1, "--alpha0", 50], "--v0"),
        (["point", "--model", "jcurve", "--v0", 3, "--k-tilde", -1, "--alpha0", 50], "--k-tilde"),
        (["point", "--model", "jcurve", "--v0", 3, "--k-tilde", 1, "--alpha0", 91], "--alpha0"),
        (
            [
                "point",
                "--model",
                "jcurve",
                "--beta0",
                180,
                "--v0",
                3,
                "--k-tilde",
                1,
                "--alpha0",
                50,
            ],
            "--beta0",
        ),
        (
            [
                "point",
                "--model",
                "jcurve",
                "--beta0",
                "abc",
                "--v0",
                3,
                "--k-tilde",
                1,
                "--alpha0",
                50,
            ],
            "--beta0",
        ),
        (["point", "--model", "walker", "--v0", 3, "--k-tilde", 1, "--alpha0", 50], "--model"),
        (
            [
                "point",
                "--model",
                "slip",
                "--v0",
                3,
                "--k-tilde",
                1,
                "--alpha0",
                50,
                "--max-steps",
                0,
            ],
            "--max-steps",
        ),
        (["force", "--model", "slip", "--k-tilde", 1, "--compression", 1.0], "--compression"),
        (["force", "--model", "slip", "--k-tilde", 1, "--compression", -0.1], "--compression"),
        (
            ["returnmap", "--model", "slip", "--k-tilde", 1, "--alpha0", 50, "--energy", 0],
            "--energy",
        ),
        (["sweep", "--model", "slip", "--v0", 3, "--out", "x.zarr", "--n-k", 1], "--n-k"),
        (
            [
                "sweep",
                "--model",
                "slip",
                "--v0",
                3,
                "--out",
                "x.zarr",
                "--k-min",
                20,
                "--k-max",
                10,
            ],
            "--k-max",
        ),
        (
            ["sweep", "--model", "slip", "--v0", 3, "--out", "x.zarr", "--max-compression", 1.5],
            "--max-compression",
        ),
        (
            ["point", "--model", "slip", "--v0", 3, "--k-tilde", 1, "--alpha0", 50, "--rtol", 0],
            "--rtol",
        ),
        (
            ["point", "--model", "slip", "--v0", 3, "--k-tilde", 1, "--alpha0", 50, "--y0", "nan"],
            "--y0",
        ),
        (["point", "--model", "slip", "--v0", 3, "--k-tilde", "inf", "--alpha0", 50], "--k-tilde"),
        (["point", "--model", "slip", "--v0", 3, "--k-tilde", 1, "--alpha0", 0], "--alpha0"),
        (
            [
                "point",
                "--model",
                "slip",
                "--v0",
                3,
                "--k-tilde",
                1,
                "--alpha0",
                50,
                "--max-steps",
                2.5,
            ],
            "--max-steps",
        ),
        (
            ["returnmap", "--model", "slip", "--k-tilde", 1, "--alpha0", 50, "--v0", 5, "--n", 2],
            "--n",
        ),
        (
            [
                "returnmap",
                "--model",
                "slip",
                "--k-tilde",
                1,
                "--alpha0",
                50,
                "--v0",
                5,
                "--y-min",
                1.2,
                "--y-max",
                1.0,
            ],
            "y_max",
        ),
        (
            ["returnmap", "--model", "slip", "--k-tilde", 1, "--alpha0", 50, "--energy", "inf"],
            "--energy",
        ),
        (["sweep", "--model", "slip", "--v0", 3, "--out", "x.zarr", "--threads", 0], "--threads"),
        (["sweep", "--model", "slip", "--v0", 3, "nan", "--out", "x.zarr"], "--v0"),
        (
            ["sweep", "--model", "slip", "--v0", 3, "--out", "x.zarr", "--alpha-max", 95],
            "--alpha-max",
        ),
        (["sweep", "--model", "jcurve", "--beta0", 0, "--v0", 3, "--out", "x.zarr"], "--beta0"),
    ],
)
def test_bad_input_exits_2_with_one_line(args, option, tmp_path):
    r = subprocess.run(
        CMD + [str(a) for a in args], capture_output=True, text=True, cwd=tmp_path, timeout=120
    )
    assert r.returncode == 2
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1, r.stderr
    assert option in lines[0] and "Traceback" not in r.stderr
    assert not (tmp_path / "x.zarr").exists()


def test_beta0_accepted_for_slip():
    a = run(
        "force", "--model", "slip", "--beta0", 140, "--k-tilde", 5, "--compression", 0.2, "--json"
    )
    b = run("force", "--model", "slip", "--k-tilde", 5, "--compression", 0.2, "--json")
    assert json.loads(a.stdout)["force"] == json.loads(b.stdout)["force"]
    assert math.isfinite(json.loads(a.stdout)["force"])
