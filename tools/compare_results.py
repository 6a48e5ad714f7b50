"""Compare two results/ trees: stores (data and coordinates), metrics, return maps,
the default run's readings, checks.json, the report and the figures. Prints what differs
and exits 1 if anything but provenance does.

    python tools/compare_results.py OLD_RESULTS NEW_RESULTS [--figures-exist]

``--figures-exist``: the figures are only checked to exist, not compared byte for byte
(two matplotlib versions write the same figure with other bytes; .ci/run compares the
results of the oldest and newest releases pyproject allows with the lock's so).
"""

import json
import sys
from pathlib import Path

import numpy as np
import xarray as xr

#: keys that record where and when, not what (provenance, hashes and their explanations)
PROVENANCE = {
    "provenance",
    "git_commit",
    "config_hash",
    "sweep_hash",
    "sweep_hash_covers",
    "springlegs_version",
}


def _json_without_provenance(p: Path):
    doc = json.loads(p.read_text())
    if isinstance(doc, dict):
        doc = {k: v for k, v in doc.items() if k not in PROVENANCE}
    return doc


def main(old: str, new: str, figure_bytes: bool = True) -> int:
    old, new = Path(old), Path(new)
    bad = 0
    for store in sorted((old / "sweeps").glob("*.zarr")):
        a = xr.open_zarr(store, consolidated=False)
        b = xr.open_zarr(new / "sweeps" / store.name, consolidated=False)
        same = all(np.array_equal(a[v].values, b[v].values) for v in ("steps", "fall"))
        same &= all(np.array_equal(a[c].values, b[c].values) for c in ("v0", "k_tilde", "alpha0"))
        same &= a.steps.dtype == b.steps.dtype and a.fall.dtype == b.fall.dtype
        print(f"{'same' if same else 'DIFFERS'}  sweeps/{store.name} (steps, fall, coordinates)")
        bad += not same
    subs = ("metrics", "readings/noise", "readings/explain", "returnmaps")
    for sub, pattern in zip(subs, ("*.csv", "*.json", "*.json", "*.json"), strict=True):
        for f in sorted((old / sub).glob(pattern)):
            g = new / sub / f.name
            if f.suffix == ".json":
                same = _json_without_provenance(f) == _json_without_provenance(g)
            else:
                same = f.read_bytes() == g.read_bytes()
            print(f"{'same' if same else 'DIFFERS'}  {sub}/{f.name}")
            bad += not same
    same = json.loads((old / "report/checks.json").read_text()) == json.loads(
        (new / "report/checks.json").read_text()
    )
    print(f"{'same' if same else 'DIFFERS'}  report/checks.json")
    bad += not same
    for f in sorted((old / "figures").glob("*.pdf")):
        g = new / "figures" / f.name
        if figure_bytes:
            same, what = f.read_bytes() == g.read_bytes(), "bytes"
        else:
            same, what = g.is_file() and g.stat().st_size > 0, "exists"
        print(f"{'same' if same else 'DIFFERS'}  figures/{f.name} ({what})")
        bad += not same
    return 1 if bad else 0


if __name__ == "__main__":
    args = [a for a in sys.argv[1:] if a != "--figures-exist"]
    if len(args) != 2:
        sys.exit(__doc__)
    sys.exit(main(*args, figure_bytes="--figures-exist" not in sys.argv[1:]))
