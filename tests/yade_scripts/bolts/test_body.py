"""Bolts in a YADE scene: installation at rest, Newton's third law across the interface,
and bad input refused before any step."""
import math

import numpy as np
import pytest

from yade_scripts.bolts.body import BoltBodyParameters, bolt_bond_states
from yade_scripts.bolts.bolted_block import BoltedBlock, build_bolted_block
from yade_scripts.bolts.interface import InterfaceParameters
from yade_scripts.bolts.pim_engine import install_bolt

THREE_BOLTS = (((1.0, 4.5), (9.0, 4.8)),      # nearly horizontal
               ((1.5, 0.8), (8.0, 3.6)),      # inclined
               ((9.5, 0.5), (9.6, 4.2)))      # nearly vertical

MAX_SPEED_AT_REST_M_PER_S = 1e-9
"""A bolt laid over a bonded block at rest must leave every particle slower than this
after 1,000 steps: nothing in the installation may create a force."""


def test_bolts_installed_in_a_block_at_rest_produce_no_motion(fresh_scene):
    O = fresh_scene
    pim, bolts, rock = build_bolted_block(BoltedBlock(bolts=THREE_BOLTS))
    assert len(pim.contacts()["rock_id"]) == 0  # contacts form on the first step
    O.run(1000, True)
    contacts = pim.contacts()
    assert len(contacts["rock_id"]) > 30          # the bolts do sit over the rock...
    assert np.all(contacts["normal_force_N"] == 0.0)  # ...at zero force
    speed = max(b.state.vel.norm() for b in O.bodies)
    assert speed < MAX_SPEED_AT_REST_M_PER_S
    assert all(intact for *_, intact in bolt_bond_states(bolts[0]))


def test_interface_forces_obey_newtons_third_law_with_several_bolts(fresh_scene):
    O = fresh_scene
    # Cohesion lets the interface resist an axial pull without prior normal stress.
    bonded = InterfaceParameters(2e8, 9e7, 0.83, cohesion_Pa=1e5)
    pim, bolts, rock = build_bolted_block(BoltedBlock(bolts=THREE_BOLTS, interface=bonded))
    # Pull each bolt's head along its axis, so the interfaces load in shear and normal.
    for bolt in bolts:
        a, b = np.array(bolt.start_m), np.array(bolt.end_m)
        t = (b - a) / np.linalg.norm(b - a)
        O.forces.setPermF(bolt.ball_ids[-1], (*(2e5 * t), 0.0))
    O.run(1500, True)
    rock_ids, f_rock, t_rock, node_ids, f_node = pim.last_forces
    on_rock, on_bolts = f_rock.sum(0), f_node.sum(0)
    scale = np.abs(f_rock).sum()                    # sum of force magnitudes on the rock
    assert scale > 1e3                              # the interfaces are really loaded
    relative = np.linalg.norm(on_rock + on_bolts) / scale
    assert relative < 1e-10
    c = pim.contacts()
    assert np.any(np.abs(c["shear_force_N"]).sum(1) > 0)


def bad_install(**change):
    args = dict(start_m=(1.0, 2.0), end_m=(9.0, 2.0), diameter_m=0.3,
                body=BoltBodyParameters.paper_tunnel())
    args.update(change)
    return args


@pytest.mark.parametrize("change, message", [
    (dict(end_m=(1.0, 2.0)), "length"),                          # zero length
    (dict(diameter_m=0.0), "diameter_m.*m"),
    (dict(start_m=(50.0, 50.0), end_m=(60.0, 50.0)), "outside the rock"),
    (dict(start_m=(math.nan, 3.0)), "start_m.*m"),
    (dict(start_m=(5.0, 0.5), end_m=(5.0, 5.5)), "crosses"),     # through an existing bolt
])
def test_bad_bolt_input_raises_before_any_step(fresh_scene, change, message):
    O = fresh_scene
    pim, bolts, rock = build_bolted_block(BoltedBlock(bolts=(((1.0, 3.0), (9.0, 3.0)),)))
    start_iter = O.iter
    with pytest.raises(ValueError, match=message):
        install_bolt(pim, **bad_install(**change))
    assert O.iter == start_iter


@pytest.mark.parametrize("field, unit", [
    ("particle_normal_stiffness_N_per_m", "N/m"),
    ("bond_shear_stiffness_N_per_m3", "N/m\\^3"),
    ("bond_normal_strength_Pa", "Pa"),
    ("density_kg_per_m3", "kg/m\\^3"),
])
def test_bad_bolt_body_parameters_name_parameter_and_unit(field, unit):
    good = BoltBodyParameters.paper_tunnel().__dict__.copy()
    for bad in (0.0, -1.0, math.nan):
        good[field] = bad
        with pytest.raises(ValueError, match=f"{field}.*{unit}"):
            BoltBodyParameters(**good)


def test_bolt_body_stiffness_maps_pfc_values_onto_the_slab():
    body = BoltBodyParameters.paper_tunnel()
    r, t = 0.15, 2.0
    kn = body.contact_normal_stiffness_N_per_m(r, t)
    # half the ball stiffness (two balls in series), per metre of PFC thickness, times t,
    # plus the parallel bond over its area 2 r t.
    assert kn == pytest.approx(0.5 * 7e9 * t + 8e13 * 2 * r * t)


def test_describe_reports_what_the_paper_values_become():
    body = BoltBodyParameters.paper_tunnel()
    d = body.derived(0.15, 1.9)
    # k_n = k_n,ball / 2 * t + k_n,pb * 2 R t = 7e9 / 2 * 1.9 + 8e13 * 0.3 * 1.9
    assert d["contact_normal_stiffness_N_per_m"] == pytest.approx(0.5 * 7e9 * 1.9 + 8e13 * 0.57)
    assert d["bond_tensile_force_N"] == pytest.approx(1e9 * 0.57)
    assert d["timestep_limit_s"] == pytest.approx(
        (2800 * 4 / 3 * 3.141592653589793 * 0.15 ** 3 / d["contact_normal_stiffness_N_per_m"])
        ** 0.5)
    text = body.describe(0.15, 1.9)
    assert "N/m" in text and "time step limit" in text and f"{d['ball_mass_kg']:.4g}" in text


def test_steel_bolt_has_the_bars_axial_stiffness_strength_and_mass():
    bar, s = 0.025, 1.5
    body = BoltBodyParameters.from_steel(bar, out_of_plane_spacing_m=s)
    t = 1.0   # per metre of thickness, the PFC2D unit
    area = 3.141592653589793 * bar ** 2 / 4
    d = body.derived(0.15, t)
    assert d["axial_stiffness_EA_N"] == pytest.approx(200e9 * area / s, rel=1e-9)
    assert d["bond_tensile_force_N"] == pytest.approx(420e6 * area / s, rel=1e-9)
    # mass per metre of bolt: the bars' 7850 kg/m^3 * A / s
    assert d["ball_mass_kg"] / 0.3 == pytest.approx(7850 * area / s, rel=1e-9)
    with pytest.raises(ValueError, match="bar_diameter_m.*m"):
        BoltBodyParameters.from_steel(0.0)
