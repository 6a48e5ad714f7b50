"""The CPython interpreters on this machine that pyproject's ``requires-python`` admits.

    python tools/pythons.py    # one line each, oldest first (the newest last): X.Y.Z PATH
    python tools/pythons.py --missing-minors   # M of each 3.M admitted but not found here

Looked for: ``pythonX.Y`` on PATH, pyenv's versions (``pyenv root``), /usr/bin and
/usr/local/bin. Each is run once to read its own version, so a pyenv shim of a version
that is not selected (it fails) is passed over. One interpreter per minor version, the
newest patch release; the Python running this tool (the lock's) counts as one.
"""

import argparse
import os
import shutil
import subprocess
import sys
import tomllib
from pathlib import Path

from packaging.specifiers import SpecifierSet
from packaging.version import Version

ROOT = Path(__file__).resolve().parents[1]
MINORS = range(8, 31)  # 3.8 ... 3.30: the admitted ones are kept


def requires_python(pyproject: Path = ROOT / "pyproject.toml") -> SpecifierSet:
    """pyproject's ``requires-python``."""
    return SpecifierSet(tomllib.loads(pyproject.read_text())["project"]["requires-python"])


def version_of(path: str) -> Version | None:
    """The version an interpreter reports of itself, or None if it does not run."""
    code = "import sys; print('.'.join(map(str, sys.version_info[:3])))"
    try:
        r = subprocess.run([path, "-c", code], capture_output=True, text=True, timeout=30)
    except (OSError, subprocess.TimeoutExpired):
        return None
    return Version(r.stdout.strip()) if r.returncode == 0 else None


def pyenv_versions() -> Path | None:
    """pyenv's versions directory, if pyenv is on PATH."""
    pyenv = shutil.which("pyenv")
    r = subprocess.run([pyenv, "root"], capture_output=True, text=True) if pyenv else None
    return Path(r.stdout.strip()) / "versions" if r and r.returncode == 0 else None


def candidates(minor: int, versions: Path | None) -> list[str]:
    """Paths where a Python 3.<minor> may be (``versions``: pyenv's, or None)."""
    name = f"python3.{minor}"
    out = [shutil.which(name)]
    if versions:
        out += sorted(str(p) for p in versions.glob(f"3.{minor}.*/bin/{name}"))
    out += [f"/usr/bin/{name}", f"/usr/local/bin/{name}"]
    return [p for p in dict.fromkeys(out) if p and os.access(p, os.X_OK)]


def pythons(spec: SpecifierSet | None = None) -> dict[Version, str]:
    """The newest interpreter of each admitted minor version: {version: path}, oldest first."""
    spec = requires_python() if spec is None else spec
    found = {}
    here = Version(".".join(map(str, sys.version_info[:3])))
    versions = pyenv_versions()
    for minor in admitted_minors(spec):
        best = (here, sys.executable) if sys.version_info[:2] == (3, minor) else None
        for path in candidates(minor, versions):
            v = version_of(path)
            if v is not None and v.release[:2] == (3, minor) and spec.contains(v):
                if best is None or v > best[0]:
                    best = (v, path)
        if best:
            found[best[0]] = best[1]
    return dict(sorted(found.items()))


def admitted_minors(spec: SpecifierSet | None = None) -> list[int]:
    """The minor versions M of 3.M (in MINORS) that ``spec`` admits a release of."""
    spec = requires_python() if spec is None else spec
    return [m for m in MINORS if spec.contains(f"3.{m}.0") or spec.contains(f"3.{m}.99")]


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument(
        "--missing-minors",
        action="store_true",
        help="print M of each Python 3.M that requires-python admits and this machine lacks "
        "(tools/debian_pythons.sh installs those)",
    )
    args = parser.parse_args(argv)
    found = pythons()
    if args.missing_minors:
        have = {v.release[1] for v in found}
        print(*(m for m in admitted_minors() if m not in have), sep="\n")
        return 0
    if not found:
        print(f"no Python here that requires-python {requires_python()} admits", file=sys.stderr)
        return 1
    for v, path in found.items():
        print(v, path)
    return 0


if __name__ == "__main__":
    sys.exit(main())
