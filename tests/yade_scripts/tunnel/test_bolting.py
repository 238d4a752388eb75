"""The rigid bolt's own rules (yade_scripts/tunnel/bolting.py), on a bar of four balls:
its axial force by statics, the guard on its time step, and the bodies whose balance is
the bolts'. The whole model in a tunnel: test_tunnel.py."""
from types import SimpleNamespace

import numpy as np
import pytest

from yade_scripts.bolts.body import BoltBodyParameters
from yade_scripts.tunnel import bolting

RADIUS_M = 0.15
N_BALLS = 4


@pytest.fixture
def bar():
    """Four balls along +x from (0, 0), made one clump as ``bolting`` makes them, with a
    stand-in interface whose stiffest node load is 1e8 N/m."""
    from yade import O, utils
    O.reset()
    ids = [O.bodies.append(utils.sphere((RADIUS_M * (1 + 2 * k), 0.0, 0.0), RADIUS_M))
           for k in range(N_BALLS)]
    cid = O.bodies.clump(ids)
    for i in ids:
        O.bodies[i].state.blockedDOFs = "xyzXYZ"
    bolt = bolting.Bolt(ball_ids=ids, radius_m=RADIUS_M, start_m=(0.0, 0.0),
                        end_m=(2 * RADIUS_M * N_BALLS, 0.0),
                        body=BoltBodyParameters.paper_tunnel())
    node_stiffness = 1e8
    pim = SimpleNamespace(
        last_forces=None,
        system=SimpleNamespace(max_contact_stiffness_on_node=lambda *a: node_stiffness))
    system = bolting.BoltSystem(pim=pim, bolts=[bolt], angles_deg=[0.0], density_scale=1.0,
                                lambda_install=0.3, ball_xy0=[], rock_xy0={},
                                clump_ids=[cid])
    yield SimpleNamespace(system=system, pim=pim, bolt=bolt, cid=cid, ids=ids,
                          stiffness=N_BALLS * node_stiffness)
    O.reset()


def test_rigid_axial_force_is_the_statics_of_the_bar(bar):
    """Pulled towards the wall at its first ball (-x, 3 kN) and held by the rock at the
    others (+1 kN each): the bar is in tension, 3 kN behind the first ball, falling by
    1 kN a ball; a bar pushed the other way is in compression."""
    f = np.zeros((N_BALLS, 3))
    f[0, 0] = -3e3
    f[1:, 0] = 1e3
    bar.pim.last_forces = (None, None, None, np.array(bar.ids), f)
    s, tension = bolting.axial_forces(bar.system, 0)
    assert s == pytest.approx([2 * RADIUS_M * k for k in range(1, N_BALLS)])
    assert tension == pytest.approx([3e3, 2e3, 1e3])
    bar.pim.last_forces = (None, None, None, np.array(bar.ids), -f)
    assert bolting.axial_forces(bar.system, 0)[1] == pytest.approx([-3e3, -2e3, -1e3])
    assert bolting.broken_bonds(bar.system, 0) == 0


def test_rigid_bolt_timestep_guard(bar):
    """The clump's limit is sqrt(M / K): a step just below passes, just above is refused
    with the limit named."""
    from yade import O
    mass = O.bodies[bar.cid].state.mass
    limit = np.sqrt(mass / bar.stiffness)
    bolting.check_rigid_timestep(0.999 * limit, bar.pim, [bar.bolt], [bar.cid], bar.ids)
    with pytest.raises(ValueError, match="rigid bolt 0.*stability limit"):
        bolting.check_rigid_timestep(1.001 * limit, bar.pim, [bar.bolt], [bar.cid], bar.ids)


def test_the_clump_moves_the_bolt_and_carries_its_balls_forces(bar):
    """The balance that settling reads is the clump's: a force on a (blocked) ball moves
    the clump, and the clump's force is the sum of its balls'."""
    from yade import O
    from yade import wrapper as w
    assert list(bar.system.moving_ids) == [bar.cid]
    assert bar.system.bolt_mass_kg(0) == pytest.approx(O.bodies[bar.cid].state.mass)
    O.bodies[bar.cid].state.blockedDOFs = "zXY"
    push = f"O.forces.addF({bar.ids[0]}, (0, 2.0, 0)); O.forces.addF({bar.ids[3]}, (0, 3.0, 0))"
    O.engines = [w.ForceResetter(), w.PyRunner(command=push, iterPeriod=1),
                 w.NewtonIntegrator(damping=0.0, gravity=(0, 0, 0))]
    O.dt = 1e-3
    O.run(10, True)
    v0 = O.bodies[bar.cid].state.vel[1]
    O.run(100, True)
    assert O.forces.f(bar.cid)[1] == pytest.approx(5.0)
    mass = O.bodies[bar.cid].state.mass
    gained = O.bodies[bar.cid].state.vel[1] - v0
    assert gained == pytest.approx(5.0 / mass * 100 * O.dt, rel=1e-9)
