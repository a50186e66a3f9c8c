"""Progress for long runs: a bar with ETA on a terminal, plain log lines otherwise (render-farm logs)."""
from __future__ import annotations

import sys
import time


class ProgressPrinter:
    """Callable as ``progress(stage, done, total, detail)`` (the signature bake() uses)."""

    def __init__(self, stream=None, tty: bool | None = None, width: int = 30):
        self.stream = stream or sys.stderr
        self.tty = self.stream.isatty() if tty is None else tty
        self.width = width
        self.t0 = time.monotonic()
        self._stage = None
        self._last_line = 0.0

    def __call__(self, stage: str, done: int, total: int, detail: str = "") -> None:
        now = time.monotonic()
        if stage != self._stage:
            self._stage, self.t0 = stage, now
        elapsed = now - self.t0
        eta = elapsed / done * (total - done) if done else float("nan")
        if self.tty:
            filled = int(self.width * done / total) if total else self.width
            bar = "#" * filled + "-" * (self.width - filled)
            self.stream.write(f"\r{stage:>8} [{bar}] {done}/{total}  {elapsed:5.1f}s  eta {eta:5.1f}s  {detail[:30]:<30}")
            if done >= total:
                self.stream.write("\n")
        elif done >= total or now - self._last_line >= 2.0 or done == 1:
            self.stream.write(f"fxtex: {stage} {done}/{total} ({elapsed:.1f}s, eta {eta:.0f}s) {detail}\n")
            self._last_line = now
        self.stream.flush()
