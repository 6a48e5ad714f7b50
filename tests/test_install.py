"""Issue 9 §4: a non-editable install, read-only, used by a user who is not its owner.

The package is installed with pip (``pip install .``, not editable) into a new virtual
environment whose other packages come from this one, made read-only, and run as the
unprivileged user ``nobody`` (setpriv): with no writable home and no NUMBA_CACHE_DIR
(no cache, one line on stderr), with NUMBA_CACHE_DIR (the cache goes there) and with a
writable home (the per-user cache). It used to crash on every command, ``--version``
included (``cannot cache function 'j_curve': no locator available``).
"""

import json
import os
import pwd
import shutil
import site
import subprocess
import sys
import tempfile
from pathlib import Path

import pytest

import springlegs as sl
from workflow import ROOT

NOBODY = "nobody"
POINT = "point --model jcurve --beta0 115 --v0 29 --k-tilde 25 --alpha0 50 --json".split()

pytestmark = pytest.mark.skipif(
    os.geteuid() != 0 or shutil.which("setpriv") is None,
    reason="needs root and setpriv to run as another user",
)


def _as_nobody(cmd, **kw) -> subprocess.CompletedProcess:
    """Run cmd as the unprivileged user (captured, as text, from /)."""
    pw = pwd.getpwnam(NOBODY)
    setpriv = ["setpriv", f"--reuid={pw.pw_uid}", f"--regid={pw.pw_gid}", "--clear-groups"]
    return subprocess.run(setpriv + cmd, capture_output=True, text=True, cwd="/", **kw)


def _world_readable_tmp() -> Path:
    d = Path(tempfile.mkdtemp(prefix="springlegs-install-"))
    d.chmod(0o755)
    return d


@pytest.fixture(scope="module")
def install():
    base = _world_readable_tmp()
    try:
        src = base / "src-copy"  # build from a copy: `pip install .` leaves build/ behind
        src.mkdir()
        for name in ("pyproject.toml", "README.md"):
            shutil.copy(ROOT / name, src / name)
        shutil.copytree(ROOT / "src", src / "src", ignore=shutil.ignore_patterns("__pycache__"))
        venv = base / "venv"
        subprocess.run([sys.executable, "-m", "venv", "--without-pip", str(venv)], check=True)
        # the interpreter itself must run for the other user: not so for one installed under
        # a home only its owner may enter (pyenv's under /root, a shared library beside it)
        bare = _as_nobody([str(venv / "bin" / "python"), "-c", "pass"])
        if bare.returncode != 0:
            pytest.skip(f"{NOBODY} cannot run this Python ({sys.base_prefix}): {bare.stderr}")
        (purelib,) = (venv / "lib").glob("python3*/site-packages")
        # the dependencies (and pip) come from this environment, not the project itself
        deps = [p for p in site.getsitepackages() if Path(p).is_dir()]
        (purelib / "_deps.pth").write_text("\n".join(deps) + "\n")
        py = venv / "bin" / "python"
        subprocess.run(
            [str(py), "-m", "pip", "install", "-q", "--no-deps", str(src)],
            check=True,
            capture_output=True,
        )
        for p in [venv, *venv.rglob("*")]:  # read-only for everyone, root's own files too
            if not p.is_symlink():
                p.chmod(p.stat().st_mode & ~0o222)
        # the dependencies must be readable by the other user (not so under a 0700 parent,
        # e.g. an environment made in `mktemp -d`): said here, not as a missing numpy later
        r = _as_nobody([str(py), "-c", "import numpy, numba, scipy"])
        assert r.returncode == 0, f"{NOBODY} cannot import this environment's {deps}: {r.stderr}"
        yield base, venv
    finally:
        for p in [base, *base.rglob("*")]:
            if not p.is_symlink():
                p.chmod(p.stat().st_mode | 0o200)
        shutil.rmtree(base, ignore_errors=True)


