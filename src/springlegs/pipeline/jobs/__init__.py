"""The work of each Snakemake rule, as plain functions of paths and parameters.

One module per stage, so that a rule's code inputs (the modules its script imports,
see :mod:`springlegs.pipeline.sources`) are only the code that stage runs: the sweep
jobs do not import the return-map code, and so on. The scripts in
``workflow/scripts`` only unpack ``snakemake`` and call these, so every stage can be
run and tested without Snakemake.
"""
