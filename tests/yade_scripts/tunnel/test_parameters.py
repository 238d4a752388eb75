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


def test_the_release_pauses_at_the_bolts_or_where_an_unsupported_case_says():
    """A bolted case pauses where its bolts go in; an unsupported one at LAMBDA_INSTALL,
    or at its row's lambda_install (the reference of the bolts installed there)."""
    from yade_scripts.tunnel import study
    from yade_scripts.tunnel.parameters import LAMBDA_INSTALL
    assert TunnelCase(bolts=BoltPattern(lambda_install=0.6)).pause_lambda() == 0.6
    assert TunnelCase(bolts=None).pause_lambda() == LAMBDA_INSTALL
    assert TunnelCase(bolts=None, release_pause_lambda=0.9).pause_lambda() == 0.9
    rows = study.read_table(study.REPO / "studies" / "tunnel" / "lambda_install.table")
    pauses = {(r["support"], r["lambda_install"]):
              study.case_from_row(r).pause_lambda() for r in rows}
    assert pauses[("none", 0.9)] == 0.9 and pauses[("none", 0.0)] == 0.0
    assert pauses[("bolts", 0.9)] == 0.9
    with pytest.raises(ValueError, match="release_pause_lambda.*\\[0, 1\\]"):
        TunnelCase(bolts=None, release_pause_lambda=1.5)
    with pytest.raises(ValueError, match="release_pause_lambda.*lambda_install"):
        TunnelCase(bolts=BoltPattern(lambda_install=0.3), release_pause_lambda=0.6)


def test_a_table_may_add_the_time_step_column():
    """timestep_safety (-) is optional: a row without it has the default, and a row with
    another value is a case of its own, run at that step."""
    from yade_scripts.tunnel import study
    from yade_scripts.tunnel.parameters import StageControl
    rows = study.read_table(study.REPO / "studies" / "tunnel" / "timestep.table")
    assert {r["timestep_safety"] for r in rows} == {0.5, 0.25, 0.8}
    base = next(r for r in study.read_table(study.REPO / "studies" / "tunnel" /
                                            "support.table") if r["support"] == "bolts")
    assert base["timestep_safety"] == StageControl().timestep_safety
    half = next(r for r in rows if r["support"] == "bolts" and r["timestep_safety"] == 0.25)
    assert study.case_name(half) == study.case_name(base).replace("_s1", "_ts0.25_s1")
    assert study.case_from_row(half).control.timestep_safety == 0.25
    assert study.case_name(dict(half, timestep_safety=0.5)) == study.case_name(base)


def test_a_table_with_an_unknown_column_or_a_short_row_is_refused(tmp_path):
    from yade_scripts.tunnel import study
    header = " ".join(study.COLUMNS)
    row = "'support' 'none' 0 0.0 86.0 0.0 0.0 0.0 0.3 1 1.0 16000000000.0 12.0 0.0 'rigid'"
    bad = tmp_path / "bad.table"
    bad.write_text(f"{header} damping\n{row} 0.5\n")
    with pytest.raises(ValueError, match="columns must be"):
        study.read_table(bad)
    bad.write_text(f"{header} timestep_safety\n{row}\n")
    with pytest.raises(ValueError, match="15 values for 16 columns"):
        study.read_table(bad)


def test_the_gravity_ramp_takes_one_time_whatever_the_step():
    """At the default step the ramp is GRAVITY_RAMP_STEPS, as every stored case ran it; at
    a smaller step, more steps of it, the same simulated time (the step is the safety
    times the scene's stable limit)."""
    from yade_scripts.tunnel import ground
    assert ground.ramp_steps(0.5) == ground.GRAVITY_RAMP_STEPS
    for safety in (0.25, 0.8, 0.3):
        n = ground.ramp_steps(safety)
        assert n % ground.RAMP_INCREMENTS == 0
        assert n * safety == pytest.approx(ground.GRAVITY_RAMP_STEPS * 0.5, rel=0.01)
    with pytest.raises(ValueError, match="timestep_safety"):
        ground.ramp_steps(0.0)
