"""The perimeter loads of the excavation (yade_scripts/tunnel/excavation.py): a perimeter
grain that comes loose loses its loads for good, so the removed contacts' torque cannot
spin it up; a grain still pressed by the rock keeps them, scaled by (1 - lambda)."""
import numpy as np
import pytest

from yade_scripts.tunnel.excavation import LOOSE_CHECK_EVERY_STEPS, Opening

RADIUS = 1.0
TORQUE = 2e3      # N m, the removed contacts' moment about the grain's centre
FORCE = (3e3, -1e3)


def _scene(fresh_scene, pressed: bool):
    """A perimeter grain (free to turn about z, held in place; no gravity, no damping) with
    the loads of the removed contacts; pressed: overlapping a fixed neighbour (a frictional
    contact that stays), else touching nothing."""
    from yade import utils
    from yade import wrapper as w
    O = fresh_scene
    O.materials.append(w.FrictMat(young=1e9, poisson=0.3, frictionAngle=0.5, density=2600))
    grain = O.bodies.append(utils.sphere((0, 0, 0), RADIUS))
    O.bodies[grain].state.blockedDOFs = "xyzXY"
    if pressed:
        O.bodies.append(utils.sphere((0, -1.99 * RADIUS, 0), RADIUS, fixed=True))
    O.engines = [w.ForceResetter(), w.InsertionSortCollider([w.Bo1_Sphere_Aabb()]),
                 w.InteractionLoop([w.Ig2_Sphere_Sphere_ScGeom()], [w.Ip2_FrictMat_FrictMat_FrictPhys()],
                                   [w.Law2_ScGeom_FrictPhys_CundallStrack()]),
                 w.NewtonIntegrator(damping=0.0)]
    O.dt = 1e-4
    opening = Opening(centre=(0.0, 10.0), radius_m=9.0, removed_ids=[],
                      perimeter_ids=np.array([grain]), released_force_N=np.array([FORCE]),
                      released_torque_Nm=np.array([TORQUE]), rock_ids=np.array([grain]),
                      rock_xy0=np.zeros((1, 2)))
    opening.set_release(0.4)
    O.engines = O.engines + [opening.loose_grain_engine()]
    return O, grain, opening


def test_a_loose_grain_loses_its_loads_and_does_not_spin_up(fresh_scene):
    O, grain, opening = _scene(fresh_scene, pressed=False)
    inertia = O.bodies[grain].state.inertia[2]
    O.run(20 * LOOSE_CHECK_EVERY_STEPS, True)
    # Held at 0.6 of its value, the torque would have spun it to 0.6 T t / I by now.
    held = 0.6 * TORQUE * O.iter * O.dt / inertia
    spin = abs(O.bodies[grain].state.angVel[2])
    assert spin <= 0.6 * TORQUE * (LOOSE_CHECK_EVERY_STEPS + 2) * O.dt / inertia
    assert spin < 0.06 * held
    assert list(opening.loaded) == [False]
    assert opening.loosened[0][:2] == (grain, pytest.approx(0.4))
    opening.set_release(0.5)     # released for good: no load comes back
    assert O.forces.permT(grain).norm() == 0.0 and O.forces.permF(grain).norm() == 0.0


def test_a_pressed_grain_keeps_its_loads(fresh_scene):
    O, grain, opening = _scene(fresh_scene, pressed=True)
    O.run(5 * LOOSE_CHECK_EVERY_STEPS, True)
    assert list(opening.loaded) == [True] and opening.loosened == []
    assert O.forces.permT(grain)[2] == pytest.approx(0.6 * TORQUE)
    assert O.forces.permF(grain)[0] == pytest.approx(0.6 * FORCE[0])
    opening.set_release(1.0)
    assert O.forces.permT(grain).norm() == 0.0


def test_a_full_release_ends_at_lambda_one_exactly(fresh_scene):
    # From 0.3 in 53 steps, 0.3 + 0.7 * 53 / 53 is 1 - 1e-16 in floating point: the ramp
    # used to stop there and leave that share of the loads on the perimeter.
    from yade_scripts.tunnel.excavation import release
    assert 0.3 + (1.0 - 0.3) * 53 / 53 != 1.0
    O, grain, opening = _scene(fresh_scene, pressed=True)
    opening.set_release(0.3)
    release(opening, 1.0, time_per_unit_s=53 * O.dt / 0.7, record_every=10)
    assert opening.lam == 1.0
    assert O.forces.permT(grain).norm() == 0.0 and O.forces.permF(grain).norm() == 0.0
