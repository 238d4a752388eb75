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


# The issues' acceptance bounds for a lab fit (relative errors of the mean over seeds),
# and where the search aims inside them, so that a fitted case keeps a margin.
LAB_ACCEPTANCE = {"peak_kN": 0.10, "disp_at_peak_mm": 0.25}
AIM = 0.5


def lab_search_targets(peak_kN: float, disp_at_peak_mm: float) -> tuple:
    """The two Targets a lab fit searches for: the lab's peak (kN, read per m of
    thickness) and its displacement (mm), each at AIM times its acceptance bound."""
    return (Target("peak_kN", peak_kN, AIM * LAB_ACCEPTANCE["peak_kN"]),
            Target("disp_at_peak_mm", disp_at_peak_mm, AIM * LAB_ACCEPTANCE["disp_at_peak_mm"]))


def seed_spread(measures) -> dict:
    """Mean, sample standard deviation and range of [(peak kN/m, disp mm)] over seeds."""
    a = np.asarray(measures, float).reshape(-1, 2)
    std = a.std(axis=0, ddof=1) if len(a) > 1 else np.zeros(2)
    return {"peak_kN_per_m_mean": float(a[:, 0].mean()), "peak_kN_per_m_std": float(std[0]),
            "peak_kN_per_m_min": float(a[:, 0].min()), "peak_kN_per_m_max": float(a[:, 0].max()),
            "disp_at_peak_mm_mean": float(a[:, 1].mean()), "disp_at_peak_mm_std": float(std[1])}


@dataclass
class SeedFit:
    """What a fit on the mean over packing seeds found (``fit_mean_of_seeds``)."""
    params: dict
    outputs: tuple          # (mean peak kN/m, mean disp mm) of the returned run
    converged: bool         # within the aim (half the acceptance bounds)
    targets: tuple
    log: list               # one row per run: parameters, means, errors, every seed's values
    best_run: int           # the run whose parameters were returned (the best, not the last)
    fitted_seeds: dict      # {seed: (peak kN/m, disp mm)} of that run

    @property
    def rel_errors(self) -> dict:
        return {t.name: o / t.value - 1 for t, o in zip(self.targets, self.outputs)}

    @property
    def accepted(self) -> bool:
        return all(abs(self.rel_errors[k]) <= LAB_ACCEPTANCE[k] for k in LAB_ACCEPTANCE)

    def record(self) -> dict:
        """The fit's stored fields: the mean and every seed against the lab."""
        return {
            "achieved": {"peak_kN_per_m": self.outputs[0], "disp_at_peak_mm": self.outputs[1]},
            "best_run": f"run{self.best_run}",
            "seeds": list(self.fitted_seeds),
            "achieved_by_seed": {str(s): {"peak_kN_per_m": p, "disp_at_peak_mm": d}
                                 for s, (p, d) in self.fitted_seeds.items()},
            "seed_spread": seed_spread(list(self.fitted_seeds.values())),
            "targets": {"peak_kN_per_m": self.targets[0].value,
                        "disp_at_peak_mm": self.targets[1].value},
            "rel_errors": self.rel_errors, "accepted_within": LAB_ACCEPTANCE,
            "accepted": self.accepted, "converged_within_aim": self.converged,
            "runs": len(self.log)}


def fit_mean_of_seeds(measure_seeds, start: dict, lab_target: tuple, jacobian_guess, *,
                      max_runs: int = 6) -> SeedFit:
    """Fit two parameters so that the mean over packing seeds of (peak kN/m, disp mm)
    meets the lab's (lab_target = (peak kN, disp mm)): ``broyden_fit`` on the seeds' mean.

    measure_seeds(params, k) runs the k-th run on every seed and returns {seed: (peak
    kN/m, disp mm)}; how it runs them (in turn, in parallel processes) is its own affair.
    """
    targets = lab_search_targets(*lab_target)
    log, by_seed = [], []

    def run(params):
        measures = measure_seeds(params, len(log))
        by_seed.append(measures)
        spread = seed_spread(list(measures.values()))
        return spread["peak_kN_per_m_mean"], spread["disp_at_peak_mm_mean"]

    params, outputs, converged = broyden_fit(run, start, targets, jacobian_guess,
                                             max_runs=max_runs, log=log)
    for row, measures in zip(log, by_seed):  # each run's seeds beside its mean
        for seed, (p, d) in measures.items():
            row[f"peak_kN_per_m_s{seed}"], row[f"disp_at_peak_mm_s{seed}"] = p, d
    best = next(k for k, row in enumerate(log) if all(row[n] == v for n, v in params.items()))
    return SeedFit(params=params, outputs=tuple(float(o) for o in outputs),
                   converged=bool(converged), targets=targets, log=log, best_run=best,
                   fitted_seeds=by_seed[best])
