"""The bolt action probe (studies/tunnel/bolt_action_probe.py): its variants change only
what they say, its axial constraint keeps the balls' axial motion one and the momentum,
and each row is read against none at its own seed."""
import math

import numpy as np
import pytest

from yade_scripts.tunnel.presets import QUICK_BOLTS


@pytest.fixture(scope="module")
def probe(load_study):
    return load_study("studies/tunnel/bolt_action_probe.py")


def test_each_variant_changes_only_what_it_names(probe):
    v = probe.variants()
    i0 = QUICK_BOLTS.interface
    assert v["none"] is None and v["rigid"] == QUICK_BOLTS
    weak = v["rigid_transverse_weak"].interface
    assert weak.normal_stiffness_N_per_m3 == pytest.approx(i0.normal_stiffness_N_per_m3 / probe.WEAK)
    assert weak.shear_stiffness_N_per_m3 == i0.shear_stiffness_N_per_m3
    axial = v["rigid_axial_weak"].interface
    assert axial.shear_stiffness_N_per_m3 == pytest.approx(i0.shear_stiffness_N_per_m3 / probe.WEAK)
    assert axial.normal_stiffness_N_per_m3 == i0.normal_stiffness_N_per_m3
    assert v["bonded"].model == "bonded" and v["bonded"].interface == i0
    assert v["rigid_heavy"].bolt_density_factor == probe.HEAVY_FACTOR


def test_axial_constraint_makes_one_axial_motion_and_keeps_momentum(probe, fresh_scene):
    """Three free balls on a 30 deg axis, pushed apart along it and across it: after the
    projection they share one axial displacement and velocity, their axial momentum is
    what it was, and each keeps its own motion across the axis."""
    from types import SimpleNamespace

    from yade import Vector3, utils
    O = fresh_scene
    u = np.array([math.cos(math.radians(30)), math.sin(math.radians(30))])
    n = np.array([-u[1], u[0]])
    ids = [O.bodies.append(utils.sphere((0.3 * k * u[0], 0.3 * k * u[1], 0), 0.15))
           for k in range(3)]
    for k, i in enumerate(ids):
        O.bodies[i].state.mass = 10.0 * (k + 1)
    bolt = SimpleNamespace(ball_ids=ids, start_m=(0.0, 0.0), end_m=tuple(0.9 * u))
    constraint = probe.AxialConstraint([bolt])
    along, across = [0.01, -0.02, 0.05], [0.003, 0.0, -0.004]
    for i, a, c in zip(ids, along, across):
        s = O.bodies[i].state
        d = a * u + c * n
        s.pos = s.pos + Vector3(d[0], d[1], 0)
        s.vel = Vector3(*(2 * a * u + 3 * c * n), 0)
    m = np.array([O.bodies[i].state.mass for i in ids])
    momentum = float(m @ (2 * np.array(along)))            # axial, before (kg m/s)
    constraint.project()
    pos = np.array([[O.bodies[i].state.pos[0], O.bodies[i].state.pos[1]] for i in ids])
    vel = np.array([[O.bodies[i].state.vel[0], O.bodies[i].state.vel[1]] for i in ids])
    x0 = np.array([[0.3 * k * u[0], 0.3 * k * u[1]] for k in range(3)])
    axial = (pos - x0) @ u
    assert axial == pytest.approx(np.full(3, float(m @ along / m.sum())), abs=1e-12)
    assert (vel @ u) == pytest.approx(np.full(3, momentum / m.sum()), abs=1e-12)
    assert float(m @ (vel @ u)) == pytest.approx(momentum, rel=1e-12)
    assert (pos - x0) @ n == pytest.approx(across, abs=1e-12)
    assert vel @ n == pytest.approx([3 * c for c in across], abs=1e-12)


def test_rows_are_read_against_none_at_their_own_seed(probe):
    rows = [{"seed": 1, "variant": "none", **{f"{q}_at_{x:g}_m": 1.0 for q in ("crown", "mean")
                                              for x in probe.LAMBDAS}},
            {"seed": 2, "variant": "none", **{f"{q}_at_{x:g}_m": 2.0 for q in ("crown", "mean")
                                              for x in probe.LAMBDAS}},
            {"seed": 2, "variant": "rigid", **{f"{q}_at_{x:g}_m": 3.0 for q in ("crown", "mean")
                                               for x in probe.LAMBDAS}},
            {"seed": 2, "variant": "bonded", "failed": "stopped"}]
    out = probe.against_none(rows)
    assert out[2]["crown_change_at_0.6"] == pytest.approx(0.5)
    assert out[0]["mean_change_at_1"] == pytest.approx(0.0)
    assert math.isnan(out[3]["crown_change_at_0.6"])


def test_interface_work_is_force_times_velocity_and_negative_against_the_motion(probe, fresh_scene):
    """A body moving at 2 m/s along x under an interface force of -5 N (against it) and a
    bolt ball at rest under +5 N: over 10 steps of 1 ms the interface does -5 x 2 x 0.01
    = -0.1 J on the bodies and gives nothing back."""
    from types import SimpleNamespace

    from yade import Vector3, utils
    O = fresh_scene
    rock = O.bodies.append(utils.sphere((0, 0, 0), 0.5))
    ball = O.bodies.append(utils.sphere((2, 0, 0), 0.15))
    O.bodies[rock].state.vel = Vector3(2.0, 0, 0)
    O.dt = 1e-3
    pim = SimpleNamespace(last_forces=(np.array([rock]), np.array([[-5.0, 0.0, 0.0]]),
                                       np.array([0.0]), np.array([ball]),
                                       np.array([[5.0, 0.0, 0.0]])))
    work = probe.InterfaceWork(pim)
    for _ in range(10):
        work.accumulate()
    assert work.total_J == pytest.approx(-0.1, rel=1e-12)
    assert work.given_back_J == 0.0
