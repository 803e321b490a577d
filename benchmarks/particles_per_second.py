"""Particle-steps per second of the full delta+ RK4 step (neighbour search, ghosts, RHS, shifting).

python -m benchmarks.particles_per_second [--arch cpu] [--sizes 10000,40000,160000] [--steps N]
                                          [--precision f64|f32] [--positions f64|cell|f32]
                                          [--case CASE.yaml] [--json PATH] [--profile]
Runs the Buchner dam break (or --case, e.g. configs/hydrostatic_3d.yaml for a 3D figure) scaled to
about each particle count (fluid and ghosts), warms up (compiles), then times `steps` full steps.
Prints a table, with what crosses between host and device per step; writes a JSON list of
records.
"""

import argparse
import json
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]


def print_profile(wall: float) -> None:
    """Taichi's per-kernel table for the timed steps, and the kernels' share of the wall time
    (the rest is Python, launches and host syncs)."""
    import taichi as ti

    ti.profiler.print_kernel_profiler_info("count")
    total = ti.profiler.get_kernel_profiler_total_time()
    print(f"    kernels {total:.2f} s of {wall:.2f} s wall ({100 * total / wall:.0f} %)")


class HostTransfers:
    """Counts the host<->device transfers Python makes while active: whole-field copies
    (to_numpy / from_numpy, with their bytes) and single-element reads and writes (x[None]),
    each a transfer and a sync on a GPU. A kernel's return value (a count) is one more, not
    counted here."""

    def __enter__(self):
        from taichi.lang.field import ScalarField
        from taichi.lang.matrix import MatrixField

        self.copies = self.elements = self.bytes = 0
        self._saved = []

        def wrap(cls, name, count):
            orig = getattr(cls, name)

            def counted(field, *args, **kwargs):
                out = orig(field, *args, **kwargs)
                count(args, out)
                return out

            self._saved.append((cls, name, orig))
            setattr(cls, name, counted)

        def copy(args, out):
            self.copies += 1
            arr = out if isinstance(out, np.ndarray) else args[0]
            self.bytes += int(getattr(arr, "nbytes", 0))

        def element(args, out):
            self.elements += 1

        for cls in (ScalarField, MatrixField):
            wrap(cls, "to_numpy", copy)
            wrap(cls, "from_numpy", copy)
            wrap(cls, "__getitem__", element)
            wrap(cls, "__setitem__", element)
        return self

    def __exit__(self, *exc):
        for cls, name, orig in reversed(self._saved):
            setattr(cls, name, orig)


def field_bytes(objects) -> int:
    """Bytes of the Taichi fields held by these objects (their attributes, one level down)."""
    import taichi as ti

    total, seen = 0, set()
    for obj in objects:
        values = list(vars(obj).values())
        values += [v for d in values if isinstance(d, dict) for v in d.values()]  # scratch
        for f in values:
            if id(f) in seen or not isinstance(f, (ti.Field, ti.MatrixField)):
                continue
            seen.add(id(f))
            n = int(np.prod(f.shape)) if f.shape else 1
            comps = f.n * f.m if isinstance(f, ti.MatrixField) else 1
            total += n * comps * (8 if f.dtype in (ti.f64, ti.i64) else 4)
    return total


def compiled_kernels() -> int:
    """Taichi kernels compiled so far in this process (each kernel once per distinct template
    argument set): what the offline cache holds for the run."""
    import gc

    from taichi.lang.kernel_impl import Kernel

    return sum(len(k.compiled_kernels) for k in gc.get_objects() if isinstance(k, Kernel))


def bytes_per_particle(solver) -> float:
    """The solver's own fields (particle store, cell grid, RK registers) per particle of
    capacity: what a run of N particles needs on the device, N times this."""
    parts = [solver.ps, solver.grid]
    return field_bytes(parts) / solver.ps.capacity


def resolution_for(case_path, target: int) -> float:
    """H/dx at which the case holds about `target` particles (fluid and ghosts): the count
    scales as (H/dx)^dim; two set-ups (plain numpy, no compile) fix the ratio."""
    from taichi_sph.setup import case as case_mod
    from taichi_sph.setup.config import load_case

    cfg = load_case(case_path)
    res, dim = cfg["resolution"]["h_over_dx"], cfg["case"]["dim"]
    for _ in range(2):
        n = case_mod.build(load_case(case_path, [f"resolution.h_over_dx={res}"])).counts["total"]
        res *= (target / n) ** (1.0 / dim)
    return res


