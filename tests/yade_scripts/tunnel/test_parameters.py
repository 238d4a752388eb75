"""Tunnel inputs: bad values are refused with the parameter and its unit, before any step;
the bolt pattern and the row scaling do what their docstrings say."""
import math

import pytest

from yade_scripts.tunnel.parameters import (BoltPattern, TunnelCase, TunnelGeometry,
                                            bolt_fits)


@pytest.mark.parametrize("kwargs, words", [
    (dict(lambda_install=1.2), "lambda_install.*\\[0, 1\\]"),
    (dict(lambda_install=-0.1), "lambda_install"),
    (dict(out_of_plane_spacing_m=0.0), "out_of_plane_spacing_m.*m"),
    (dict(out_of_plane_spacing_m=-1.0), "out_of_plane_spacing_m"),
    (dict(start_offset_m=-0.5), "start_offset_m.*inside the opening"),
    (dict(count=0), "count"),
    (dict(length_m=0.4), "length_m"),
    (dict(axial_stiffness_cap_N_per_m=-1.0), "axial_stiffness_cap_N_per_m.*N/m"),
    (dict(model="elastic"), "model.*rigid.*bonded"),
])
def test_bad_bolt_pattern(kwargs, words):
    with pytest.raises(ValueError, match=words):
        BoltPattern(**kwargs)


@pytest.mark.parametrize("kwargs, words", [
    (dict(overburden_m=160.0), "overburden_m.*does not fit"),
    (dict(overburden_m=-1.0), "overburden_m"),
    (dict(domain_width_m=50.0), "domain_width_m.*does not fit"),
    (dict(tunnel_diameter_m=0.0), "tunnel_diameter_m"),
])
def test_tunnel_that_does_not_fit(kwargs, words):
    with pytest.raises(ValueError, match=words):
        TunnelGeometry.paper(**kwargs)


def test_bolt_leaving_the_domain_is_refused():
    g = TunnelGeometry.paper(overburden_m=5.0)
    centre = (100.0, 192.0 - 5.0 - 10.0)
    with pytest.raises(ValueError, match="leaves the domain"):
        bolt_fits(BoltPattern(length_m=8.0), g, centre, domain_top_m=192.0)
    bolt_fits(BoltPattern(length_m=2.0), g, centre, domain_top_m=192.0)  # fits


def test_pattern_spreads_bolts_over_the_fixed_arc():
    seven = BoltPattern(count=7).angles_deg()
    assert seven[0] == -15.0 and seven[-1] == 195.0 and 90.0 in seven
    assert BoltPattern(count=13).angles_deg()[6] == pytest.approx(90.0)
    spacing = [b - a for a, b in zip(seven[:-1], seven[1:])]
    assert max(spacing) - min(spacing) < 1e-12


def test_row_spacing_scales_body_and_interface_not_friction():
    one = BoltPattern()
    two = BoltPattern(out_of_plane_spacing_m=2.0)
    assert one.row_factor == 1.0 and two.row_factor == 0.5
    assert two.scaled_interface().normal_stiffness_N_per_m3 == pytest.approx(
        0.5 * one.interface.normal_stiffness_N_per_m3)
    assert two.scaled_interface().friction_coefficient == one.interface.friction_coefficient
    assert two.scaled_body().bond_normal_strength_Pa == pytest.approx(
        0.5 * one.body.bond_normal_strength_Pa)
    assert two.scaled_body().density_kg_per_m3 == one.body.density_kg_per_m3


def test_stiffness_cap_keeps_the_stiffness_ratios():
    p = BoltPattern(axial_stiffness_cap_N_per_m=1e10)
    t = 1.9
    b = p.body_in_slab(t)
    r = 0.5 * p.bolt_diameter_m
    # The cap is per metre of slab thickness: the same bolt at any resolution.
    assert b.contact_normal_stiffness_N_per_m(r, t) == pytest.approx(1e10 * t, rel=1e-12)
    full = p.scaled_body()
    assert b.bond_shear_stiffness_N_per_m3 / b.bond_normal_stiffness_N_per_m3 == pytest.approx(
        full.bond_shear_stiffness_N_per_m3 / full.bond_normal_stiffness_N_per_m3)
    assert b.bond_normal_strength_Pa == full.bond_normal_strength_Pa   # strength kept
    uncapped = BoltPattern(axial_stiffness_cap_N_per_m=None).body_in_slab(t)
    assert uncapped == full


def test_case_name_must_be_file_safe_and_hydrostatic_stress_positive():
    with pytest.raises(ValueError, match="name"):
        TunnelCase(name="a/b")
    with pytest.raises(ValueError, match="hydrostatic_stress_Pa.*Pa"):
        TunnelCase(hydrostatic_stress_Pa=0.0)
    c = TunnelCase()
    assert c.hydrostatic_for_overburden() == pytest.approx(2600 * 9.81 * 96.0)
    assert math.isclose(c.centre_depth_m(), 96.0)


def test_a_row_names_its_bolt_model_and_builds_it():
    """The rigid model is the default and keeps the row's name; a bonded row is named by
    its model and its cap, which a rigid row does not use (studies/tunnel/*.table)."""
    from yade_scripts.tunnel import study
    row = next(r for r in study.read_table(study.REPO / "studies" / "tunnel" / "support.table")
               if r["support"] == "bolts")
    assert row["bolt_model"] == "rigid"
    assert study.case_from_row(row).bolts.model == "rigid"
    rigid_name = study.case_name(row)
    assert "rigid" not in rigid_name and "cap" not in rigid_name
    assert study.case_name(dict(row, bolt_stiffness_cap=5e10)) == rigid_name
    bonded = dict(row, bolt_model="bonded", bolt_stiffness_cap=5e10)
    assert study.case_from_row(bonded).bolts.model == "bonded"
    assert study.case_name(bonded).endswith("_bonded_cap5e10_s1")
    tables = sorted(t for t in (study.REPO / "studies" / "tunnel").glob("*.table")
                    if t.name != "grc_check.table")  # unsupported: a table of its own
    models = {r["bolt_model"] for t in tables for r in study.read_table(t)}
    assert models == {"rigid", "bonded"}
