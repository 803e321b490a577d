"""Progress line: simulated time / end, steps, dt, particles, particle-steps per second, ETA."""

from __future__ import annotations

import sys
import time


def _clock(seconds: float) -> str:
    if seconds != seconds or seconds == float("inf"):
        return "--:--"
    m, s = divmod(int(seconds), 60)
    h, m = divmod(m, 60)
    return f"{h:d}:{m:02d}:{s:02d}" if h else f"{m:02d}:{s:02d}"


class Progress:
    def __init__(
        self, end_time: float, particles: int, interval: float = 2.0, quiet=False, stream=None
    ):
        self.end, self.n, self.interval, self.quiet = end_time, particles, interval, quiet
        self.stream = stream or sys.stderr
        self.tty = hasattr(self.stream, "isatty") and self.stream.isatty()
        self.start = self.last = time.perf_counter()
        self.last_steps = None
        self.t0 = None
        self.rate = 0.0

    def update(
        self, t: float, steps: int, dt: float, particles: int | None = None, work=None
    ) -> None:
        """`particles`: the count now (air is seeded during a run); `work`: particle-steps so
        far (default: steps times the count)."""
        now = time.perf_counter()
        if particles is not None:
            self.n = particles
        work = steps * self.n if work is None else work
        if self.last_steps is None:
            self.last_steps, self.t0, self.t_last, self.last_work = steps, t, t, work
            self.last = now
            return
        if now - self.last < self.interval:
            return
        self.rate = (work - self.last_work) / (now - self.last)
        self.last_work = work
        sim_rate = (t - self.t_last) / (now - self.last)
        eta = (self.end - t) / sim_rate if sim_rate > 0 else float("inf")
        self.last, self.last_steps, self.t_last = now, steps, t
        if not self.quiet:
            line = (
                f"t = {t:9.4f} / {self.end:g} s  step {steps:8d}  dt {dt:.3e} s  "
                f"{self.n} particles  {self.rate:.3g} particle-steps/s  ETA {_clock(eta)}"
            )
            self.stream.write(("\r" + line) if self.tty else line + "\n")
            self.stream.flush()

    def message(self, lines) -> None:
        """Log lines that must be seen, even with quiet (on their own lines)."""
        for line in lines:
            self.stream.write(("\n" if self.tty and not self.quiet else "") + line + "\n")
        self.stream.flush()

    def finish(self) -> None:
        if self.tty and not self.quiet:
            self.stream.write("\n")
