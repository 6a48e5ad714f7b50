"""The ``springlegs`` command line, run as a user would (subprocess)."""

import json
import subprocess
import sys

import numpy as np
import pytest
import xarray as xr

import springlegs as sl
from springlegs import store

CMD = [sys.executable, "-m", "springlegs.cli"]


def _beside_compiling(stderr: str) -> list[str]:
    """The stderr lines other than the one a first compile of a kernel prints (which the
    test order decides: an earlier test may have filled the kernel cache)."""
    return [x for x in stderr.splitlines() if not x.startswith("springlegs: compiling the ")]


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
    r = run("point", "--model", "slip", "--v0", 7, "--k-tilde", 31.746, "--alpha0", 65.238)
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
    assert _beside_compiling(r.stderr) == []  # no progress bar when not on a terminal


J = "point --model jcurve --k-tilde 1 --alpha0 50"
S = "point --model slip --v0 3 --k-tilde 1 --alpha0 50"
RM = "returnmap --model jcurve --beta0 115 --k-tilde 18.75 --alpha0 50"
SW = "sweep --model slip --v0 3 --out x.zarr"

BAD_INPUT = [
    # issue 13: a spring curve as data
    ("point --model segmented --beta0 115 --v0 3 --k-tilde 1 --alpha0 50", "--spring-points"),
    (f"{J} --v0 3 --beta0 115 --spring-points 0,0", "--spring-points"),
    (f"{J} --v0 3 --spring-points 0,0,1", "--spring-points"),
    (
        "force --model segmented --spring-points 0,0_1,1 --k-tilde 1 --compression 0.2",
        "--spring-points",
    ),
    (f"{J} --v0 nan", "--v0"),
    (f"{J} --v0 inf", "--v0"),
    (f"{J} --v0 -3", "--v0"),
    ("point --model jcurve --v0 3 --k-tilde -1 --alpha0 50", "--k-tilde"),
    ("point --model jcurve --v0 3 --k-tilde 1 --alpha0 91", "--alpha0"),
    (f"{J} --v0 3 --beta0 180", "--beta0"),
    (f"{J} --v0 3 --beta0 abc", "--beta0"),
    ("point --model walker --v0 3 --k-tilde 1 --alpha0 50", "--model"),
    (f"{S} --max-steps 0", "--max-steps"),
    (f"{S} --max-steps 2.5", "--max-steps"),
    # issue 9: 40000 steps overflowed the int16 store and reported 0 stable cells
    (f"{S} --max-steps 32768", "--max-steps"),
    (f"{SW} --max-steps 40000", "--max-steps"),
    # issue 9: SLIP has no knee; beta0 was silently ignored
    (f"{S} --beta0 140", "--beta0"),
    ("force --model slip --beta0 140 --k-tilde 5 --compression 0.2", "--beta0"),
    (f"{SW} --beta0 115", "--beta0"),
    ("force --model slip --k-tilde 1 --compression 1.0", "--compression"),
    ("force --model slip --k-tilde 1 --compression -0.1", "--compression"),
    ("returnmap --model slip --k-tilde 1 --alpha0 50 --energy 0", "--energy"),
    ("returnmap --model slip --k-tilde 1 --alpha0 50 --energy inf", "--energy"),
    ("returnmap --model slip --k-tilde 1 --alpha0 50 --v0 5 --n 2", "--n"),
    # `--n 0` ran the default 600 heights
    ("returnmap --model slip --k-tilde 1 --alpha0 50 --v0 5 --n 0", "--n"),
    ("returnmap --model slip --k-tilde 1 --alpha0 50 --v0 5 --y-min 1.2 --y-max 1.0", "--y-max"),
    # issue 9: an energy below the touchdown height printed an inverted y range
    (f"{RM} --energy 500", "--energy"),
    (f"{RM} --energy 34424.8 --y-max 50", "--y-max"),
    (f"{RM} --energy 34424.8 --y-min 44", "--y-min"),
    (f"{SW} --n-k 1", "--n-k"),
    (f"{SW} --k-min 20 --k-max 10", "--k-max"),
    (f"{SW} --max-compression 1.5", "--max-compression"),
    (f"{SW} --alpha-max 95", "--alpha-max"),
    (f"{S} --rtol 0", "--rtol"),
    (f"{S} --y0 nan", "--y0"),
    ("point --model slip --v0 3 --k-tilde inf --alpha0 50", "--k-tilde"),
    ("point --model slip --v0 3 --k-tilde 1 --alpha0 0", "--alpha0"),
    (f"{SW} --threads 0", "--threads"),
    # issue 9: numba's own message named no option ("The number of threads must be ...")
    (f"{SW} --threads 999", "--threads"),
    ("sweep --model slip --v0 3 nan --out x.zarr", "--v0"),
    # issue 9: duplicate speeds wrote duplicate coordinates
    ("sweep --model slip --v0 29 29 --out x.zarr", "--v0"),
    ("sweep --model jcurve --beta0 0 --v0 3 --out x.zarr", "--beta0"),
    # issue 9: a 10^10-cell request grew to 8 GB before failing; refused before any work
    (f"{SW} --n-k 100000 --n-alpha 100000", "--n-k"),
    # issue 9: a missing parent directory gave a traceback
    ("sweep --model slip --v0 3 --out nodir/x.zarr", "--out"),
]


