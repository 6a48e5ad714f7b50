"""Shared glue of the rule scripts: log redirection, store paths.

Snakemake puts this folder on ``sys.path`` of every script it runs; ``springlegs`` and
``paper_checks`` are installed with the project.
"""

import sys
from pathlib import Path


def store_dir(root_file) -> str:
    """The zarr store whose root metadata file (``STORE/zarr.json``) a rule declares."""
    return str(Path(root_file).parent)


def setup(snakemake):
    """Send stderr to the rule's log (if any)."""
    if snakemake.log:
        sys.stderr = open(snakemake.log[0], "w")  # noqa: SIM115 - lives as long as the job
