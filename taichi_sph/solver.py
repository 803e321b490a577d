"""The time loop.

Solver.step(): for each RK stage, walls to the stage time -> neighbour search -> EOS -> ghost
pressure -> renormalisation/normals -> free-surface scan -> right-hand side -> RK update; then
shifting. Simulation wraps it with the probe/snapshot/checkpoint schedule and the progress line.
Probes and snapshots sample the state at the start of a step, where every derived field
(pressure, ghosts, free surface) has just been computed for that state.
"""
from __future__ import annotations

import math
import time
from pathlib import Path

import numpy as np
import taichi as ti

from . import output
from .boundary import GhostBoundary
from .case import Case
from .free_surface import FreeSurface
from .integrator import RK4, STAGE_TIME, time_step
from .neighbours import CellGrid
from .parameters import SchemeParams
from .particles import ESCAPED, FLUID, PERSISTENT, Particles
from .probes import (BodyForces, FrontProbes, PointProbes, RegionSums,
                     diagnostic_columns, diagnostics)
from .progress import Progress
from .scheme import DeltaPlusScheme
from .damping import DampingRegions
from .shifting import Shifting


class SimulationError(RuntimeError):
    """The run became unphysical (non-finite values, particles leaving the domain)."""


class Solver:
    def __init__(self, case: Case, precision: str = "f64"):
        self.case = case
        cfg = case.cfg
        dim = case.dim
        real = ti.f64 if precision == "f64" else ti.f32
        n = case.counts["total"]
        self.ps = Particles(dim, int(math.ceil(n * cfg["runtime"]["capacity_factor"])), real)
        self.ps.load(case.arrays)
        self.ps.set_phase_constants(case.phases)
        sch = cfg["scheme"]
        self.mach = case.u_ref / case.c_max
        self.prm = SchemeParams(dim, real)
        self.prm.set(dim=dim, dx=case.dx, h=case.h, gravity=cfg["physics"]["gravity"],
                     delta=sch["delta"], alpha=sch["alpha"], tic=sch["tic"],
                     shift_prefactor=sch["shift_coefficient"] * sch["cfl"] * self.mach * case.h ** 2,
                     shift_R=sch["shift_R"], shift_n=sch["shift_n"],
                     shift_cap=sch["shift_cap"] * case.dx, lambda_surface=sch["lambda_surface"],
                     lambda_interior=sch["lambda_interior"], lambda_splash=sch["lambda_splash"])
        self.grid = CellGrid(self.ps, case.domain_lo, case.domain_hi, 2.0 * case.h)  # support 2h
        self.boundary = GhostBoundary(self.ps, self.grid, case.motions, self.prm)
        self.damping = DampingRegions(case.dim, self.ps.real, cfg["absorbers"], sch["alpha"],
                                      sch["delta"], case.h, case.phases[0]["c0"])
        self.scheme = DeltaPlusScheme(self.ps, self.grid, self.prm, self.damping)
        self.free_surface = FreeSurface(self.ps, self.grid, self.prm)
        self.shifting = Shifting(self.ps)
        self.rk = RK4(self.ps)
        self.shift_on = sch["shifting"]
        self.remove_escaped = cfg["runtime"]["escaped"] == "remove"
        self.escaped = 0  # fluid particles removed so far (runtime.escaped = remove)
        self.events: list[str] = []  # messages for the log, taken by Simulation
        self.reorder_every = cfg["runtime"]["reorder_every"]
        self.t = 0.0
        self.steps = 0
        self.acc_max = 0.0
        self.dt = self.next_dt()

    # ------------------------------------------------------------------ one step
    def next_dt(self) -> float:
        sch = self.case.cfg["scheme"]
        return time_step(cfl=sch["cfl"], h=self.case.h, c_max=self.case.c_max,
                         alpha=self.damping.alpha_max,
                         c_alpha=self.case.c_max, dim=self.case.dim, acc_max=self.acc_max)

    def evaluate(self, t: float, reorder: bool = False) -> None:
        """Everything the right-hand side needs at state time t."""
        self.boundary.set_time(t)
        bad = self.grid.build(self.remove_escaped)
        if bad >= 0:
            raise SimulationError(self._describe_bad(bad, t))
        gone = int(self.grid.escaped[None])
        if gone:
            self.escaped += gone
            i = int(self.grid.escaped_last[None])
            self.events.append(
                f"t = {t:.6g} s: {gone} fluid particle(s) left the domain and were removed "
                f"(runtime.escaped = remove), e.g. particle {int(self.ps.pid[i])} at "
                f"{np.array2string(self.ps.pos[i].to_numpy(), precision=4)}; "
                f"{self.escaped} removed so far")
        if reorder:
            self.grid.reorder()
        self.scheme.equation_of_state()
        self.boundary.extrapolate_pressure()
        self.scheme.renormalisation_pass()
        self.free_surface.scan()

    def begin_step(self) -> None:
        """Stage-1 evaluation at the current time (probes and snapshots read this state)."""
        self.dt = self.next_dt()
        due = self.reorder_every > 0 and self.steps % self.reorder_every == 0
        self.evaluate(self.t, reorder=due)

    def finish_step(self) -> None:
        t, dt = self.t, self.dt
        self.rk.begin()
        acc = 0.0
        for s in range(4):
            if s > 0:
                self.evaluate(t + STAGE_TIME[s] * dt)
            self.scheme.right_hand_side(int(s == 3 and self.shift_on))
            acc = max(acc, float(self.scheme.acc_max[None]))
            self.rk.stage(s, dt)
        if self.shift_on:
            self.shifting.apply()
        self.acc_max = acc
        self.t = t + dt
        self.steps += 1

    def step(self) -> None:
        self.begin_step()
        self.finish_step()

    # ------------------------------------------------------------------ state access
    def state(self, names=PERSISTENT + ("p", "fs")) -> dict:
        return self.ps.snapshot(names)

    def load_state(self, arrays: dict, meta: dict) -> None:
        self.ps.load(arrays)
        self.t, self.steps, self.acc_max = meta["t"], meta["steps"], meta["acc_max"]
        self.escaped = int(np.count_nonzero(arrays["kind"] == ESCAPED))

    def _describe_bad(self, i: int, t: float) -> str:
        ps = self.ps
        x = ps.pos[i].to_numpy()
        kind = "fluid" if ps.kind[i] == FLUID else "wall ghost"
        where = f"particle {int(ps.pid[i])} ({kind}) at {np.array2string(x, precision=4)}"
        if not np.all(np.isfinite(x)):
            what = "its position is not finite"
        elif not np.all(np.isfinite(ps.vel[i].to_numpy())) or not math.isfinite(ps.rho[i]):
            what = "its velocity or density is not finite"
        else:
            lo, hi = self.case.domain_lo, self.case.domain_hi
            what = (f"it left the domain {np.round(lo, 4).tolist()} - {np.round(hi, 4).tolist()}"
                    " (runtime.domain)")
        return f"step {self.steps}, t = {t:.6g} s: {where}: {what}"