def test_every_option_says_what_it_is_and_its_default():
    """`springlegs CMD --help` explains every option, and where an option has a default the
    text shows it, as the parser has it (a default written into the text by hand drifts)."""
    from springlegs import cli

    commands = cli.build_parser().commands
    assert set(commands) == {"point", "force", "returnmap", "sweep"}
    for name, parser in commands.items():
        assert {"json", "model"} <= set(parser.options)
        for dest, action in parser.options.items():
            if dest == "help":
                continue
            flag = action.option_strings[0]
            assert action.help, f"{name} {flag} has no help"
            d = action.default
            if d is None or isinstance(d, bool):
                continue
            shown = f"{d:g}" if isinstance(d, float) else str(d)
            assert shown in action.help, f"{name} {flag}: default {d!r} not in {action.help!r}"


def test_paper_checks_options_say_what_they_are_and_their_default():
    """The same for `python -m paper_checks --help`: every option names the commands that
    read it, and shows its default."""
    from paper_checks.__main__ import OPTIONS

    commands = {"verify", "update-baseline", "readme", "readme-check", "stale"}
    assert {"--results", "--checks", "--baseline"} <= set(OPTIONS)
    for flag, kw in OPTIONS.items():
        readers = kw["help"].split(":")[0].split(", ")
        assert readers and set(readers) <= commands, f"{flag}: {kw['help']!r}"
        if "default" in kw:
            assert f"(default {kw['default']})" in kw["help"], f"{flag}: {kw['help']!r}"


@pytest.mark.parametrize("args, option", BAD_INPUT)
def test_bad_input_exits_2_with_one_line(args, option, tmp_path, monkeypatch, capsys):
    """In-process (the same ``main`` the console script calls): exit status 2, one line on
    stderr naming the option, nothing written."""
    from springlegs import cli

    monkeypatch.chdir(tmp_path)
    with pytest.raises(SystemExit) as e:
        cli.main(args.split())
    err = capsys.readouterr().err
    assert e.value.code == 2
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    assert lines[0].startswith("springlegs: error: ") and option in lines[0], lines[0]
    assert list(tmp_path.iterdir()) == []  # no store, no temporary sibling


def test_bad_input_through_the_console_script(tmp_path):
    """The same refusal as a user sees it from the shell: status 2, one line, no traceback."""
    r = subprocess.run(
        [*CMD, *f"{S} --beta0 140".split()], capture_output=True, text=True, cwd=tmp_path
    )
    assert r.returncode == 2 and r.stdout == ""
    assert r.stderr.count("\n") == 1 and "--beta0" in r.stderr and "Traceback" not in r.stderr


def test_json_into_a_closed_pipe_exits_quietly():
    """Issue 9: ``springlegs ... --json | head`` printed a BrokenPipeError traceback."""
    args = "point --model slip --v0 7 --k-tilde 30 --alpha0 65 --max-steps 30000 --json"
    p = subprocess.Popen(
        [*CMD, *args.split()],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
    )
    assert p.stdout.read(10) == b'{"steps": '  # the reader takes 10 bytes of ~600 kB, leaves
    p.stdout.close()
    err = p.stderr.read().decode()
    assert p.wait(timeout=120) == 141  # 128 + SIGPIPE, as a Unix tool
    assert _beside_compiling(err) == []


def test_python_dash_m_springlegs():
    r = subprocess.run(
        [sys.executable, "-m", "springlegs", "--version"], capture_output=True, text=True
    )
    assert r.returncode == 0 and r.stdout.startswith("springlegs ")


def _sweep(out, *extra):
    from springlegs import cli

    argv = ["sweep", "--model", "slip", "--v0", "7", "--n-k", "3", "--n-alpha", "3"]
    return cli.main([*argv, "--out", str(out), "--json", *extra])


