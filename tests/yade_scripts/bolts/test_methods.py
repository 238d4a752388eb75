"""The five bolt methods behind one switch (bolts.methods): each pulls out of a reduced
block (coarse concrete, a short bolt: the pull-out suite's reduced case), and each has
the property that defines it."""
import math

import numpy as np
import pytest

from yade_scripts.bolts import methods
from yade_scripts.bolts.interface import Corrections, InterfaceParameters
from yade_scripts.bolts.methods import METHODS, BoltMethod, MethodOptions
from yade_scripts.lab.cases import PARAMETERS
from yade_scripts.lab.pullout import PullOutTest, build, run_pullout

COHESION_PA = 3.45e5
REDUCED = PullOutTest(width_m=0.40, height_m=0.30, mean_diameter_m=0.02, embedment_m=0.15,
                      plate_clear_radius_m=0.15, bolt_density_scale=12.0,
                      pull_velocity_m_per_s=0.5,
                      interface=InterfaceParameters(9.34e9, 8.6e7, 0.83, COHESION_PA, True))
ALL = list(BoltMethod)
SMOOTH = (BoltMethod.PIM, BoltMethod.PIM_PLAIN, BoltMethod.JCFPM_SMOOTH_JOINT)


def built(method, **changes):
    """The reduced pull-out scene of a method, built (bonded, time step set), not run."""
    from yade import O
    O.reset()
    return build(REDUCED.replace(method=method, **changes))


@pytest.fixture(scope="module", params=ALL, ids=[m.value for m in ALL])
def pulled(request):
    """(method, result, installed bonded cohesion N) of the reduced pull-out."""
    from yade import O
    parts = built(request.param)
    O.run(20, True)  # the PIM's contacts form at its first steps
    c = parts["pim"].contacts()
    emb = c["arc_length_m"] <= REDUCED.embedment_m
    bonded_cohesion = COHESION_PA * float(c["area_m2"][emb & c["bonded"]].sum())
    O.reset()
    result = run_pullout(REDUCED.replace(method=request.param))
    O.reset()
    return request.param, result, bonded_cohesion


def test_the_bolt_resists_the_pull_and_the_load_rises_with_the_head(pulled):
    method, r, bonded_cohesion = pulled
    u, p = r.curve["displacement_m"], r.curve["pull_N"]
    k = int(np.argmax(p))
    assert 0 < k < len(p) - 1
    # The cohesion the installed bonded contacts hold is mobilized (friction and, for the
    # rough bolts, interlock add to it).
    assert r.peak_N >= 0.7 * bonded_cohesion
    if method in SMOOTH:
        # A smooth bolt laid over the rock has no normal stress on it: friction adds
        # nothing, the brittle cohesion is the whole strength (measured: 0.83 (a), 0.94
        # (b), 0.99 (c) of it).
        assert r.peak_N <= 1.05 * bonded_cohesion
    else:
        # The rock keyed between the bolt's bumps (the balls, or the zone's rough edge)
        # carries the load beyond the bonds' cohesion (measured: 6.0 (d), 4.4 (e) times it).
        assert r.peak_N > 2.0 * bonded_cohesion
    # Rising branch: the load grows with the head's displacement up to the peak.
    u_pk = r.displacement_at_peak_m
    at = [np.max(p[(u > (f - 0.05) * u_pk) & (u <= f * u_pk)]) for f in (0.25, 0.5, 0.75)]
    assert at[0] < at[1] < at[2] < r.peak_N
    assert r.peak_N > 0 and r.displacement_at_peak_m > 0


def test_the_pull_balances_the_supports(pulled):
    method, r, _ = pulled
    # The rock's resistance on the bolt against the base's and the plate's reactions.
    assert r.balance_error < 0.05


def test_pim_default_is_unchanged_and_plain_pim_has_every_correction_off(fresh_scene):
    from yade import O
    assert PullOutTest().method is BoltMethod.PIM
    areas = {}
    for m in (BoltMethod.PIM, BoltMethod.PIM_PLAIN):
        parts = built(m)
        pim = parts["pim"]
        O.run(20, True)
        c = pim.contacts()
        emb = c["arc_length_m"] <= REDUCED.embedment_m
        areas[m] = float(c["area_m2"][emb].sum()) / parts["interface_area_m2"]
        assert pim.corrections == (Corrections() if m is BoltMethod.PIM else Corrections.none())
    # Area equalization: with the corrections the contact areas cover the interface (all
    # but the ends of the rows, where a contact owns only its shadow: corrections.hpp);
    # without, each contact has its smooth-joint area pi min(R1, R2)^2, which here (rock
    # coarser than the bolt) covers a fraction of it.
    assert areas[BoltMethod.PIM] > 0.8
    assert areas[BoltMethod.PIM_PLAIN] < 0.5 * areas[BoltMethod.PIM]


