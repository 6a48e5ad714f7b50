"""Issue 25 §7: every command the README gives runs as written.

The commands are the README's ``bash`` blocks, line by line, and its inline code that starts
with a command (``.venv/bin/...``, ``snakemake ...``, ``python ...``, ``tools/...``, ...);
``a|b`` is read as two commands and ``[--x]`` as one with and one without. Each runs in a
copy of the repository, importing the copy's packages (the ``springlegs`` CLI: in a
directory of its own, on the installed package, as a user runs it), in one of these forms,
chosen by :func:`form`:

* ``run``: as written (the CLI, quick Snakemake commands, ``rm -rf results .snakemake``,
  ``tools/pythons.py``);
* ``dry``: a Snakemake run as ``-n`` (a dry run parses the config and builds the DAG, so a
  command that cannot parse fails), ``pytest`` as ``--collect-only``, a shell script as
  ``bash -n``, ``apt-get`` as ``-s``;
* ``parse``: a command that reads a finished study, run without one: it must stop with its
  own one-line message, never a usage error or a traceback;
* ``help``: a command that computes for long on its own (``tools/compare_tolerances.py``
  sweeps the study twice): ``--help`` after its options, which must parse;
* ``ci``: a command whose dry form means nothing (an install, a report that needs the whole
  study, the other-versions and SLURM runs): ``.ci/run`` runs it, with at most options
  added (its words are a subsequence of a line of ``.ci/run``).
"""

import importlib.util
import os
import re
import shlex
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from workflow import ROOT, copy_repo, repo_env

BIN = Path(sys.executable).parent
#: how an inline command starts (a name alone, e.g. `snakemake`, is not a command)
_START = re.compile(
    r"^(\.venv/bin/\S+ |python3? |snakemake |springlegs |tools/\S+\.sh|rm |apt-get |pip )"
)
#: Snakemake commands that are quick and change nothing the others need: run as written
_SNAKEMAKE_RUN = ("--unlock", "--lint", "--list-rules")


def _expand(cmd: str) -> list[str]:
    """``a|b`` -> both; ``[--x]`` -> without and with."""
    m = re.search(r"\[(-[^\]]+)\]", cmd)  # an option, not an extra: .[test]
    if m:
        return _expand(cmd[: m.start()].rstrip() + cmd[m.end() :]) + _expand(
            cmd[: m.start()] + m.group(1) + cmd[m.end() :]
        )
    words = cmd.split(" ")
    for i, w in enumerate(words):
        if "|" in w and not w.startswith(("'", '"')):
            return [
                c
                for alt in w.split("|")
                for c in _expand(" ".join([*words[:i], alt, *words[i + 1 :]]))
            ]
    return [cmd]


def readme_commands(text: str) -> list[str]:
    """Every command of the README (see the module's docstring), in order, once."""
    cmds = []
    for block in re.findall(r"```bash\n(.*?)```", text, re.S):
        for line in block.splitlines():
            line = re.sub(r"\s+#.*$", "", line).strip()
            if line and not line.startswith("#"):
                cmds.append(line)
    prose = re.sub(r"```.*?```", "", text, flags=re.S)
    # a program's name alone (`python -m springlegs`) is not a command
    spans = re.findall(r"`([^`\n]+)`", prose)
    cmds += [s for s in spans if _START.match(s) and not re.fullmatch(r"python -m \S+", s)]
    return list(dict.fromkeys(c for cmd in cmds for c in _expand(cmd)))


#: the tools that measure (the study's cells at two tolerances, the stance, the bounds)
_MEASUREMENTS = (
    "tools/compare_tolerances.py",
    "tools/stance_breakdown.py",
    "tools/speed_bounds.py",
)


def form(cmd: str) -> str:
    """How the test runs ``cmd`` (the module's docstring); KeyError for a command no form
    covers, so that a new kind of command needs a decision here."""
    w = shlex.split(cmd)
    exe = w[0].removeprefix(".venv/bin/")
    if cmd.startswith("python3 -m venv") or exe == "pip" or "--report" in w:
        return "ci"
    if (
        exe.startswith("tools/")
        and w[1:2]
        and w[1] in ("highest", "lowest-direct", "start", "stop", "status")
    ):
        return "ci"
    if exe == "snakemake":
        return "run" if any(o in w for o in _SNAKEMAKE_RUN) else "dry"
    if exe in ("springlegs", "rm") or w[:3] == ["python", "-m", "springlegs"]:
        return "run"
    if w[:3] == ["python", "-m", "paper_checks"]:
        return "run" if w[3] == "stale" else "parse"
    if exe == "python" and w[1] == "-m" and w[2] == "pytest":
        return "dry"
    if w[0] == "python" and w[1] in _MEASUREMENTS:  # minutes of measuring: their --help
        return "help"
    if exe == "python" and w[1] == "tools/pythons.py":  # a quick listing
        return "run"
    if exe == "python" and w[1].startswith("tools/"):
        return "parse"
    if exe.startswith("tools/") or exe == "apt-get":
        return "dry"
    raise KeyError(cmd)