def run_as_nobody(venv: Path, args, **env):
    environ = {"PATH": f"{venv / 'bin'}:/usr/bin:/bin", "HOME": "/nonexistent", **env}
    return _as_nobody([str(venv / "bin" / "springlegs"), *args], env=environ, timeout=600)


def expected_point() -> dict:
    r = sl.steps_to_fall(sl.leg("jcurve", 25.0, 115.0), 29.0, 50.0)
    return {
        "steps": r.steps,
        "fall": None if r.fall == 0 else r.fall.name,
        "apex_heights": [float(y) for y in r.apex_heights],
    }


def test_the_install_is_not_the_checkout(install):
    base, venv = install
    r = subprocess.run(
        [str(venv / "bin" / "python"), "-c", "import springlegs; print(springlegs.__file__)"],
        capture_output=True,
        text=True,
        cwd="/",
    )
    assert r.stdout.startswith(str(venv)), r.stdout + r.stderr
    # as nobody, nothing in it can be written
    touch = _as_nobody(["touch", str(Path(r.stdout.strip()).with_name("x.py"))])
    assert touch.returncode != 0 and "Permission denied" in touch.stderr


def test_no_writable_cache_runs_uncached_and_says_so_once(install):
    _, venv = install
    v = run_as_nobody(venv, ["--version"])
    assert v.returncode == 0 and v.stdout.startswith("springlegs "), v.stderr
    r = run_as_nobody(venv, POINT)
    assert r.returncode == 0, r.stderr
    assert json.loads(r.stdout) == expected_point()
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1 and "cannot use the kernel cache" in lines[0], r.stderr
    assert "Permission denied" in lines[0]
    assert "NUMBA_CACHE_DIR" in lines[0]


def test_numba_cache_dir_is_honoured(install):
    base, venv = install
    cache = base / "numba-cache"
    cache.mkdir()
    cache.chmod(0o777)
    r = run_as_nobody(venv, POINT, NUMBA_CACHE_DIR=str(cache))
    assert r.returncode == 0, r.stderr
    assert json.loads(r.stdout) == expected_point()
    (kernels,) = (cache / "springlegs").glob("numba-*")  # one digest of this source
    assert any(kernels.rglob("*.nbi")) and any(kernels.rglob("*.nbc"))
    # the first compile says so, in one line naming the kernel, its time and the cache
    assert r.stderr.splitlines() == [
        f"springlegs: compiling the simulation kernel steps_to_fall (first run of this source "
        f"on this machine: about 10-20 s; cached in {kernels} after)"
    ]
    again = run_as_nobody(venv, POINT, NUMBA_CACHE_DIR=str(cache))
    assert again.returncode == 0 and again.stderr == "", again.stderr


def test_per_user_cache_when_home_is_writable(install):
    base, venv = install
    home = base / "home"
    home.mkdir()
    home.chmod(0o777)
    r = run_as_nobody(venv, POINT, HOME=str(home))
    assert r.returncode == 0 and "compiling the simulation kernel" in r.stderr, r.stderr
    (kernels,) = (home / ".cache" / "springlegs").glob("numba-*")
    assert any(kernels.rglob("*.nbi"))
    again = run_as_nobody(venv, POINT, HOME=str(home))  # loads the cache, same answer
    assert again.returncode == 0 and again.stdout == r.stdout and again.stderr == ""


def test_sweep_into_an_unwritable_directory_is_refused_before_any_work(install, tmp_path):
    """Issue 9: an unwritable parent gave a traceback after the whole sweep."""
    base, venv = install
    locked = base / "locked"
    locked.mkdir()
    locked.chmod(0o555)
    r = run_as_nobody(
        venv, ["sweep", "--model", "slip", "--v0", "7", "--out", str(locked / "s.zarr")]
    )
    assert r.returncode == 2
    assert r.stderr.strip().splitlines()[-1] == (
        f"springlegs: error: argument --out: the directory '{locked}' is not writable"
    )
    assert list(locked.iterdir()) == []