def test_sweep_refuses_an_existing_store_unless_force(tmp_path, capsys):
    """Issue 9: --out silently replaced whatever was there."""
    out = tmp_path / "s.zarr"
    assert _sweep(out) == 0
    first = json.loads(capsys.readouterr().out)
    marker = out / "zarr.json"
    before = marker.read_bytes()
    with pytest.raises(SystemExit) as e:
        _sweep(out)
    assert e.value.code == 2
    err = capsys.readouterr().err
    assert err.startswith("springlegs: error: argument --out:") and "pass --force" in err
    assert marker.read_bytes() == before  # untouched
    assert _sweep(out, "--force") == 0
    assert json.loads(capsys.readouterr().out) == first
    assert sorted(p.name for p in tmp_path.iterdir()) == ["s.zarr"]  # no temporary sibling


@pytest.mark.parametrize("kind", ["file", "directory"])
def test_sweep_never_replaces_what_is_not_a_store(tmp_path, capsys, kind):
    out = tmp_path / "thing"
    if kind == "file":
        out.write_text("my notes")
    else:
        out.mkdir()
        (out / "notes.txt").write_text("my notes")
    with pytest.raises(SystemExit) as e:
        _sweep(out, "--force")
    assert e.value.code == 2
    assert "is not a zarr store" in capsys.readouterr().err
    assert (out.read_text() if kind == "file" else (out / "notes.txt").read_text()) == "my notes"


TABLE1 = "0,0 0.25,0.04 0.5,0.17 0.75,0.48 1,1"


def test_a_spring_given_as_data_from_the_command_line(tmp_path, capsys):
    """Table 1's points through --spring-points give the paper's J leg; a falling curve
    is refused naming the point; a swept store records the curve."""
    from springlegs import cli

    common = ["--v0", "29", "--k-tilde", "25", "--alpha0", "50", "--json"]
    cli.main(["point", "--model", "jcurve", "--beta0", "115", *common])
    builtin = json.loads(capsys.readouterr().out)
    cli.main(
        ["point", "--model", "segmented", "--beta0", "115", "--spring-points", TABLE1, *common]
    )
    data = json.loads(capsys.readouterr().out)
    assert data["steps"] == builtin["steps"] == 50
    np.testing.assert_allclose(data["apex_heights"], builtin["apex_heights"], rtol=1e-12)
    with pytest.raises(SystemExit):
        cli.main(["force", "--model", "slip", "--spring-points", "0,0 0.5,0.6 0.7,0.4 1,1",
                  "--k-tilde", "1", "--compression", "0.2"])  # fmt: skip
    err = capsys.readouterr().err.strip()
    assert err == (
        "springlegs: error: argument --spring-points: point 3 y = 0.4 is below point 2's 0.6 "
        "(the force must not fall as the spring stretches)"
    )
    out = tmp_path / "s.zarr"
    sweep = "sweep --model segmented --beta0 140 --interpolation pchip --v0 20 --n-k 4 --n-alpha 4"
    cli.main([*sweep.split(), "--spring-points", "0,0 0.5,0.3 1,1", "--out", str(out)])
    ds = xr.open_zarr(out, consolidated=False)
    assert ds.attrs["spring"] == {
        "points": [[0.0, 0.0], [0.5, 0.3], [1.0, 1.0]],
        "interpolation": "pchip",
    }
    assert store.stored_parameters(ds)["spring"]["interpolation"] == "pchip"


@pytest.mark.parametrize(
    "extra, message",
    [
        (["--interpolation", "pchip"], "argument --interpolation: has no points to interpolate"),
        (
            ["--spring-points", "0,0 0.1,0.9 0.2,0.9 1,1"],
            "argument --spring-points: the polynomial curve through the points falls on x in "
            "[0.1485, 0.7161]",
        ),
        (
            ["--spring-points", " ".join(f"{i / 59:.6g},{(i / 59) ** 2:.6g}" for i in range(60))],
            "argument --spring-points: a polynomial through 60 points is ill-conditioned",
        ),
    ],
)
def test_a_spring_option_that_means_nothing_or_a_bad_curve_is_one_line(extra, message):
    """Issue 25: --interpolation without points was ignored; a polynomial through many
    points or one that dips between its points ran, with integration failures."""
    r = run("force", "--model", "segmented", "--beta0", "140", "--k-tilde", "25",
                "--compression", "0.25", *extra)  # fmt: skip
    assert r.returncode == 2 and r.stdout == ""
    (line,) = r.stderr.strip().splitlines()
    assert line.startswith(f"springlegs: error: {message}"), line