def _pulled_block_state(build):
    """Positions and forces of every body after 300 steps of the default bolted block with
    its bolt's head pulled along the bolt, the scene built by build()."""
    from yade import O
    O.reset()
    bolts = build()
    head = O.bodies[bolts[0].ball_ids[-1]].state
    head.blockedDOFs = "xyzXYZ"
    head.vel = (0.05, 0.0, 0.0)
    O.run(300, True)
    return O.dt, np.array([[*b.state.pos, *O.forces.f(b.id)] for b in O.bodies])


def test_the_default_method_builds_the_scene_the_bolted_block_built_before_methods(fresh_scene):
    # The PIM through method= against the bolted block's sequence before methods existed
    # (commit 190b72c, copied here): the same time step and, after a pull, the same
    # positions and forces to the last bit.
    from yade import O
    from yade_scripts.bolts.bolted_block import BoltedBlock, build_bolted_block
    from yade_scripts.bolts.pim_engine import PimInterface, install_bolt
    from yade_scripts.common import scene
    from yade_scripts.common.conventions import slab_thickness_m
    from yade_scripts.rock.bonding import (add_bonded_rock, bond_and_set_timestep,
                                           bonding_radius_factor)
    from yade_scripts.rock.specimen import SpecimenSpec, generate_packing
    spec = BoltedBlock()
    assert spec.method is BoltMethod.PIM

    def before():
        packing = generate_packing(SpecimenSpec(
            width_m=spec.width_m, height_m=spec.height_m, mean_diameter_m=spec.mean_diameter_m,
            size_ratio=spec.size_ratio, seed=spec.seed))
        add_bonded_rock(packing, spec.rock)
        pim = PimInterface(spec.interface, slab_thickness_m(spec.mean_diameter_m),
                           spec.corrections)
        O.engines = scene.planar_engines(
            interaction_radius_factor=bonding_radius_factor(packing), damping=spec.damping,
            after_interactions=[pim.engine()])
        bolts = [install_bolt(pim, a, b, spec.bolt_diameter_m, spec.body)
                 for a, b in spec.bolts]
        bond_and_set_timestep(pim, spec.timestep_safety)
        return bolts

    dt_before, state_before = _pulled_block_state(before)
    dt_now, state_now = _pulled_block_state(lambda: build_bolted_block(spec)[1])
    assert dt_now == dt_before
    assert np.abs(state_before[:, 3:]).max() > 0  # the pull loads the scene
    assert np.array_equal(state_now, state_before)


def test_jcfpm_pairs_bolt_and_rock_on_joint(fresh_scene):
    from yade import O
    from yade import wrapper as w
    parts = built(BoltMethod.JCFPM_SMOOTH_JOINT)
    balls = set(parts["bolt"].ball_ids)
    R = parts["bolt"].radius_m
    k_n = REDUCED.interface.normal_stiffness_N_per_m3
    bolt_rock = rock_rock_on_joint = 0
    for i in O.interactions:
        if not i.isReal:
            continue
        crossing = (i.id1 in balls) != (i.id2 in balls)
        if crossing:
            bolt_rock += 1
            r = min(O.bodies[i.id1].shape.radius, O.bodies[i.id2].shape.radius, R)
            assert isinstance(i.phys, w.JCFpmPhys) and i.phys.isOnJoint
            assert i.phys.kn == pytest.approx(k_n * math.pi * r * r, rel=1e-9)
            assert i.phys.isCohesive
        elif i.id1 not in balls:
            rock_rock_on_joint += bool(i.phys.isOnJoint)
        else:
            assert isinstance(i.phys, w.CohFrictPhys)  # the bolt's own chain
    assert bolt_rock >= 10
    assert rock_rock_on_joint == 0  # the rock across the bolt keeps its bonds
    assert all(isinstance(O.bodies[i].material, w.JCFpmMat) for i in parts["rock"])


def test_jcfpm_refuses_cohesion_it_cannot_express(fresh_scene):
    plastic = InterfaceParameters(9.34e9, 8.6e7, 0.83, COHESION_PA, False)
    with pytest.raises(ValueError, match="brittle"):
        built(BoltMethod.JCFPM_SMOOTH_JOINT, interface=plastic)


def test_bonded_element_clears_the_path_and_bonds_the_balls_to_the_rock(fresh_scene):
    from yade import O
    from yade import wrapper as w
    parts = built(BoltMethod.BONDED_ELEMENT)
    coupling, bolt = parts["pim"], parts["bolt"]
    assert coupling.removed_particles > 0
    x = parts["axis_x_m"]
    y0, y1 = bolt.start_m[1], bolt.end_m[1]
    for i in parts["rock"]:  # no rock particle overlaps the bolt
        p, r = O.bodies[i].state.pos, O.bodies[i].shape.radius
        if y0 - r < p[1] < y1 + r:
            assert abs(p[0] - x) >= bolt.radius_m + r - 1e-12
    balls = set(bolt.ball_ids)
    t, k_n = parts["slab_thickness_m"], REDUCED.interface.normal_stiffness_N_per_m3
    bonds = 0
    for i in O.interactions:
        if i.isReal and (i.id1 in balls) != (i.id2 in balls):
            assert isinstance(i.phys, w.CohFrictPhys) and not i.phys.cohesionBroken
            r = min(O.bodies[i.id1].shape.radius, O.bodies[i.id2].shape.radius)
            assert i.phys.kn == pytest.approx(k_n * 2.0 * r * t, rel=1e-9)
            assert i.phys.shearAdhesion == pytest.approx(COHESION_PA * 2.0 * r * t, rel=1e-9)
            assert i.phys.normalForce.norm() == 0.0  # made at zero force
            bonds += 1
    assert bonds >= len(bolt.ball_ids)


