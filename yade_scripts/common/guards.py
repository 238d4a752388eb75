"""Simulations guard themselves: a time step checked against every stiffness in the scene,
and a watch that stops a run whose kinetic energy turns NaN or explodes."""
from __future__ import annotations

import math

from .validation import require_positive


def scene_timestep_limits_s(interface=None) -> dict:
    """Stable time-step limits (s) of the scene's parts.

    pwave: the P-wave estimate min R sqrt(rho/E) over every sphere that can move (rock
        and bolt balls; bodies with every degree of freedom blocked are skipped);
    interface: the PIM springs' sqrt(m/k) bound (pim_engine.PimInterface), if any;
    combined: both stiffnesses acting on one body, 1 / sqrt(1/dt_p^2 + 1/dt_i^2).
    """
    limits = {"pwave": pwave_timestep_s()}
    if interface is not None and interface.bolts:
        limits["interface"] = float(interface.critical_timestep_s())
        limits["combined"] = 1.0 / math.sqrt(limits["pwave"] ** -2 + limits["interface"] ** -2)
    else:
        limits["combined"] = limits["pwave"]
    return limits


def pwave_timestep_s() -> float:
    """min R / sqrt(E / rho) (s) over the spheres that can move: YADE's PWaveTimeStep
    (its formula), except that a fixed body, e.g. a held bolt, does not limit the step.
    The one place the P-wave step is computed."""
    from yade import O
    from yade import wrapper as w
    dt = math.inf
    for b in O.bodies:
        if b is None or not isinstance(b.shape, w.Sphere) or b.state.blockedDOFs == "xyzXYZ":
            continue
        young = getattr(b.material, "young", 0.0)
        if young > 0:
            dt = min(dt, b.shape.radius / math.sqrt(young / b.material.density))
    return dt


def stable_timestep_s(interface=None, safety: float = 0.5) -> float:
    """A time step (s) of `safety` (-) times the scene's combined limit."""
    require_positive("safety", safety, "(-)")
    return safety * scene_timestep_limits_s(interface)["combined"]


def check_timestep(dt_s: float, interface=None) -> dict:
    """Raise ValueError if dt_s (s) exceeds any limit of the scene; returns the limits."""
    require_positive("time step dt_s", dt_s, "s")
    limits = scene_timestep_limits_s(interface)
    for name, limit in limits.items():
        if dt_s > limit:
            raise ValueError(f"time step dt_s = {dt_s:.4g} s exceeds the {name} stability "
                             f"limit {limit:.4g} s of this scene (limits: "
                             + ", ".join(f"{k} {v:.4g} s" for k, v in limits.items()) + ")")
    return limits


class RunawayError(RuntimeError):
    """The simulation became unphysical (NaN or exploding kinetic energy)."""


class EnergyWatch:
    """Checks kinetic energy every `period` steps; pauses the run and records why when it is
    NaN or above max_kinetic_energy_J (J). Call ``raise_if_tripped()`` after ``O.run``."""

    def __init__(self, max_kinetic_energy_J: float, period: int = 100, label: str = "watch"):
        self.max_kinetic_energy_J = require_positive("max_kinetic_energy_J",
                                                     max_kinetic_energy_J, "J")
        self.period = int(period)
        self.label = label
        self.reason = None
        self.peak_kinetic_energy_J = 0.0

    def engine(self):
        from .runners import python_runner
        return python_runner(self.check, self.period, self.label)

    def check(self):
        from yade import O, utils
        ke = float(utils.kineticEnergy())
        self.peak_kinetic_energy_J = max(self.peak_kinetic_energy_J, ke if ke == ke else 0.0)
        if not math.isfinite(ke):
            self.reason = f"kinetic energy is {ke} at step {O.iter}"
        elif ke > self.max_kinetic_energy_J:
            self.reason = (f"kinetic energy {ke:.4g} J exceeds the bound "
                           f"{self.max_kinetic_energy_J:.4g} J at step {O.iter}")
        if self.reason:
            O.pause()

    def raise_if_tripped(self):
        if self.reason:
            raise RunawayError("simulation stopped: " + self.reason)


def run_guarded(steps: int, watch: EnergyWatch | None = None):
    """O.run(steps) and wait; raise RunawayError if the watch stopped it."""
    from yade import O
    O.run(int(steps), True)
    if watch is not None:
        watch.raise_if_tripped()
