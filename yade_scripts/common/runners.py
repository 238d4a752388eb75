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


def run_until(controller, period: int, max_steps: int, watch=None, label="controller"):
    """Run the scene, calling controller() every `period` steps until it returns True (or
    max_steps pass); the energy watch, if any, is checked at the end. Returns steps run."""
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
    return O.iter - start