def test_strengthened_zone_is_rock_with_stronger_stiffer_bonds(fresh_scene):
    from yade import O
    from yade import wrapper as w
    parts = built(BoltMethod.STRENGTHENED_ZONE)
    coupling, zone = parts["pim"], set(parts["bolt"].ball_ids)
    assert all(isinstance(b.material, w.CpmMat) for b in O.bodies)  # no bolt body
    rock = set(parts["rock"])
    f = coupling.factors
    assert f["stiffness"] > 2 and f["tensile"] > 2 and f["shear"] > 2
    inner, outer, edge = [], [], 0
    for i in O.interactions:
        if not i.isReal:
            continue
        a, b = i.id1 in zone, i.id2 in zone
        if a and b:
            inner.append(i.phys)
        elif a != b:
            assert isinstance(i.phys, w.CohFrictPhys)  # the interface
            edge += 1
        elif i.id1 in rock:
            outer.append(i.phys)
    assert len(inner) >= len(zone) - 1 and edge > 0
    e_rock = np.median([p.E for p in outer])
    assert np.all([p.E == pytest.approx(f["stiffness"] * e_rock) for p in inner])
    strength = np.median([p.E * p.epsCrackOnset for p in outer])
    assert min(p.E * p.epsCrackOnset for p in inner) == pytest.approx(f["tensile"] * strength)
    assert min(p.undamagedCohesion for p in inner) > max(p.undamagedCohesion for p in outer)


def test_the_registry_documents_every_method():
    assert set(METHODS) == set(BoltMethod)
    letters = [METHODS[m].letter for m in BoltMethod]
    assert letters == ["a", "b", "c", "d", "e"]
    for m in BoltMethod:
        info = m.info
        assert info.models and info.ignores and info.rock_law
        for test, names in info.free_parameters.items():
            assert test in ("pullout", "shear") and len(names) == 2
            assert all(n in PARAMETERS for n in names)
        assert m.value in methods.describe(m)


def test_bad_method_input_is_refused_before_anything_runs():
    with pytest.raises(ValueError, match="method must be one of"):
        PullOutTest(method="rebar")
    assert PullOutTest(method="bonded_element").method is BoltMethod.BONDED_ELEMENT
    with pytest.raises(ValueError, match="included"):
        PullOutTest(method=BoltMethod.STRENGTHENED_ZONE, included=True)
    with pytest.raises(ValueError, match="zone_half_width_m"):
        MethodOptions(zone_half_width_m=-1.0)


def test_bonds_made_here_break_and_go_inside_yades_loop(fresh_scene):
    # A phys made in Python aborts the process when YADE's loop thread erases it
    # (studies/bolts/method_checks.py); _make_bond's phys is YADE's own.
    from yade import O, utils
    from yade import wrapper as w
    from yade_scripts.common import scene
    cpm = O.materials.append(w.CpmMat(young=1e9, poisson=0.3, density=2600, frictionAngle=0.5,
                                      sigmaT=1e6, epsCrackOnset=1e-4, relDuctility=10))
    cf = O.materials.append(w.CohFrictMat(young=1e9, poisson=0.3, density=2600))
    pairs = [(O.bodies.append(utils.sphere((0, 3.0 * k, 0), 1.0, material=cpm)),
              O.bodies.append(utils.sphere((2.1, 3.0 * k, 0), 1.0, material=cf)))
             for k in range(20)]
    O.engines = scene.planar_engines()
    methods._add_functors(phys=[w.Ip2_FrictMat_FrictMat_FrictPhys()],
                          laws=[w.Law2_ScGeom_FrictPhys_CundallStrack()])
    O.dt = 1e-5
    for k, (a, b) in enumerate(pairs):  # across a 0.1 m gap, at zero force
        i = methods._make_bond(a, b, 1e8, 1e7, 1.0 + k, 0.5, True)
        assert isinstance(i.phys, w.CohFrictPhys) and i.phys.normalForce.norm() == 0
        assert isinstance(O.bodies[a].material, w.CpmMat)  # its own material back
        O.bodies[a].state.blockedDOFs = O.bodies[b].state.blockedDOFs = "xyzXYZ"
        O.bodies[b].state.vel = (1.0, 0, 0)
    O.run(1, True)
    assert O.interactions.countReal() == 20  # held across the gap
    O.run(200, True)
    assert O.interactions.countReal() == 0   # broken in tension and erased
