"""Open Snakemake's HTML report in headless Chromium, as a person would, and check it.

    python tools/browse_report.py results/report.html --checks results/report/checks.json \
        --screenshot results/report/report.png

Clicks the report's "Figures" category and checks that every figure of the study is listed,
opens the "Replication" category, shows the replication report and checks that its claims
table has every claim of checks.json with its verdict; saves screenshots (the figures list
and the claims table). Exits 1 with what is missing. Needs Debian's chromium and
chromium-driver and the selenium package (`.ci/run` installs them).
"""

from __future__ import annotations

import argparse
import json
import shutil
import sys
import time
from pathlib import Path

CHROMIUM = "/usr/bin/chromium"
CHROMEDRIVER = "/usr/bin/chromedriver"
#: flags for a headless root session on a machine without network (see the env notes)
FLAGS = [
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--disable-quic",
    "--no-first-run",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--window-size=1400,1000",
]


def available() -> str | None:
    """Why the browser check cannot run here, or None when it can."""
    try:
        import selenium  # noqa: F401
    except ImportError:
        return "the selenium package is not installed"
    for exe in (CHROMIUM, CHROMEDRIVER):
        if shutil.which(exe) is None:
            return f"{exe} is missing (apt-get install chromium chromium-driver)"
    return None


def _wait(find, what: str, timeout: float = 20.0):
    end = time.time() + timeout
    while True:
        got = find()
        if got:
            return got
        if time.time() > end:
            raise AssertionError(f"the report shows no {what} after {timeout:g} s")
        time.sleep(0.1)


def browse(
    report: str | Path, checks: dict, screenshot: str | Path | None = None, categories=()
) -> dict:
    """Check the rendered report; return what was seen (figure paths, claim rows, and the
    files listed under each of ``categories``)."""
    from selenium import webdriver
    from selenium.webdriver.chrome.service import Service
    from selenium.webdriver.common.by import By

    opts = webdriver.ChromeOptions()
    opts.binary_location = CHROMIUM
    for f in FLAGS:
        opts.add_argument(f)
    driver = webdriver.Chrome(service=Service(CHROMEDRIVER), options=opts)
    seen = {}
    try:
        driver.get(Path(report).resolve().as_uri())

        def click(text):
            xpath = f"//*[normalize-space(text())='{text}']"
            _wait(lambda: driver.find_elements(By.XPATH, xpath), f"'{text}' entry")[0].click()

        def body():
            return driver.find_element(By.TAG_NAME, "body").text

        click("Figures")
        _wait(lambda: "results/figures/" in body(), "figure list")
        seen["figures"] = sorted(
            line for line in body().splitlines() if line.startswith("results/figures/")
        )
        if screenshot:
            driver.save_screenshot(str(Path(screenshot).with_suffix(".figures.png")))
        seen["categories"] = {}
        for cat in categories:
            driver.find_element(By.XPATH, "//*[normalize-space(text())='Results']").click()
            click(cat)
            _wait(lambda: "results/" in body(), f"{cat} file list")
            seen["categories"][cat] = sorted(
                line for line in body().splitlines() if line.startswith("results/")
            )
        driver.find_element(By.XPATH, "//*[normalize-space(text())='Results']").click()
        click("Replication")
        row = _wait(
            lambda: driver.find_elements(
                By.XPATH, "//*[normalize-space(text())='results/report/replication.html']/.."
            ),
            "replication report entry",
        )[0]
        # the "show" button of the entry (the eye icon) is the first clickable in its row
        row.find_elements(By.XPATH, ".//*[name()='svg' or self::button or self::a]")[0].click()
        frame = _wait(lambda: driver.find_elements(By.TAG_NAME, "iframe"), "report frame")[0]
        driver.switch_to.frame(frame)
        rows = _wait(lambda: driver.find_elements(By.XPATH, "//table//tr[td]"), "claims table")
        seen["claims"] = {
            r.find_elements(By.TAG_NAME, "td")[0].text: r.find_elements(By.TAG_NAME, "td")[-1].text
            for r in rows
        }
        driver.switch_to.default_content()
        if screenshot:
            driver.save_screenshot(str(screenshot))
    finally:
        driver.quit()
    want = {cid: c["verdict"] for cid, c in checks.items()}
    if seen["claims"] != want:
        raise AssertionError(f"claims table shows {seen['claims']}, checks.json has {want}")
    return seen


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    ap.add_argument("report", help="Snakemake's HTML report (snakemake --report FILE)")
    ap.add_argument("--checks", required=True, help="the study's results/report/checks.json")
    ap.add_argument("--figures", nargs="*", default=None, help="figure paths that must be listed")
    ap.add_argument(
        "--category",
        action="append",
        default=[],
        metavar="NAME=FILE,FILE",
        help="a report category and the result files it must list (repeatable)",
    )
    ap.add_argument(
        "--screenshot",
        default=None,
        help="save the claims table here (PNG) and the figures list as NAME.figures.png",
    )
    a = ap.parse_args(argv)
    cats = dict(c.split("=", 1) for c in a.category)
    why = available()
    if why:
        print(f"browse_report: cannot run: {why}", file=sys.stderr)
        return 1
    checks = json.loads(Path(a.checks).read_text())
    try:
        seen = browse(a.report, checks, a.screenshot, list(cats))
        if a.figures is not None and seen["figures"] != sorted(a.figures):
            raise AssertionError(f"figures listed {seen['figures']}, expected {sorted(a.figures)}")
        for cat, files in cats.items():
            want = sorted(files.split(","))
            if seen["categories"][cat] != want:
                raise AssertionError(
                    f"category {cat} lists {seen['categories'][cat]}, expected {want}"
                )
    except AssertionError as e:
        print(f"browse_report: {e}", file=sys.stderr)
        return 1
    extra = "".join(f", {len(v)} files under {k}" for k, v in seen["categories"].items())
    print(
        f"browse_report: {len(seen['figures'])} figures and {len(seen['claims'])} claims shown"
        + extra
    )
    return 0


if __name__ == "__main__":
    sys.exit(main())
