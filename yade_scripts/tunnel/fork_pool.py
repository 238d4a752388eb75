"""Run many cases that share a starting state: build the state once per group, then fork
one child process per case from it (issue 10, item 7: the cost of a case).

Why. A tunnel case spends about a quarter of its time building its ground (stage 1), and
Debian's YADE cannot save and reload that ground with CPM's contact state intact
(``ground.py``). A child forked after the build inherits the whole state in memory, CPM's
included; ``results/tunnel/fork_ground_probe.csv`` shows a forked case equal, number for
number, to one that built its own ground.

The pool knows nothing of YADE: ``build(group)`` makes the shared state in this process and
``run(item)`` runs in a child. At most ``jobs`` processes compute at once, and the parent
counts as one of them while it builds, so ``jobs`` = cores keeps the machine exactly busy.
A child that fails is reported (its log says why) and the others go on; a child writes its
own results (write, then rename), so a failed or interrupted child leaves what was stored
before.
"""
from __future__ import annotations

import os
import signal
import sys
import time
from dataclasses import dataclass, field
from typing import Callable, Hashable, Iterable


@dataclass
class ChildOutcome:
    """What one child did: its item's label, exit status (0: done), wall time (s) and log."""
    label: str
    status: int
    wall_s: float
    log: str | None


@dataclass
class PoolReport:
    """Every child's outcome, and the wall time (s) of each group's shared build."""
    outcomes: list = field(default_factory=list)
    build_wall_s: dict = field(default_factory=dict)

    @property
    def failed(self) -> list:
        return [o for o in self.outcomes if o.status != 0]


def group_items(items: Iterable, key: Callable[[object], Hashable]) -> list:
    """[(key, [items])] in the order each key first appears: one shared build per key."""
    groups: dict = {}
    for item in items:
        groups.setdefault(key(item), []).append(item)
    return list(groups.items())


def run_pool(groups: list, build: Callable, run: Callable, *, jobs: int,
             label: Callable[[object], str] = str, log_dir=None, echo=print) -> PoolReport:
    """For each (key, items) of ``groups``: ``build(key, items)`` here (its return value is
    what the children inherit, and goes to ``run`` as its second argument), then
    ``run(item, built)`` in a forked child per item, at most ``jobs`` processes computing
    at once. A child's stdout and stderr go to ``log_dir/<label>.log`` when log_dir is
    given. Returns the children's outcomes; raises nothing for a failed child."""
    if int(jobs) < 1:
        raise ValueError(f"jobs (processes at once, -) must be at least 1, got {jobs!r}")
    jobs = int(jobs)
    report = PoolReport()
    running: dict = {}          # pid -> (label, start time, log path)

    def reap():
        """Wait for one child to end, and record it."""
        pid, status = os.waitpid(-1, 0)
        while pid not in running:            # some other child of this process
            pid, status = os.waitpid(-1, 0)
        name, t0, log = running.pop(pid)
        code = os.waitstatus_to_exitcode(status)
        report.outcomes.append(ChildOutcome(name, code, time.time() - t0, log))
        echo(f"[pool] {name}: {'done' if code == 0 else f'FAILED (exit {code})'} after "
             f"{time.time() - t0:.0f} s" + (f"; log {log}" if log else ""))

    try:
        for key, items in groups:
            while len(running) >= jobs:      # the build needs a free core too
                reap()
            t0 = time.time()
            built = build(key, items)
            report.build_wall_s[key] = time.time() - t0
            echo(f"[pool] shared state {key} built in {report.build_wall_s[key]:.0f} s "
                 f"for {len(items)} case(s)")
            for item in items:
                while len(running) >= jobs:
                    reap()
                name = label(item)
                log = os.path.join(str(log_dir), f"{name}.log") if log_dir else None
                sys.stdout.flush()
                sys.stderr.flush()           # or the child repeats what is buffered here
                pid = os.fork()
                if pid == 0:
                    _child(run, item, built, log)
                running[pid] = (name, time.time(), log)
                echo(f"[pool] {name}: started (pid {pid})")
        while running:
            reap()
    except BaseException:
        for pid in running:                  # interrupted: stop the children, then say so
            try:
                os.kill(pid, signal.SIGTERM)
            except ProcessLookupError:
                pass
        raise
    return report


def _child(run: Callable, item, built, log) -> None:
    """The child: run one item with the inherited state, then leave without returning
    into the parent's code (os._exit)."""
    code = 1
    try:
        signal.signal(signal.SIGTERM, signal.SIG_DFL)
        if log:
            fd = os.open(log, os.O_WRONLY | os.O_CREAT | os.O_TRUNC, 0o644)
            os.dup2(fd, 1)
            os.dup2(fd, 2)
            os.close(fd)
            # Python's streams may not be the descriptors (a test runner captures them).
            sys.stdout = os.fdopen(1, "w", buffering=1, closefd=False)
            sys.stderr = os.fdopen(2, "w", buffering=1, closefd=False)
        run(item, built)
        code = 0
    except BaseException:
        import traceback
        traceback.print_exc()
    finally:
        try:
            sys.stdout.flush()
            sys.stderr.flush()
        finally:
            os._exit(code)
