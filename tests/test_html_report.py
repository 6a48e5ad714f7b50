"""Issue 10 §1: Snakemake's HTML report, opened in a real (headless) Chromium.

`snakemake --report` on the shared smoke run; tools/browse_report.py clicks through it and
checks, from the rendered page (JavaScript executed), that every figure is listed and that
the replication report's claims table shows every claim with its verdict. Where Chromium is
missing the test is skipped, except in CI (CI=true), where .ci/run installs it.
"""

import importlib.util
import json
import os

import pytest

from workflow import ROOT, snakemake

_spec = importlib.util.spec_from_file_location("browse_report", ROOT / "tools" / "browse_report.py")
browse_report = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(browse_report)

WHY = browse_report.available()
if WHY and os.environ.get("CI") == "true":
    raise RuntimeError(f"CI must run the browser test: {WHY}")
pytestmark = pytest.mark.skipif(WHY is not None, reason=WHY or "")


@pytest.fixture(scope="module")
def report(smoke_workflow):
    w = smoke_workflow
    out = w.workdir / "results" / "report.html"
    r = snakemake(
        w.workdir, w.config, "--report", str(out), snakefile=w.repo / "Snakefile", env=w.env
    )
    # issue 25 §7: the report builds with no warning (e.g. on missing metadata)
    said = r.stdout + r.stderr
    assert "warning" not in said.lower() and "missing metadata" not in said.lower(), said
    return out


def test_the_rendered_report_shows_every_figure_and_every_claim(report, smoke_workflow):
    res = smoke_workflow.workdir / "results"
    checks = json.loads((res / "report" / "checks.json").read_text())
    shot = res / "report" / "report.png"
    seen = browse_report.browse(report, checks, screenshot=shot)
    own = ["results/figures/returnmap-knee-data.pdf"]  # the smoke study's own map
    assert seen["figures"] == [f"results/figures/fig{i}.pdf" for i in range(4, 9)] + own
    assert set(seen["claims"]) == {f"C{i}" for i in range(1, 11)} | {f"Q{i}" for i in range(1, 10)}
    assert shot.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and shot.stat().st_size > 10_000


def test_the_static_html_has_no_figure_list_without_javascript(report):
    """The figure list is rendered by the report's JavaScript: what the browser test reads
    is not in the file as text (so reading the DOM is a real check)."""
    import re

    raw = report.read_text()
    visible = re.sub(r"<(script|style)\b.*?</\1>", "", raw, flags=re.S)
    assert "results/figures/fig4.pdf" not in visible
    assert "Loading Snakemake Report" in visible
