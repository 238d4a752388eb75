"""The final state's criterion (yade_scripts/tunnel/settling.py): the wall speed read from
sector medians, so that a wall at rest reads zero whatever one grain does, and a wall
creeping at a known rate reads that rate."""
import math
import re

import numpy as np
import pytest

from yade_scripts.tunnel.settling import (SettlingCriterion, wall_profile_m,
                                          wall_speed_m_per_s)

D = 1.9
ANGLES = np.arange(0.0, 360.0, 6.0)   # 60 perimeter particles, five per 30 deg sector


def test_creeping_wall_reads_its_rate():
    # Every grain of the wall moves inwards at 2 mm/s: the profile's speed is 2 mm/s.
    hist = [(t, wall_profile_m(ANGLES, np.full(ANGLES.size, 0.5 + 2e-3 * t), D))
            for t in np.arange(0, 6, 0.5)]
    assert wall_speed_m_per_s(hist, 2.5) == pytest.approx(2e-3, rel=1e-9)


def test_one_falling_grain_does_not_move_the_wall():
    # The wall rests at 0.5 m; one grain drops 1 m per second out of its stretch of wall.
    def u(t):
        v = np.full(ANGLES.size, 0.5)
        v[15] += 1.0 * t
        return v
    hist = [(t, wall_profile_m(ANGLES, u(t), D))
            for t in np.arange(0, 6, 0.5)]
    assert wall_speed_m_per_s(hist, 2.5) < 1e-12
    # A whole sector coming down does move it.
    def sector(t):
        v = np.full(ANGLES.size, 0.5)
        v[12:19] += 0.1 * t
        return v
    hist = [(t, wall_profile_m(ANGLES, sector(t), D))
            for t in np.arange(0, 6, 0.5)]
    assert wall_speed_m_per_s(hist, 2.5) == pytest.approx(0.1, rel=1e-9)


def test_speed_needs_a_full_window():
    hist = [(0.0, np.zeros(24)), (1.0, np.ones(24))]
    assert math.isnan(wall_speed_m_per_s(hist, 2.5))
    assert math.isnan(wall_speed_m_per_s([], 2.5))


@pytest.mark.parametrize("field, value, unit", [("max_wall_speed_m_per_s", 0.0, "m/s"),
                                                ("window_s", -1.0, "s"),
                                                ("max_unbalanced_ratio", 0.0, "(-)")])
def test_bad_criterion_names_the_parameter(field, value, unit):
    with pytest.raises(ValueError, match=rf"{field} must be > 0 {re.escape(unit)}"):
        SettlingCriterion(**{field: value})


def test_the_budget_is_the_same_time_at_any_time_step():
    # Bolts lower the time step (1.28e-3 to 1.04e-3 s, 2.6e-4 s at interface k_n 9e9):
    # the budget in time gives each case the same 25 s, in more steps.
    c = SettlingCriterion()
    for dt in (1.28e-3, 1.04e-3, 2.59e-4):
        steps = c.budget_steps(dt)
        assert c.max_time_s <= steps * dt < c.max_time_s + dt
    assert c.budget_steps(1e-3) == 25_000
    # max_steps bounds it.
    assert SettlingCriterion(max_time_s=25.0, max_steps=1000).budget_steps(1e-3) == 1000
    with pytest.raises(ValueError, match=r"max_time_s must be > 0 s"):
        SettlingCriterion(max_time_s=0.0)
    with pytest.raises(ValueError, match=r"dt_s must be > 0 s"):
        c.budget_steps(0.0)
