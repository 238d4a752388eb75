"""The perimeter loads of the excavation (yade_scripts/tunnel/excavation.py): the removed
contacts' forces act at material points of the perimeter particle, so their moment turns
with it, and a particle that turns freely swings under them instead of spinning up."""
import math

import numpy as np
import pytest

from yade_scripts.tunnel.excavation import Opening, follower_torque_Nm


def test_follower_torque_is_the_moment_of_the_turned_arms():
    rng = np.random.default_rng(3)
    arms, forces = rng.normal(size=(5, 2)), rng.normal(size=(5, 2))
    torque = np.sum(arms[:, 0] * forces[:, 1] - arms[:, 1] * forces[:, 0])
    radial = np.sum(arms[:, 0] * forces[:, 0] + arms[:, 1] * forces[:, 1])
    for phi in (0.0, 0.3, -2.0, 7.0):
        c, s = math.cos(phi), math.sin(phi)
        turned = arms @ np.array([[c, s], [-s, c]])     # each arm turned by phi
        expected = np.sum(turned[:, 0] * forces[:, 1] - turned[:, 1] * forces[:, 0])
        assert follower_torque_Nm(torque, radial, phi) == pytest.approx(expected, abs=1e-12)


def _free_grain(fresh_scene, pure_couple_N):
    """One free grain (no contact, no gravity, no damping) loaded like a perimeter
    particle by a pure couple: +F and -F at opposite ends of a diameter, across it."""
    from yade import utils
    from yade import wrapper as w
    O = fresh_scene
    radius = 1.0
    grain = O.bodies.append(utils.sphere((0, 0, 0), radius, fixed=False))
    O.bodies[grain].state.blockedDOFs = "zXY"
    O.engines = [w.ForceResetter(), w.NewtonIntegrator(damping=0.0, label="newton")]
    O.dt = 1e-3
    opening = Opening(centre=(0.0, -10.0), radius_m=9.0, removed_ids=[],
                      perimeter_ids=np.array([grain]), released_force_N=np.zeros((1, 2)),
                      released_torque_Nm=np.array([2 * radius * pure_couple_N]),
                      released_radial_moment_Nm=np.array([0.0]),
                      rock_ids=np.array([grain]), rock_xy0=np.zeros((1, 2)))
    opening.set_release(0.0)
    O.engines = O.engines + [opening.torque_engine()]
    return O, grain, opening


def test_a_free_perimeter_grain_swings_and_does_not_spin_up(fresh_scene):
    # Under a torque held at its value of excavation, 2 R F, the grain would gain
    # 2 R F phi of energy, without bound; with the arms turning, the couple's potential
    # -2 R F sin(phi) bounds its spin by sqrt(2 * 2 R F / I) and its turn by [0, pi].
    couple = 1e3
    O, grain, opening = _free_grain(fresh_scene, couple)
    inertia = O.bodies[grain].state.inertia[2]
    bound = math.sqrt(2 * 2 * 1.0 * couple / inertia)
    spins, turns = [], []
    for _ in range(60):
        O.run(200, True)
        spins.append(abs(O.bodies[grain].state.angVel[2]))
        turns.append(opening.rotation_rad[0])
    period_steps = 2 * math.pi / bound / O.dt     # well inside the run's 12,000 steps
    assert 60 * 200 > 2 * period_steps
    assert max(spins) <= 1.01 * bound
    assert max(spins) > 0.9 * bound                 # it does swing through the bottom
    assert -0.01 <= min(turns) and max(turns) <= math.pi + 0.01
    # The turn the opening follows is the grain's own (YADE's orientation; 1.2e-6 rad
    # apart after 12,000 steps of about 1.6 mrad each).
    axis, angle = O.bodies[grain].state.ori.toAxisAngle()
    assert math.remainder(opening.rotation_rad[0] - angle * np.sign(axis[2]), 2 * math.pi) \
        == pytest.approx(0.0, abs=1e-4)


def test_loads_vanish_at_full_release(fresh_scene):
    O, grain, opening = _free_grain(fresh_scene, 1e3)
    opening.set_release(1.0)
    O.run(50, True)
    assert O.bodies[grain].state.angVel.norm() < 1e-12