README = (ROOT / "README.md").read_text()
COMMANDS = readme_commands(README)


def test_the_readme_commands_are_found_and_each_has_a_form():
    assert len(COMMANDS) >= 20
    for must in (
        ".venv/bin/snakemake -j2 design",
        "springlegs sweep --model jcurve --beta0 115 --v0 29 36 --out j115.zarr "
        "--n-k 64 --n-alpha 64",
        "tools/other_versions.sh lowest-direct",
        "python -m paper_checks stale --remove",
    ):
        assert must in COMMANDS
    for cmd in COMMANDS:
        assert form(cmd) in ("run", "dry", "parse", "help", "ci"), cmd
        # a command is complete: no fragment that starts with an option
        assert not cmd.startswith("-"), cmd


def test_a_fragment_or_an_unknown_command_is_caught():
    """The README's readings command once was `--configfile a.yaml b.yaml readings`, where
    `--configfile` takes `readings` as a file: such a command now fails here, at dry run."""
    assert _expand("tools/x.sh start|stop") == ["tools/x.sh start", "tools/x.sh stop"]
    assert _expand("python -m paper_checks stale [--remove]") == [
        "python -m paper_checks stale",
        "python -m paper_checks stale --remove",
    ]
    with pytest.raises(KeyError):
        form("make all")


@pytest.fixture(scope="module")
def repo(tmp_path_factory):
    return copy_repo(tmp_path_factory.mktemp("readme") / "repo")


def _argv(cmd: str, how: str) -> list[str]:
    w = shlex.split(cmd)
    exe = w[0].removeprefix(".venv/bin/")
    if exe == "python":
        w[0] = sys.executable
    elif exe in ("snakemake", "springlegs", "pip"):
        w[0] = str(BIN / exe)
    if how == "help":
        w.append("--help")
    if how == "dry":
        if exe == "snakemake":
            w.insert(1, "-n")
        elif exe == "python":  # pytest
            w += ["--collect-only", "-q"]
        elif exe.startswith("tools/"):
            w = ["bash", "-n", *w]
        elif exe == "apt-get":
            w.insert(1, "-s")
    return w


def _ci_runs(cmd: str) -> bool:
    """A line of .ci/run holds the command's words in order, with at most options added."""
    words = shlex.split(cmd)
    for line in (ROOT / ".ci" / "run").read_text().splitlines():
        try:
            line_words = shlex.split(line.replace("$oat", ""), comments=True)
        except ValueError:  # a line of a multi-line string
            continue
        it = iter(line_words)
        if all(any(w == x for x in it) for w in words):
            return True
    return False


@pytest.mark.parametrize("cmd", COMMANDS)
def test_each_readme_command_runs_as_written(cmd, repo, tmp_path):
    how = form(cmd)
    if how == "ci":
        assert _ci_runs(cmd), f"{cmd!r}: .ci/run does not run it"
        return
    w = shlex.split(cmd)
    if (
        "profiles/slurm" in w
        and importlib.util.find_spec("snakemake_executor_plugin_slurm") is None
    ):
        if os.environ.get("SPRINGLEGS_README_SLURM"):
            pytest.fail("the SLURM executor plugin is not installed")
        pytest.skip("needs the [slurm] extra (.ci/run runs this test again with it)")
    if w[0] == "apt-get" and shutil.which("apt-get") is None:
        pytest.skip("no apt-get here")
    # the CLI on the installed package: its kernels are compiled once per source, not once
    # per copy (numba keys its cache on the source's path)
    cli = w[0] == "springlegs" or w[:3] == ["python", "-m", "springlegs"]
    cwd = tmp_path if cli else repo
    env = (dict(os.environ) if cli else repo_env(repo)) | {
        "PATH": f"{BIN}{os.pathsep}{os.environ['PATH']}"
    }
    r = subprocess.run(
        _argv(cmd, how), capture_output=True, text=True, cwd=cwd, env=env, timeout=600
    )
    out = r.stdout + r.stderr
    assert "Traceback" not in out, out[-2000:]
    if how == "help":
        assert r.returncode == 0 and r.stdout.startswith("usage:"), out[-2000:]
        return
    assert "usage:" not in out, out[-2000:]
    if how == "parse":  # no study here: the command's own one-line refusal
        assert r.returncode != 0 and len(r.stderr.strip().splitlines()) == 1, out[-2000:]
        assert "snakemake -j2" in r.stderr, r.stderr
    elif "--lint" in w:  # the README: it reports only the conda/container lint, every rule
        lints = {ln.strip() for ln in out.splitlines() if ln.lstrip().startswith("* ")}
        assert lints == {"* Specify a conda environment or container for each rule.:"}, lints
    else:
        assert r.returncode == 0, out[-3000:]


