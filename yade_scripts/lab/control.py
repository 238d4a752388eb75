"""The control loop of a displacement-driven laboratory test (the pull-out and the direct
shear test): one place for the ramp, the records, the crack snapshots and the stop rules.

Every ``record_every_steps`` (a PyRunner, ``common.runners.run_until``):
  * the driven bodies get ramp * velocity, ramp rising linearly from 0 to 1 over
    ``ramp_steps`` (an abrupt start sends a stress wave);
  * the cracks are read every ``crack_every_steps``;
  * the test's ``measure()`` returns (load N, displacement m, record row);
  * the test stops at ``max_displacement_m``, when ``extra_stop()`` says so, or once the
    load has fallen below ``stop_fraction`` of its peak beyond ``past_peak_factor`` times
    the peak's displacement and beyond ``min_displacement_m``.
The run is bounded: three times the steps the drive needs to reach max_displacement_m,
plus the ramp; a test whose stop rule never holds within them is an error.
"""
from __future__ import annotations

from dataclasses import dataclass

from ..common.runners import run_until
from ..common.validation import require_at_least, require_non_negative, require_positive


@dataclass(frozen=True)
class DisplacementControl:
    velocity_m_per_s: float
    ramp_steps: int
    record_every_steps: int
    crack_every_steps: int
    max_displacement_m: float
    stop_fraction: float
    past_peak_factor: float
    min_displacement_m: float = 0.0

    def __post_init__(self):
        require_positive("velocity_m_per_s", self.velocity_m_per_s, "m/s")
        require_at_least("ramp_steps", self.ramp_steps, 0, "(steps)")
        require_at_least("record_every_steps", self.record_every_steps, 1, "(steps)")
        require_at_least("crack_every_steps", self.crack_every_steps, 1, "(steps)")
        require_positive("max_displacement_m", self.max_displacement_m, "m")
        require_positive("stop_fraction", self.stop_fraction, "(-)")
        require_at_least("past_peak_factor", self.past_peak_factor, 1.0, "(-)")
        require_non_negative("min_displacement_m", self.min_displacement_m, "m")


def run_displacement_controlled(control: DisplacementControl, *, drive, measure, cracks,
                                watch=None, extra_stop=None, label="lab_control") -> list:
    """Run the test (module docstring); returns the record rows."""
    from yade import O
    start = O.iter
    rows = []
    state = {"peak": 0.0, "peak_disp": 0.0}

    def tick():
        ramp = min(1.0, (O.iter - start) / max(control.ramp_steps, 1))
        drive(ramp * control.velocity_m_per_s)
        if (O.iter - start) % control.crack_every_steps < control.record_every_steps:
            cracks.snapshot()
        load, disp, row = measure()
        rows.append(row)
        if load > state["peak"]:
            state["peak"], state["peak_disp"] = load, disp
        if disp >= control.max_displacement_m:
            return True
        if extra_stop is not None and extra_stop():
            return True
        return (state["peak"] > 0 and load < control.stop_fraction * state["peak"]
                and disp > max(control.past_peak_factor * state["peak_disp"],
                               control.min_displacement_m))

    max_steps = int(3 * control.max_displacement_m / (control.velocity_m_per_s * O.dt)
                    + control.ramp_steps)
    run_until(tick, control.record_every_steps, max_steps, watch=watch, label=label)
    return rows
