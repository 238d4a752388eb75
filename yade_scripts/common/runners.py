"""Python callables run by YADE inside its loop.

A ``PyRunner`` executes a command string in ``__main__``; the callables it should call are
kept in one registry there, so a runner's command is a short lookup and call.
"""
from __future__ import annotations

import sys

REGISTRY_NAME = "_rockbolt_runners"


def registry() -> dict:
    main = sys.modules["__main__"].__dict__
    return main.setdefault(REGISTRY_NAME, {})


def python_runner(function, iter_period: int, label: str):
    """A PyRunner calling function() every iter_period steps."""
    from yade import wrapper as w
    registry()[label] = function
    return w.PyRunner(command=f"{REGISTRY_NAME}[{label!r}]()", iterPeriod=int(iter_period),
                      label=label)


class StopConditionNotReached(RuntimeError):
    """A controlled run used up its step bound before its stop condition held."""


def run_until(controller, period: int, max_steps: int, watch=None, label="controller",
              require_stop: bool = True):
    """Run the scene, calling controller() every `period` steps until it returns True,
    for at most max_steps (a run is always bounded); the energy watch, if any, is checked
    at the end. Returns the steps run. require_stop: reaching max_steps before the
    controller returned True raises StopConditionNotReached."""
    from yade import O
    state = {"done": False}

    def tick():
        if not state["done"] and controller():
            state["done"] = True
            O.pause()

    runner = python_runner(tick, period, label)
    O.engines = O.engines + [runner]
    start = O.iter
    try:
        O.run(int(max_steps), True)
    finally:
        O.engines = [e for e in O.engines if e.label != label]
        registry().pop(label, None)
    if watch is not None:
        watch.raise_if_tripped()
    if require_stop and not state["done"]:
        raise StopConditionNotReached(
            f"{label}: the stop condition did not hold within max_steps {int(max_steps)} "
            "(steps); the loading did not reach its end (check the velocity, m/s, and the "
            "step bound)")
    return O.iter - start
