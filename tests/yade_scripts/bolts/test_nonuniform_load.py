"""The non-uniform normal load case (bolts/nonuniform_load.py): its load profile, cells,
bins and expected linear distribution on their own; then one reduced run (coarse size,
a two-diameter slide, about 30-45 s) against the block's equilibrium: the interface's
normal and shear resultants and its moment from the boundary loads, the applied profile
transmitted without shear, Coulomb's limit bin by bin once slipping, and contacts that
come and go at the bolt's joint. The full case is a row of studies/bolts/ablation.py."""
import math

import numpy as np
import pytest

from yade_scripts.bolts.nonuniform_load import (
    NonuniformLoadTest, cell_bounds, footprint_m, linear_profile_Pa, profile_moment_Nm,
    run_nonuniform_load, shadow_weights)

REDUCED = dict(mean_diameter_m=0.3, seed=1, slide_in_diameters=2.0)


# ---- the pieces, without a scene ---------------------------------------------------------
def test_profile_and_its_cell_integrals_are_exact():
    test = NonuniformLoadTest(mean_diameter_m=0.15)
    w = test.block_width_m
    assert test.profile_Pa([0.0, w / 2, w]) == pytest.approx([1.75e6, 1.0e6, 0.25e6])
    assert test.profile_Pa([-0.1, w + 0.1]).tolist() == [0.0, 0.0]
    rng = np.random.default_rng(2)
    x = np.sort(rng.uniform(-0.2, w + 0.2, 37))
    lo, hi = cell_bounds(rng.permutation(x))
    # Cells tile the line; their integrals sum to the whole profile's, 1 MPa x W.
    total = test.profile_integral_N_per_m(lo, hi).sum()
    assert total == pytest.approx(1.0e6 * w, rel=1e-12)
    # Over [1, 2] m the linear profile's integral is its mean there times 1 m.
    assert test.profile_integral_N_per_m(1.0, 2.0) == pytest.approx(
        1.0 * float(np.mean(test.profile_Pa([1.0, 2.0]))), rel=1e-12)


def test_shadow_weights_share_each_force_once_within_the_footprint():
    edges = np.array([0.0, 1.0, 2.0, 3.0])
    w = shadow_weights([0.5, 1.0, 2.9, 3.5, -0.5], [0.2, 0.5, 0.2, 0.2, 0.6], edges)
    assert w[0].tolist() == [1.0, 0.0, 0.0]
    assert w[1] == pytest.approx([0.5, 0.5, 0.0])
    assert w[2] == pytest.approx([0.0, 0.0, 1.0])       # clipped at the footprint's end
    assert w[3].tolist() == [0.0, 0.0, 0.0]             # wholly outside
    assert w[4] == pytest.approx([1.0, 0.0, 0.0])


def test_linear_profile_has_the_given_resultant_and_moment():
    span, t = (0.4, 6.0), 0.15
    n, m, about = 9.0e5, -1.2e5, 3.0
    x = np.linspace(*span, 200001)
    s = linear_profile_Pa(n, m, about, span, t, x)
    dx = x[1] - x[0]
    assert np.sum(s) * dx * t == pytest.approx(n, rel=1e-4)
    assert np.sum(s * (x - about)) * dx * t == pytest.approx(m, rel=1e-4)


def test_footprint_and_bins():
    x, y, r = np.array([0.3, 1.0, 5.8, 3.0]), np.array([0.16, 0.18, 0.17, 0.4]), np.full(4, 0.1)
    assert footprint_m(x, y, r, 0.1) == pytest.approx((0.2, 5.9))   # the high one is not in
    test = NonuniformLoadTest(mean_diameter_m=0.15)
    edges = test.bin_edges_m((0.2, 5.9))
    assert len(edges) == test.bins + 1 and edges[0] == 0.2 and edges[-1] == 5.9
    assert edges[test.arrival_bin()] == pytest.approx(0.5 * test.block_width_m)


def test_inputs_are_checked():
    with pytest.raises(ValueError, match="quarter"):
        NonuniformLoadTest(mean_diameter_m=0.15, slide_in_diameters=20.0)
    # Rising towards the leading end, the simple-shear offset would open the trailing end.
    with pytest.raises(ValueError, match="normal stress would reach"):
        NonuniformLoadTest(mean_diameter_m=0.15, trailing_stress_Pa=0.25e6,
                           leading_stress_Pa=1.75e6)
    NonuniformLoadTest(mean_diameter_m=0.15, trailing_stress_Pa=0.25e6,
                       leading_stress_Pa=1.75e6, shear=False)
    assert profile_moment_Nm(NonuniformLoadTest(mean_diameter_m=0.15)) == pytest.approx(
        1.5e6 * 36.0 / 12.0 * 0.15)