class Simulation:
    """A solver with its run directory: probes, snapshots, checkpoints, progress."""

    def __init__(self, case: Case, run_dir: Path, info: dict, resume: bool = False,
                 quiet: bool = False, live: bool = False, start_time: float = 0.0):
        self.case, self.run_dir, self.info = case, Path(run_dir), info
        cfg = case.cfg
        self.out_cfg = cfg["output"]
        self.end_time = cfg["case"]["end_time"]
        self.solver = Solver(case, info["precision"])
        s = self.solver
        self.points = PointProbes(s.ps, s.grid, s.prm, cfg, case.dx)
        self.paddles = [(n, m) for n, m, w in zip(case.body_names, case.motions, cfg["walls"])
                        if w["motion"]["type"] == "wavemaker"]
        self.fronts = FrontProbes(s.ps, case.dx, cfg["probes"]["front"])
        logged = [b for b, w in enumerate(cfg["walls"]) if w["force"]]
        self.forces = BodyForces(s.ps, s.grid, s.prm, logged,
                                 [case.body_names[b] for b in logged])
        pr = cfg["probes"]
        self.n_green = len(pr["green_water"])
        self.regions = RegionSums(s.ps, [r["box"] for r in pr["green_water"] + pr["regions"]])
        self.void_radius = cfg["probes"]["void_radius"]
        for sub in ("probes", "snapshots", "checkpoints"):
            (self.run_dir / sub).mkdir(parents=True, exist_ok=True)
            if not resume:  # a new run into an old directory starts clean
                for old in (self.run_dir / sub).iterdir():
                    if old.is_file():
                        old.unlink()
        self.snapshots: list[tuple[float, str]] = []
        self.next = {"probe": 0.0, "diag": 0.0, "snap": 0.0, "ckpt": 0.0}
        if start_time and not resume:  # a warm start (taichi_sph.precursor)
            s.t = float(start_time)
            self.next = dict.fromkeys(self.next, s.t)
        self.resumed_from = None
        self.wall_before, self._wall0 = 0.0, time.perf_counter()
        if resume:
            self._resume()
        self.csv = {}
        for family, names in self.points.columns().items():
            self.csv[family] = output.ProbeCSV(self.run_dir / f"probes/{family}.csv", names)
        if self.paddles:
            self.csv["paddle"] = output.ProbeCSV(self.run_dir / "probes/paddle.csv",
                                                 [f"{n}_{c}" for n, _ in self.paddles
                                                  for c in ("x", "u")])
        if self.fronts.names:
            self.csv["front"] = output.ProbeCSV(self.run_dir / "probes/front.csv", self.fronts.names)
        if self.forces.bodies:
            self.csv["forces"] = output.ProbeCSV(
                self.run_dir / "probes/forces.csv",
                [f"{n}_F{c}" for n in self.forces.names for c in "xyz"[:case.dim]])
        if pr["green_water"]:
            self.csv["green_water"] = output.ProbeCSV(self.run_dir / "probes/green_water.csv",
                                                      [r["name"] for r in pr["green_water"]])
        if pr["regions"]:
            self.csv["regions"] = output.ProbeCSV(
                self.run_dir / "probes/regions.csv",
                [f"{r['name']}_{c}" for r in pr["regions"] for c in ("volume", "particles",
                                                                      "surface")])
        self.csv["diagnostics"] = output.ProbeCSV(self.run_dir / "probes/diagnostics.csv",
                                                  diagnostic_columns(case.dim))
        self.live = None
        if live:
            from .live import LiveView

            rho0, c0 = case.phases[0]["rho0"], case.phases[0]["c0"]
            depth = cfg["case"]["reference_depth"]
            p_range = max(rho0 * float(np.linalg.norm(cfg["physics"]["gravity"])) * depth,
                          0.01 * rho0 * c0 ** 2 / 7.0)
            self.live = LiveView(s.ps, case.domain_lo, case.domain_hi, p_range)
        self.progress = Progress(self.end_time, case.counts["total"],
                                 interval=self.out_cfg["progress_interval"], quiet=quiet)

    # ------------------------------------------------------------------ schedule
    def _due(self, key: str, interval: float, t: float) -> bool:
        if t + 1e-12 < self.next[key]:
            return False
        self.next[key] = (math.floor(t / interval + 1e-9) + 1) * interval if interval > 0 else t
        return True

    def _record(self) -> None:
        s, t = self.solver, self.solver.t
        oc = self.out_cfg
        if oc["checkpoint_interval"] > 0 and s.steps > 0 and self._due("ckpt",
                                                                     oc["checkpoint_interval"], t):
            self.checkpoint()
        if oc["probe_interval"] == 0 or self._due("probe", oc["probe_interval"], t):
            for family, values in self.points.sample().items():
                self.csv[family].write(t, values)
            if self.paddles:
                self.csv["paddle"].write(t, [v for _, m in self.paddles
                                             for v in (m.signal.state(t)[:2])])
            if "front" in self.csv:
                self.csv["front"].write(t, self.fronts.sample())
            if "forces" in self.csv:
                self.csv["forces"].write(t, self.forces.sample())
            if self.regions.count:
                sums = self.regions.sample()
                if "green_water" in self.csv:
                    self.csv["green_water"].write(t, list(sums[: self.n_green, 0]))
                if "regions" in self.csv:
                    self.csv["regions"].write(t, [float(v) for v in
                                                  sums[self.n_green:].ravel()])
        if self._due("diag", oc["diagnostics_interval"], t):
            self.csv["diagnostics"].write(t, diagnostics(s.state(("pos", "vel", "rho", "mass",
                                                                   "kind", "fs")),
                                                         self.void_radius))
        if oc["snapshot_interval"] > 0 and self._due("snap", oc["snapshot_interval"], t):
            self.snapshot()
        elif s.steps == 0 and not self.snapshots:
            self.snapshot()

    def snapshot(self) -> None:
        s = self.solver
        name = f"snap_{len(self.snapshots):05d}.vtu"
        state = s.state()
        if s.escaped:  # removed particles are not part of the flow any more
            keep = state["kind"] != ESCAPED
            state = {k: v[keep] for k, v in state.items()}
        output.write_vtu(self.run_dir / "snapshots" / name, state, self.case.dim)
        self.snapshots.append((s.t, name))
        output.write_pvd(self.run_dir / "snapshots.pvd",
                         [(t, f"snapshots/{f}") for t, f in self.snapshots])

    def checkpoint(self) -> None:
        s = self.solver
        # wall_s: stepping time of the whole run up to here, over every resumed part
        meta = {"t": s.t, "steps": s.steps, "acc_max": s.acc_max, "next": self.next,
                "snapshots": self.snapshots,
                "wall_s": self.wall_before + time.perf_counter() - self._wall0}
        output.save_checkpoint(self.run_dir / "checkpoints", s.steps, s.state(PERSISTENT), meta)

    def _resume(self) -> None:
        found = output.load_checkpoint(self.run_dir / "checkpoints")
        if found is None:
            raise SimulationError(f"--resume: no checkpoint in {self.run_dir / 'checkpoints'}")
        arrays, meta = found
        self.solver.load_state(arrays, meta)
        self.next = meta["next"]
        self.next["ckpt"] = meta["t"] + 1e-9  # do not rewrite the checkpoint we start from
        self.snapshots = [tuple(e) for e in meta["snapshots"]]
        for csv in (self.run_dir / "probes").glob("*.csv"):
            output.truncate_csv(csv, meta["t"])
        self.resumed_from = {"t": meta["t"], "steps": meta["steps"]}
        # older checkpoints lack it; a --branch-from run counts its parent's time before the branch
        self.wall_before = meta.get("wall_s", 0.0)

    # ------------------------------------------------------------------ run
    def run(self, end_time: float | None = None) -> dict:
        end = self.end_time if end_time is None else end_time
        s = self.solver
        wall0 = self._wall0 = time.perf_counter()
        steps0 = s.steps
        try:
            while s.t < end - 1e-12:
                s.begin_step()
                self._record()
                s.finish_step()
                if s.events:
                    self.progress.message(s.events)
                    s.events.clear()
                self.progress.update(s.t, s.steps, s.dt)
                if self.live is not None and s.steps % 10 == 0:
                    self.live.update()
            s.begin_step()  # final state: derived fields for the last probes and snapshot
            if self.out_cfg["checkpoint_interval"] > 0 and s.steps > 0:
                # a checkpoint at the end: --resume to a later end time and --branch-from go
                # on from here (taken before this state's probes, like the periodic ones)
                self.checkpoint()
                self.next["ckpt"] = max(self.next["ckpt"], s.t + 1e-9)
            self._record()
            if not self.snapshots or self.snapshots[-1][0] < s.t:
                self.snapshot()
        finally:
            for f in self.csv.values():
                f.close()
        wall = time.perf_counter() - wall0
        steps = s.steps - steps0
        self.progress.finish()
        return {"wall_s": wall, "steps": steps, "t_end": s.t, "escaped": s.escaped,
                "run_steps": s.steps, "run_stepping_wall_s": self.wall_before + wall,
                "particle_steps_per_s": steps * self.case.counts["total"] / wall if wall else 0.0}
