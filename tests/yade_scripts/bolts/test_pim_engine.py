"""The PIM engine in a YADE scene: a rock particle that reaches a bolt later is found and
bounces off the interface elastically (its normal spring stores and returns the energy)."""
import pytest

from yade_scripts.common import scene
from yade_scripts.bolts.body import BoltBodyParameters
from yade_scripts.bolts.bolted_block import GENERIC_ROCK
from yade_scripts.common.conventions import PLANAR_BLOCKED_DOFS
from yade_scripts.common.guards import stable_timestep_s
from yade_scripts.bolts.interface import InterfaceParameters
from yade_scripts.bolts.pim_engine import PimInterface, install_bolt
from yade_scripts.common.runners import run_until


def test_particle_arriving_later_is_detected_and_rebounds_elastically(fresh_scene):
    from yade import O, utils
    mat = O.materials.append(GENERIC_ROCK.cpm_mat())
    ids = []
    for x, y in ((0.5, 0.5), (9.5, 5.5), (5.0, 4.0)):   # two anchors of the extent, a mover
        b = utils.sphere((x, y, 0.0), 0.4, material=mat)
        b.groupMask = scene.ROCK_GROUP
        b.state.blockedDOFs = PLANAR_BLOCKED_DOFS
        ids.append(O.bodies.append(b))
    pim = PimInterface(InterfaceParameters.paper_tunnel(), slab_thickness_m=0.8)
    O.engines = scene.planar_engines(damping=0.0, after_interactions=[pim.engine()])
    bolt = install_bolt(pim, (1.0, 3.0), (9.0, 3.0), 0.3, BoltBodyParameters.paper_tunnel())
    for i in bolt.ball_ids:
        O.bodies[i].state.blockedDOFs = "xyzXYZ"
    mover = O.bodies[ids[2]]
    speed = 0.5
    mover.state.vel = (0.0, -speed, 0.0)
    O.dt = stable_timestep_s(pim, 0.5)
    gap = 4.0 - 0.4 - (3.0 + 0.15)       # 0.45 m to travel before touching
    seen = {"touched": False, "peak": 0.0}

    def watch():
        c = pim.contacts()
        if len(c["rock_id"]):
            seen["touched"] = True
            seen["peak"] = max(seen["peak"], float(c["normal_force_N"].max()))
        return seen["touched"] and mover.state.vel[1] > 0 and not len(c["rock_id"])

    run_until(watch, 10, max_steps=int(4 * gap / speed / O.dt))
    touched, peak = seen["touched"], seen["peak"]
    assert touched and peak > 0.0
    assert pim.searches >= 2                     # found by a later search, not at install
    assert mover.state.vel[1] == pytest.approx(speed, rel=0.02)   # elastic rebound
    assert abs(mover.state.vel[0]) < 1e-9 * speed                  # no spurious shear
