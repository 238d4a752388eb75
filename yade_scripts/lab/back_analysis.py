"""Back analysis: fit two micro-parameters to two laboratory targets, automatically.

Method (a quasi-Newton search, Broyden 1965, in logarithms): the peak load P and the
displacement at peak u of a test are modelled as locally affine in the logarithms of the
two parameters x, log y = log y_k + J (log x - log x_k). J starts from what the physics
of the test says (e.g. a peak proportional to a strength, a displacement inversely
proportional to a stiffness) and is corrected after every run by Broyden's rank-one
update, so no run is spent on finite differences. Each step solves J dlog x = log(target
/ y) and is limited to a factor max_step_factor per parameter. The search stops when both
targets are met within the acceptance tolerances, or after max_runs.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..common.validation import require_positive


@dataclass(frozen=True)
class Target:
    """A measured quantity to match: name, value and the accepted relative error (-)."""
    name: str
    value: float
    tolerance: float

    def __post_init__(self):
        require_positive(f"target {self.name}", self.value, "(its unit)")
        require_positive(f"tolerance of {self.name}", self.tolerance, "(-)")


def broyden_fit(run, start: dict, targets: tuple, jacobian_guess, *, max_runs: int = 6,
                max_step_factor: float = 3.0, log=None):
    """Fit the parameters of `start` ({name: positive value}) so that run(params) returns
    values matching `targets` (two Target, in the order run returns them).

    jacobian_guess: d log(outputs) / d log(parameters), rows outputs, columns parameters.
    log: list to which one dict per run is appended (parameters, outputs, errors).
    Returns (best parameters, best outputs, converged?).
    """
    names = list(start)
    if len(names) != len(targets) or len(names) != 2:
        raise ValueError("broyden_fit fits exactly two parameters to two targets")
    for n in names:
        require_positive(f"start value of {n}", start[n], "(its unit)")
    x = np.log([float(start[n]) for n in names])
    goal = np.log([t.value for t in targets])
    tol = np.array([t.tolerance for t in targets])
    J = np.array(jacobian_guess, dtype=float)
    log = [] if log is None else log
    best = None
    previous = None
    for k in range(max_runs):
        params = {n: float(math.exp(v)) for n, v in zip(names, x)}
        outputs = np.array(run(params), dtype=float)
        if np.any(~np.isfinite(outputs)) or np.any(outputs <= 0):
            raise RuntimeError(f"back analysis: run {k} with {params} gave outputs {outputs}")
        rel = outputs / np.exp(goal) - 1.0
        score = float(np.max(np.abs(rel) / tol))
        log.append({"run": k, **params, **{t.name: o for t, o in zip(targets, outputs)},
                    **{f"{t.name}_rel_error": r for t, r in zip(targets, rel)},
                    "score": score})
        if best is None or score < best[2]:
            best = (params, outputs, score)
        if np.all(np.abs(rel) <= tol):
            return params, outputs, True
        y = np.log(outputs)
        if previous is not None:  # Broyden's update from the last step
            dx, dy = x - previous[0], y - previous[1]
            if float(dx @ dx) > 0:
                J = J + np.outer(dy - J @ dx, dx) / float(dx @ dx)
        previous = (x.copy(), y.copy())
        step = np.linalg.solve(J, goal - y)
        limit = math.log(max_step_factor)
        step = np.clip(step, -limit, limit)
        x = x + step
    return best[0], best[1], False