# ---- one reduced run ----------------------------------------------------------------------
@pytest.fixture(scope="module")
def run():
    from yade import O
    O.reset()
    test = NonuniformLoadTest(**REDUCED)
    result = run_nonuniform_load(test)
    O.reset()
    return test, result


def test_static_block_balances_the_applied_load(run):
    test, r = run
    s = r["summary"]
    # The bonds' forces on the bottom particles carry the applied resultant and moment.
    assert s["static_rock_normal_over_expected"] == pytest.approx(1.0, abs=0.01)
    assert s["static_law_normal_over_expected"] == pytest.approx(1.0, abs=0.01)
    assert abs(s["static_moment_error_over_profile_moment"]) < 0.02
    # No shear drive yet: the interface carries (almost) no shear.
    tau = np.asarray(s["profiles"]["static"]["tau_rock"])
    assert np.max(np.abs(tau)) < 0.05 * test.mean_strength_Pa


def test_static_distribution_follows_the_applied_profile(run):
    test, r = run
    s = r["summary"]
    prof = s["profiles"]["static"]
    sigma, expected = np.asarray(prof["sigma_rock"]), np.asarray(prof["sigma_expected"])
    # The load's linear variation reaches the interface (a uniform one would be 100% off).
    assert s["static_normal_gradient_over_expected_rock"] == pytest.approx(1.0, abs=0.1)
    # Bin by bin, to the resolution of 3 particles per bin at this size.
    assert s["static_normal_rms_error_rock"] < 0.2
    assert sigma[0] > 2.5 * sigma[-1] and expected[0] > 2.5 * expected[-1]
    # The law's own forces say the same as the block's bonds.
    assert np.asarray(prof["sigma_law"]) == pytest.approx(sigma, rel=0.02, abs=0.01 * 1e6)


def test_sliding_block_balances_and_reaches_coulomb(run):
    test, r = run
    s = r["summary"]
    # Horizontal and vertical balance: the drive's reaction against the bonds' forces.
    assert s["sliding_rock_shear_over_drive"] == pytest.approx(1.0, abs=0.01)
    assert s["sliding_rock_normal_over_expected"] == pytest.approx(1.0, abs=0.01)
    # Strength: mu N + c W t, N from the applied loads.
    assert s["sliding_strength_over_expected"] == pytest.approx(1.0, abs=0.03)
    assert s["peak_over_expected"] == pytest.approx(1.0, abs=0.03)
    # Bin by bin the shear is at Coulomb's limit of the local normal stress: the rock side's
    # shear against mu times its own normal stress plus c, and the law's.
    prof = s["profiles"]["sliding"]
    mu, c = test.interface.friction_coefficient, test.interface.cohesion_Pa
    local = np.asarray(prof["tau_rock"]) - (mu * np.asarray(prof["sigma_rock"]) + c)
    assert np.sqrt(np.mean(local ** 2)) < 0.05 * test.mean_strength_Pa
    assert s["sliding_local_coulomb_rms_error_law"] < 0.05
    # The normal stress still falls from the trailing to the leading end.
    assert s["sliding_normal_gradient_over_expected_rock"] == pytest.approx(1.0, abs=0.3)


def test_sliding_moment_balance_is_closed_by_where_the_law_puts_the_shear(run):
    """The block's moment balance: the interface normal forces' first moment differs from
    the boundary's by the moment of the interface shear about the plane, which the law
    (shear stiffness adjustment on) applies through the particle centres."""
    test, r = run
    s = r["summary"]
    assert s["sliding_moment_error_over_centre_lever"] == pytest.approx(1.0, abs=0.05)
    assert s["sliding_moment_error_over_profile_moment"] < -0.05


def test_contacts_come_and_go_at_the_joint(run):
    test, r = run
    s = r["summary"]
    assert s["contacts_arrived"] >= 1 and s["contacts_ended"] >= 1
    assert r["curve"]["top_disp_m"][-1] == pytest.approx(test.slide_m, rel=0.02)
    assert math.isfinite(s["sliding_arrival_bin_normal_over_expected_rock"])
