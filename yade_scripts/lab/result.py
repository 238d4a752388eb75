"""What every laboratory test run measures; each test's result adds its own details."""
from __future__ import annotations

from dataclasses import dataclass

from ..common.conventions import force_per_unit_thickness


@dataclass
class LabResult:
    """curve: arrays of the records (at least displacement_m and the load);
    peak_N, displacement_at_peak_m: the load's peak in the slab (N) and where (m);
    cracks: cracks.CrackRecorder.cracks(); failure_mode: the test's stated rule;
    balance_error (-): applied load against the supports (force_balance.py);
    particles, steps, dt_s (s), wall_s (s): the run's cost."""
    curve: dict
    peak_N: float
    displacement_at_peak_m: float
    slab_thickness_m: float
    cracks: dict
    failure_mode: str
    balance_error: float
    particles: int
    steps: int
    dt_s: float
    wall_s: float

    @property
    def peak_per_unit_thickness_N(self) -> float:
        return force_per_unit_thickness(self.peak_N, self.slab_thickness_m)

    def details(self) -> dict:
        """The test's own summary entries."""
        return {}

    def summary(self) -> dict:
        return {"peak_N": self.peak_N, "peak_kN_per_m": self.peak_per_unit_thickness_N / 1e3,
                "disp_at_peak_mm": self.displacement_at_peak_m * 1e3,
                "failure_mode": self.failure_mode, "cracks": int(len(self.cracks["kind"])),
                **self.details(), "balance_error": self.balance_error,
                "particles": self.particles, "steps": self.steps, "dt_s": self.dt_s,
                "wall_s": self.wall_s, "slab_thickness_m": self.slab_thickness_m}
