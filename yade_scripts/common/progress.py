"""Progress of a long run, readable in a yade-batch log: stage, step, percent and time
left, printed at most every PRINT_EVERY_S seconds."""
from __future__ import annotations

import sys
import time

PRINT_EVERY_S = 10.0


class Progress:
    """``Progress(label).update(stage, done, total, note)`` prints one line when the last
    one is PRINT_EVERY_S old (or the stage changed). done, total: steps of the stage (total
    may be an upper bound; the time left is then a bound too)."""

    def __init__(self, label: str, every_s: float = PRINT_EVERY_S, stream=None):
        self.label = label
        self.every_s = float(every_s)
        self.stream = stream or sys.stdout
        self.started = time.time()
        self._last = -float("inf")
        self._stage = None
        self._stage_started = self.started
        self._stage_done0 = 0

    def update(self, stage: str, done: int, total: int, note: str = "") -> bool:
        now = time.time()
        if stage != self._stage:
            self._stage, self._stage_started, self._stage_done0 = stage, now, done
            self._last = -float("inf")
        if now - self._last < self.every_s:
            return False
        self._last = now
        rate = (done - self._stage_done0) / max(now - self._stage_started, 1e-9)
        left = (total - done) / rate if rate > 0 and total > done else 0.0
        pct = 100.0 * done / total if total else 100.0
        print(f"[{self.label}] {stage}: step {done}/{total} ({pct:.0f}%), "
              f"{left / 60:.1f} min left at most, {(now - self.started) / 60:.1f} min so far"
              + (f"; {note}" if note else ""), file=self.stream, flush=True)
        return True
