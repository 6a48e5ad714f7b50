"""tools/pythons.py finds the Pythons that requires-python admits, for .ci/run to test each
(the newest releases on the newest, the smoke study on each between)."""

import subprocess
import sys

import pytest
from packaging.specifiers import SpecifierSet
from packaging.version import Version

from workflow import ROOT, tool

pythons = tool("pythons")

HERE = Version(".".join(map(str, sys.version_info[:3])))


def _fake(path, body):
    path.write_text(f"#!/bin/sh\n{body}\n")
    path.chmod(0o755)


@pytest.fixture
def fake_path(tmp_path, monkeypatch):
    """A PATH of fake interpreters only (no pyenv on it)."""
    minor = sys.version_info[1]
    _fake(tmp_path / f"python3.{minor + 10}", f"echo 3.{minor + 10}.2")
    # a pyenv shim of a version that is not selected: it fails
    _fake(tmp_path / f"python3.{minor + 11}", "echo 'pyenv: command not found' >&2; exit 127")
    _fake(tmp_path / f"python3.{minor + 12}", "echo 3.9.1")  # misnamed: not what it says
    monkeypatch.setenv("PATH", str(tmp_path))
    return tmp_path, minor


def test_each_interpreter_is_asked_its_own_version(fake_path):
    d, minor = fake_path
    found = pythons.pythons(SpecifierSet(">=3.0"))
    assert found[Version(f"3.{minor + 10}.2")] == str(d / f"python3.{minor + 10}")
    assert found[HERE] == sys.executable  # the lock's, the one running
    # neither the failing shim nor the misnamed one (3.9.1 is admitted, but not 3.{m+12})
    assert Version("3.9.1") not in found and max(v.release[1] for v in found) == minor + 10
    assert list(found) == sorted(found)


def test_only_what_requires_python_admits(fake_path):
    _, minor = fake_path
    found = pythons.pythons(SpecifierSet(f">=3.11,<3.{minor + 10}"))
    assert Version(f"3.{minor + 10}.2") not in found and HERE in found
    assert HERE not in pythons.pythons(SpecifierSet(f">3.{minor}.99"))


def test_pyprojects_range_and_the_listing_oldest_first():
    """.ci/run takes the listing's last line as the newest Python."""
    assert pythons.requires_python() == SpecifierSet(">=3.11")
    r = subprocess.run(
        [sys.executable, str(ROOT / "tools" / "pythons.py")],
        capture_output=True,
        text=True,
        check=True,
    )
    listed = [line.split(" ", 1) for line in r.stdout.splitlines()]
    found = pythons.pythons()
    assert [Version(v) for v, _ in listed] == sorted(found) and HERE in found
    newest, path = listed[-1]
    assert pythons.version_of(path) == Version(newest) == max(found)


def test_the_admitted_minors():
    """Each 3.M that a specifier admits a release of, in order."""
    assert pythons.admitted_minors(SpecifierSet(">=3.11,<3.14")) == [11, 12, 13]
    assert pythons.admitted_minors(SpecifierSet(">=3.12.5,!=3.13.*")) == [12, *range(14, 31)]
    assert pythons.admitted_minors(SpecifierSet("~=3.13.2")) == [13]


def test_the_minors_missing_here(fake_path):
    """tools/debian_pythons.sh installs those: only what the PATH (the fakes) lacks.

    Only the fakes are on PATH, and no pyenv, so the result does not depend on the machine
    (or chroot) the suite runs on, but for /usr/bin and /usr/local/bin, which hold no 3.M
    this far from the running one.
    """
    _, minor = fake_path
    r = subprocess.run(
        [sys.executable, str(ROOT / "tools" / "pythons.py"), "--missing-minors"],
        capture_output=True,
        text=True,
        check=True,
    )
    missing = [int(m) for m in r.stdout.split()]
    assert missing == sorted(missing) and set(missing) <= set(pythons.admitted_minors())
    # the running one and the working fake are found; the failing shim and the misnamed
    # one (it says 3.9.1) are not
    assert minor not in missing and minor + 10 not in missing
    assert minor + 11 in missing and minor + 12 in missing