def main(argv=None):
    ap = argparse.ArgumentParser()
    ap.add_argument("--arch", default="cpu")
    ap.add_argument("--precision", default="f64", choices=("f32", "f64"))
    ap.add_argument(
        "--positions", default="f64", choices=("f64", "cell", "f32"), help="runtime.positions"
    )
    ap.add_argument("--sizes", default="10000,40000,160000")
    ap.add_argument("--steps", type=int, default=50)
    ap.add_argument("--warmup", type=int, default=5)
    ap.add_argument(
        "--case",
        default=str(ROOT / "configs/dambreak_buchner.yaml"),
        help="case to time (default: the Buchner dam break)",
    )
    ap.add_argument("--json", default=None)
    ap.add_argument(
        "--profile",
        action="store_true",
        help="time every kernel of the timed steps and print where the time goes",
    )
    a = ap.parse_args(argv)

    from taichi_sph.runner import runtime
    from taichi_sph.setup import case as case_mod
    from taichi_sph.setup.config import load_case

    t0 = time.perf_counter()
    info = runtime.init(a.arch, a.precision, profile=a.profile)
    from taichi_sph.runner.solver import Solver

    records = []
    for target in [int(s) for s in a.sizes.split(",")]:
        sets = [
            f"resolution.h_over_dx={resolution_for(a.case, target):.3f}",
            f"runtime.positions={a.positions}",
        ]
        cfg = load_case(a.case, sets)
        solver = Solver(case_mod.build(cfg), info["precision"])
        c0 = time.perf_counter()
        for _ in range(a.warmup):
            solver.step()
        solver.ps.n.to_numpy()  # sync
        compile_s = time.perf_counter() - c0
        if a.profile:
            import taichi as ti

            ti.profiler.clear_kernel_profiler_info()
        w0 = time.perf_counter()
        with HostTransfers() as moved:
            for _ in range(a.steps):
                solver.step()
        solver.ps.n.to_numpy()
        wall = time.perf_counter() - w0
        n = solver.case.counts["total"]
        rec = {
            "case": cfg["case"]["name"],
            "dim": cfg["case"]["dim"],
            "particles": n,
            "fluid": solver.case.counts["fluid"],
            "steps": a.steps,
            "wall_s": wall,
            "particle_steps_per_s": n * a.steps / wall,
            "compile_s": compile_s,
            "arch": info["arch"],
            "precision": info["precision"],
            "positions": a.positions,
            "bytes_per_particle": bytes_per_particle(solver),
            "kernels_compiled": compiled_kernels(),
            # what crosses between host and device per step (issue: only probe samples may)
            "host_copies_per_step": moved.copies / a.steps,
            "host_copy_bytes_per_step": moved.bytes / a.steps,
            "host_element_accesses_per_step": moved.elements / a.steps,
        }
        records.append(rec)
        print(
            f"{rec['bytes_per_particle']:6.0f} B/particle  "
            f"{n:9d} particles  {a.steps} steps  {wall:8.2f} s  "
            f"{rec['particle_steps_per_s']:10.3g} particle-steps/s  (warm-up {compile_s:.1f} s,"
            f" {rec['kernels_compiled']} kernels compiled)",
            flush=True,
        )
        print(
            f"    host<->device per step: {rec['host_copies_per_step']:.1f} field copies"
            f" ({rec['host_copy_bytes_per_step']:.0f} B), "
            f"{rec['host_element_accesses_per_step']:.1f} single-element reads/writes"
        )
        if a.profile:
            print_profile(wall)
        if a.json:  # after every size: a run stopped by a time limit keeps what it measured
            Path(a.json).write_text(json.dumps(records, indent=2) + "\n")
    where = f"{info['arch']} ({info['precision']} fields, {a.positions} positions)"
    print(f"total {time.perf_counter() - t0:.1f} s on {where}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
