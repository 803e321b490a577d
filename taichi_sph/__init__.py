"""taichi_sph: a δ⁺-SPH numerical wave flume in Taichi (water; the air phase is being added).

Public API: `run(case_path, out=None, **overrides) -> RunDir` (taichi_sph.api) and `RunDir`
(taichi_sph.output.rundir): a run directory's probes with their units and its snapshots.
Importing the package starts no Taichi.
"""

from taichi_sph._version import __version__

__all__ = ["RunDir", "RunError", "__version__", "run"]


def __getattr__(name):  # lazy: the viewer imports the reader without the solver
    if name in ("run", "RunError"):
        from taichi_sph import api

        return getattr(api, name)
    if name == "RunDir":
        from taichi_sph.output.rundir import RunDir

        return RunDir
    raise AttributeError(name)
