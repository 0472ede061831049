"""Robustness studies: Monte Carlo samples and parameter grids run on Dask.

- :mod:`uph.studies.study` parses and validates a study file into a frozen ``Study`` and
  draws its samples (no Dask needed).
- :mod:`uph.studies.sweep` runs a study on a local or remote Dask cluster and writes
  ``runs.parquet`` (``uph sweep``).
- :mod:`uph.studies.summary` writes the self-contained ``summary.html``.
- :mod:`uph.studies.calibrate` fits the paper model's heading coupling.

The submodules are imported on demand, so ``import uph`` never pulls in Dask or pandas.
"""
