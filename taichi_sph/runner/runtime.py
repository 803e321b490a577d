"""Taichi initialisation: the backend and float precision a run uses, reported, never guessed."""

from __future__ import annotations

import os

ARCHS = ("cpu", "cuda", "vulkan", "auto")


class BackendError(RuntimeError):
    """The requested backend cannot be started on this machine."""


def init(
    arch: str = "cpu",
    precision: str = "f64",
    threads: int = 0,
    debug: bool = False,
    profile: bool = False,
) -> dict:
    """Start Taichi once; return {'arch': ..., 'precision': ...} of what actually runs.

    `auto` tries cuda, then vulkan (f32 fields only), then cpu, and says which one it got. A
    named GPU backend that is unavailable is an error, not a silent fall-back to the CPU;
    float64 fields on Vulkan are refused (its shaders have no f64 pow). `profile` turns on
    Taichi's kernel profiler (benchmarks only: it times every launch).
    """
    import taichi as ti

    if arch not in ARCHS:
        raise BackendError(f"--arch {arch!r}: must be one of {', '.join(ARCHS)}")
    if arch == "vulkan" and precision == "f64":
        raise BackendError(
            "--arch vulkan: runtime.precision f64 is not available there (Vulkan shaders have"
            " no float64 pow for the equation of state); use --set runtime.precision=f32"
        )
    fp = ti.f64 if precision == "f64" else ti.f32
    kwargs = dict(
        default_fp=fp,
        default_ip=ti.i32,
        offline_cache=True,
        debug=debug,
        log_level=ti.WARN,
        random_seed=0,
        kernel_profiler=profile,
    )
    if threads:
        kwargs["cpu_max_num_threads"] = threads
    candidates = {
        "cpu": [ti.cpu],
        "cuda": [ti.cuda],
        "vulkan": [ti.vulkan],
        "auto": ([ti.cuda, ti.vulkan, ti.cpu] if precision == "f32" else [ti.cuda, ti.cpu]),
    }[arch]
    for cand in candidates:
        try:
            ti.init(arch=cand, **kwargs)
        except Exception:  # noqa: BLE001 - Taichi raises several types
            continue
        got = ti.lang.impl.current_cfg().arch
        name = {ti.x64: "cpu", ti.arm64: "cpu", ti.cuda: "cuda", ti.vulkan: "vulkan"}.get(
            got, str(got)
        )
        want = {ti.cpu: "cpu", ti.cuda: "cuda", ti.vulkan: "vulkan"}[cand]
        if name != want and arch != "auto":
            continue  # Taichi fell back on its own: refuse rather than run elsewhere silently
        if name == want:
            return {
                "arch": name,
                "precision": precision,
                "positions": "f64",
                "threads": threads or os.cpu_count(),
            }
    raise BackendError(f"--arch {arch}: backend not available on this machine (try --arch cpu)")
