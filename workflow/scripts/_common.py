"""Shared glue of the rule scripts (run by Snakemake's ``script:`` directive, one Python
process per job; Snakemake puts this directory on the script's ``sys.path``)."""

import sys
from pathlib import Path


def start(snakemake, kernels: bool = False) -> None:
    """Begin a job: its stderr goes to the job's log (if the rule has one) and, for a job
    that runs the compiled kernels (``kernels``), numba runs on the job's ``threads``; the
    process ends without the interpreter's final garbage collection
    (``_jit.end_without_final_collection``)."""
    from springlegs import _jit

    _jit.end_without_final_collection()
    if snakemake.log:
        sys.stderr = open(snakemake.log[0], "w")  # noqa: SIM115 - the job's whole life
    if kernels:
        _jit.set_threads(min(max(int(snakemake.threads), 1), _jit.max_threads()))


def store_dir(root_file) -> str:
    """The zarr store whose root metadata file (``STORE/zarr.json``) a rule declares."""
    return str(Path(root_file).parent)
