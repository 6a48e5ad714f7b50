"""tools/debian_pythons.sh (the admitted Pythons the machine lacks, in a Debian chroot, for
.ci/run): its stop never reaches through a mount into the machine's files, and it refuses a
ROOT that could be the machine's. The chroot itself is .ci/run's (minutes, and the archive)."""

import os
import shutil
import subprocess

import pytest

from workflow import ROOT

TOOL = ROOT / "tools" / "debian_pythons.sh"


def _tool(*args, **kw):
    return subprocess.run(["bash", str(TOOL), *args], capture_output=True, text=True, **kw)


def _mounted(path) -> bool:
    return subprocess.run(["mountpoint", "-q", str(path)]).returncode == 0


@pytest.mark.parametrize("root", ["/", "relative/root", ""])
def test_a_root_that_could_be_the_machines_is_refused(root):
    r = _tool("stop", root)
    assert r.returncode != 0 and "ROOT" in r.stderr


def test_run_needs_a_started_chroot(tmp_path):
    r = _tool("run", str(tmp_path), "true")
    assert r.returncode != 0 and "is not started" in r.stderr


@pytest.mark.skipif(
    os.geteuid() != 0 or shutil.which("mountpoint") is None, reason="needs root (mount)"
)
def test_stop_unmounts_then_removes_and_leaves_the_mounted_files(tmp_path):
    """A chroot's /tmp is the machine's /tmp, bind-mounted: removing the chroot with it still
    mounted would remove the machine's files. stop unmounts first, even a mount in use (a
    process still inside), and removes nothing of what was mounted."""
    machine = tmp_path / "machine"
    (machine / "sub").mkdir(parents=True)
    (machine / "sub" / "keep.txt").write_text("the machine's")
    root = tmp_path / "root"
    (root / "tmp").mkdir(parents=True)
    (root / "etc").mkdir()
    if subprocess.run(["mount", "--bind", str(machine), str(root / "tmp")]).returncode:
        pytest.skip("bind mounts are not allowed here")
    busy = subprocess.Popen(["sleep", "30"], cwd=root / "tmp" / "sub")  # keeps it in use
    try:
        assert _mounted(root / "tmp")
        r = _tool("stop", str(root))
        assert r.returncode == 0, r.stderr
        assert not root.exists()
        assert (machine / "sub" / "keep.txt").read_text() == "the machine's"
    finally:
        busy.kill()
        busy.wait()
        if _mounted(root / "tmp"):
            subprocess.run(["umount", "-l", str(root / "tmp")])
