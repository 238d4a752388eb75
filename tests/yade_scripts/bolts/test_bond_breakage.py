"""Bolt bonds that break as PFC's parallel bonds do, against beam theory: a cantilever of
bolt balls loaded at its tip breaks at its root when M R / I reaches the strength."""
import pytest

from yade_scripts.bolts.body import BoltBodyParameters, bolt_bond_states, lay_bolt_balls
from yade_scripts.bolts.bond_breakage import (ParallelBondBreakage, cantilever_breaking_load_N,
                                              unbreakable_by_force)


def test_cantilever_breaks_at_its_root_at_the_beam_theory_load(fresh_scene):
    from yade import O, utils
    from yade_scripts.common import scene
    from yade_scripts.common.guards import stable_timestep_s
    t, d = 0.1, 0.1
    body = BoltBodyParameters(particle_normal_stiffness_N_per_m=1e8,
                              particle_shear_stiffness_N_per_m=5e7,
                              bond_normal_stiffness_N_per_m3=5e10,
                              bond_shear_stiffness_N_per_m3=2e10,
                              bond_normal_strength_Pa=2e6, bond_shear_strength_Pa=1e9)
    laid, sigma_c, tau_c = unbreakable_by_force(body)
    # A rock particle out of the bolt's reach: lay_bolt_balls wants rock to lie over.
    rock = utils.sphere((0.5, 0.5, 0.0), 0.6)
    rock.state.blockedDOFs = "xyzXYZ"
    O.bodies.append(rock)
    O.engines = scene.planar_engines(damping=0.5)   # bonds need the dispatchers
    bolt = lay_bolt_balls((0.0, 0.0), (1.0, 0.0), d, laid, t)
    root, tip = bolt.ball_ids[0], bolt.ball_ids[-1]
    O.bodies[root].state.blockedDOFs = "xyzXYZ"
    watch = ParallelBondBreakage([bolt], sigma_c, tau_c, t)
    O.engines = scene.planar_engines(damping=0.5, after_interactions=[watch.engine()])
    O.dt = stable_timestep_s(None, 0.3)
    pos = lambda i: O.bodies[i].state.pos
    arm = pos(tip)[0] - 0.5 * (pos(root)[0] + pos(bolt.ball_ids[1])[0])
    expected = cantilever_breaking_load_N(sigma_c, 0.5 * d, t, arm)
    from yade_scripts.common.runners import run_until
    state = {"load": 0.0}

    def ramp():   # quasi-static: 0.05% of the expected load per 40 steps
        state["load"] += expected / 2000.0
        O.forces.setPermF(tip, (0.0, state["load"], 0.0))
        return bool(watch.broken) or state["load"] > 2 * expected

    run_until(ramp, 40, max_steps=40 * 4100)
    load = state["load"]
    a, b, mode = watch.broken[0][1:4]
    assert (a, b) == (root, bolt.ball_ids[1])          # the root breaks first
    assert mode == "bending+tension"
    assert load == pytest.approx(expected, rel=0.05)
    assert sum(not ok for *_, ok in bolt_bond_states(bolt)) == 1
