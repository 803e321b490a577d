"""Parameter studies as one sweep file, run on Dask (`python -m taichi_sph.sweep`): `spec` reads
the file into a graph of runs, `plan` says what each run's directory still needs, `driver` runs
the graph on a LocalCluster or a scheduler, `execute` is one run on a worker (a simulate
subprocess), `manifest` keeps sweep.json, `report` writes the table and plots.

Dask is an optional dependency (`pip install -e .[sweep]`); the solver never imports it.
"""