def test_the_names_a_study_of_its_own_keeps_are_the_registrys():
    """The README names the configurations, return maps and Fig. 4 knee angles a study of
    one's own must keep: exactly those the claims registry reads (a claim added or moved
    changes them)."""
    import yaml

    from paper_checks.claims import names_read

    registry = yaml.safe_load((ROOT / "paper_checks" / "claims.yaml").read_text())
    configurations, returnmaps, fig4 = set(), set(), set()
    for e in registry.values():
        names, maps = names_read(e)
        configurations |= set(names)
        returnmaps |= set(maps)
        if e["kind"] == "force_ordering":
            fig4 |= {float(b) for b in e["beta0"]}
    text = " ".join(README.split("Such a study keeps what the")[1].split(";")[0].split())
    said = text.split("the configurations")[1].split("the return maps")
    maps, angles = said[1].split("the knee angles of Fig. 4's forces")
    assert set(re.findall(r"`([^`]+)`", said[0])) == configurations
    assert set(re.findall(r"`([^`]+)`", maps)) == returnmaps
    angles = angles.split(" deg")[0]
    assert {float(b) for b in re.findall(r"\d+(?:\.\d+)?", angles)} == fig4


#: words of a line that cites docs/methods.md, and the section whose topic they name
_TOPICS = {
    "spring search": "The spring search",
    "objectives of a search": "The spring search",
    "readings study": "The readings study",
    "readings`": "The readings study",
    "the stance integrator": "The readings study",  # the readings' integrator knob
    "design map": None,  # the design map has no section: the README says how it is made
}


def test_every_reference_to_a_section_of_the_methods_names_that_section():
    """A "docs/methods.md §N" anywhere in the repository cites a section that exists, and
    one about a topic of the table above cites that topic's section (a section inserted
    once left seven of them one behind)."""
    titles = {
        int(m[1]): m[2]
        for m in re.finditer(r"^## (\d+)\. (.+)$", (ROOT / "docs/methods.md").read_text(), re.M)
    }
    seen = 0
    for path in ROOT.rglob("*"):
        rel = path.relative_to(ROOT)
        if rel.parts[0] in {".venv", ".git", "results", ".snakemake", "studies"} or not (
            path.is_file() and path.suffix in {".py", ".smk", ".yaml", ".md", ".rst", ""}
        ):
            continue
        for n, line in enumerate(path.read_text(errors="replace").splitlines(), 1):
            for m in re.finditer(r"methods\.md §(\d+)(?:-(\d+))?", line):
                seen += 1
                for sec in filter(None, m.groups()):
                    assert int(sec) in titles, f"{rel}:{n}: no section {sec}"
                low = line.lower()
                for word, title in _TOPICS.items():
                    if word in low:
                        assert title is not None, f"{rel}:{n}: the {word} has no section"
                        want = next(k for k, t in titles.items() if t.startswith(title))
                        assert int(m[1]) == want, f"{rel}:{n}: §{m[1]} for §{want}, {title}"
    assert seen >= 10


def test_each_readme_yaml_block_is_a_valid_part_of_a_study():
    """The README's YAML (a study's own configurations and return maps) merged into the
    paper's config validates as written, and the README names each of its return maps'
    own figure (tests/test_dag.py: the DAG gives such a map that figure)."""
    import yaml

    from springlegs.pipeline.config import validate

    blocks = re.findall(r"```yaml\n(.*?)```", README, flags=re.S)
    assert blocks
    for text in blocks:
        cfg = yaml.safe_load((ROOT / "config" / "config.yaml").read_text())
        for key, part in yaml.safe_load(text).items():
            cfg[key] = {**cfg[key], **part}
        validate(cfg, root=ROOT)
        for name in yaml.safe_load(text).get("returnmaps", {}):
            assert f"results/figures/returnmap-{name}.pdf" in README
