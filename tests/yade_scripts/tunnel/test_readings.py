"""Readings of a stored case (tunnel.readings): the release curve is read at lambda itself,
linear between its records whatever their grid, never past its end, and a bolted case is
paired only with the unsupported case of the same ground and release."""
import math

import pytest

from yade_scripts.tunnel import readings, study

CURVE = [{"lambda": lam, "crown_inward_m": 0.1 + lam, "mean_inward_m": lam / 2.0, "iter": i}
         for i, lam in enumerate((0.0, 0.29999999999, 0.35, 0.6, 0.9, 1.0))]
CASE = {"name": "synthetic", "release_curve": CURVE, "summary": {"n_bolts": 7}}


def test_release_at_is_linear_between_the_records_around_lambda():
    # 0.29999999999 is 0.3 on the curve's own grid (recorded lambdas carry round-off).
    assert readings.release_at(CASE, 0.3)["iter"] == 1
    at = readings.release_at(CASE, 0.31)            # a fifth of the way from 0.3 to 0.35
    assert at["iter"] == pytest.approx(1.2)
    assert at["crown_inward_m"] == pytest.approx(0.41)
    assert at["mean_inward_m"] == pytest.approx(0.155)
    assert at["lambda"] == 0.31
    assert readings.release_at(CASE, 1.0)["crown_inward_m"] == pytest.approx(1.1)


def test_release_at_reads_two_grids_alike():
    # The same curve recorded on two grids (another time step) reads the same in between.
    fine = dict(CASE, release_curve=[{"lambda": x / 50, "crown_inward_m": 2.0 * x / 50,
                                      "mean_inward_m": 0.0, "iter": x} for x in range(51)])
    coarse = dict(CASE, release_curve=fine["release_curve"][::7] + fine["release_curve"][-1:])
    for lam in (0.6, 0.9, 0.95):
        assert (readings.release_at(fine, lam)["crown_inward_m"]
                == pytest.approx(readings.release_at(coarse, lam)["crown_inward_m"]))


def test_release_at_refuses_a_lambda_the_case_did_not_reach_or_outside_0_1():
    short = dict(CASE, release_curve=CURVE[:4])
    with pytest.raises(ValueError, match="ends at lambda 0.600"):
        readings.release_at(short, 0.9)
    with pytest.raises(ValueError, match=r"lambda must be in \[0, 1\]"):
        readings.release_at(CASE, 1.2)


def test_bolt_model_of_old_unsupported_and_rigid_cases():
    assert readings.bolt_model(CASE) == "bonded"        # before 6c787c9: no record
    assert readings.bolt_model({"summary": {"n_bolts": 7, "bolt_model": "rigid"}}) == "rigid"
    assert readings.bolt_model({"summary": {"n_bolts": 0}}) == ""


def test_reference_key_pairs_the_same_ground_and_release_only():
    rows = study.read_table(study.REPO / "studies" / "tunnel" / "support.table")
    bolted = next(r for r in rows if r["support"] == "bolts" and r["seed"] == 2)
    none = next(r for r in rows if r["support"] == "none" and r["seed"] == 2)
    assert readings.reference_key(bolted) == readings.reference_key(none)
    for change in ({"seed": 3}, {"overburden_m": 100.0}, {"release_time_s": 48.0},
                   {"mean_diameter_m": 1.0}, {"lambda_install": 0.9}):
        assert readings.reference_key({**bolted, **change}) != readings.reference_key(none)


def test_reference_key_of_an_unsupported_row_is_where_it_pauses():
    # An unsupported row pauses at its own lambda_install (TunnelCase.pause_lambda), so a
    # row "at 0.9" is the reference of the bolts installed at 0.9 and of no other.
    rows = study.read_table(study.REPO / "studies" / "tunnel" / "support.table")
    none = next(r for r in rows if r["support"] == "none" and r["seed"] == 1)
    bolted = next(r for r in rows if r["support"] == "bolts" and r["seed"] == 1)
    said_09 = dict(none, lambda_install=0.9)
    assert readings.reference_key(said_09) != readings.reference_key(none)
    assert readings.reference_key(said_09) == readings.reference_key(dict(bolted, lambda_install=0.9))
    assert readings.reference_key(dict(none, timestep_safety=0.25)) != \
        readings.reference_key(none)


def test_release_against_a_reference_and_without_one():
    ref = dict(CASE, release_curve=[dict(r, crown_inward_m=2.0 * r["crown_inward_m"])
                                    for r in CURVE])
    got = readings.release_against(CASE, ref, (0.6, 1.0))
    assert got["crown_inward_at_0.6_m"] == pytest.approx(0.7)
    assert got["crown_inward_change_at_0.6"] == pytest.approx(-0.5)
    assert got["mean_inward_change_at_1"] == pytest.approx(0.0)
    assert math.isnan(readings.release_against(CASE, None, (0.6,))["crown_inward_change_at_0.6"])
