import os
import sys
import types

import pytest
import yaml
from hypothesis import settings

sys.path.insert(0, os.path.dirname(__file__))  # for tests/reference.py, legs.py, workflow.py

# Every run draws the same examples (issue 9: an unseeded draw failed a health check in
# CI once): derandomized, no example database. HYPOTHESIS_PROFILE=explore draws anew.
settings.register_profile("deterministic", derandomize=True, database=None, deadline=None)
settings.register_profile("explore", deadline=None)
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "deterministic"))


@pytest.fixture(scope="session")
def smoke_workflow(tmp_path_factory):
    """The smoke study (config/smoke.yaml) run once with ``-j2`` from a copy of the
    repository, whose package the jobs import (so tests may edit its sources and ask
    ``snakemake -n`` what would rerun). Tests that read it must not change it, or must
    restore what they change."""
    from workflow import ROOT, copy_repo, repo_env, snakemake

    base = tmp_path_factory.mktemp("smoke")
    repo = copy_repo(base / "repo")
    cfg = base / "smoke.yaml"
    cfg.write_text((ROOT / "config" / "smoke.yaml").read_text())
    wd = base / "run"
    wd.mkdir()
    env = repo_env(repo)
    snakemake(wd, cfg, "-j2", "-q", snakefile=repo / "Snakefile", env=env)
    return types.SimpleNamespace(
        workdir=wd, repo=repo, config=cfg, env=env, study=yaml.safe_load(cfg.read_text())
    )


@pytest.hookimpl(tryfirst=True)
def pytest_collection_modifyitems(items):
    """Groups for ``pytest -n auto --dist loadgroup`` (pytest-xdist, the README's test
    command): every test that reads the smoke study runs on one worker, so the study is
    run once; every other module's tests run together, so a module fixture is built once.
    First of the hooks: pytest-xdist before 3.9 reads the groups in a hook of its own."""
    for item in items:
        uses_smoke = "smoke_workflow" in getattr(item, "fixturenames", ())
        group = "smoke_workflow" if uses_smoke else item.nodeid.split("::")[0]
        item.add_marker(pytest.mark.xdist_group(group))
