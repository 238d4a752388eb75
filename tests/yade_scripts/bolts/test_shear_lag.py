"""The shear-lag closed form of a fully grouted bolt (analysis/shear_lag.py): hand-worked
numbers, its limits and its continuity; and the progressive-slip pull-out
(bolts/shear_lag_test.py), reduced to the coarsest size, against it (the full study is
studies/bolts/shear_lag.py)."""
import math

import numpy as np
import pytest

from yade_scripts.analysis.shear_lag import GroutedBolt

# EA 8 MN, L 2 m, k_s 2e7 N/m^3, tau_max 20 kPa, t 0.2 m: beta = sqrt(2 t k_s / EA) = 1 /m.
BOLT = GroutedBolt(axial_stiffness_N=8e6, embedded_length_m=2.0,
                   shear_stiffness_N_per_m3=2e7, shear_strength_Pa=2e4, slab_thickness_m=0.2)


def test_hand_worked_numbers():
    assert BOLT.beta == pytest.approx(1.0, rel=1e-12)
    # K = EA beta tanh(beta L) = 8e6 tanh 2
    assert BOLT.head_stiffness_N_per_m == pytest.approx(7.712221e6, rel=1e-6)
    # P1 = 2 t tau tanh(beta L) / beta = 8000 tanh 2; Pmax = 2 t tau L
    assert BOLT.first_slip_load_N == pytest.approx(7712.221, rel=1e-6)
    assert BOLT.peak_load_N == pytest.approx(16000.0, rel=1e-12)
    # Elastic: N(1 m) / P = sinh(1) / sinh(2)
    assert BOLT.axial_force_N(5000.0, 1.0) == pytest.approx(5000.0 * 0.3240271, rel=1e-6)
    # At P = 12 kN: a + tanh(2 - a) = 1.5, a = 0.61877 m; u0 = tau/k_s + (P a - 4000 a^2)/EA
    a = BOLT.slipped_length_m(12000.0)
    assert a == pytest.approx(0.618775, abs=1e-5)
    assert BOLT.head_displacement_m(12000.0) == pytest.approx(1.736721e-3, rel=1e-5)
    # Slipped part: N = P - 2 t tau x
    assert BOLT.axial_force_N(12000.0, 0.5) == pytest.approx(12000.0 - 8000.0 * 0.5, rel=1e-12)
    # The whole length slipping: u0 = tau/k_s (1 + (beta L)^2 / 2) = 3 mm
    assert BOLT.head_displacement_m(BOLT.peak_load_N) == pytest.approx(3e-3, rel=1e-9)


def test_continuous_at_first_slip():
    p1 = BOLT.first_slip_load_N
    below, above = p1 * (1 - 1e-9), p1 * (1 + 1e-9)
    assert BOLT.slipped_length_m(below) == 0.0
    assert BOLT.slipped_length_m(above) < 1e-3
    assert BOLT.head_displacement_m(above) == pytest.approx(BOLT.head_displacement_m(below),
                                                            rel=1e-6)
    # At first slip the head slips tau_max / k_s, and the head's shear stress is tau_max.
    assert BOLT.head_displacement_m(p1) == pytest.approx(1e-3, rel=1e-9)
    x = np.linspace(0.0, 2.0, 41)
    assert np.allclose(BOLT.axial_force_N(above, x), BOLT.axial_force_N(below, x),
                       rtol=0, atol=1e-3)
    tau0 = -np.gradient(BOLT.axial_force_N(below, [0.0, 1e-6]), 1e-6)[0] / (2 * 0.2)
    assert tau0 == pytest.approx(2e4, rel=1e-4)


def test_peak_is_the_whole_length_at_the_strength():
    for bolt in (BOLT, GroutedBolt(1e5, 3.0, 5e6, 1e5, 0.05)):
        assert bolt.peak_load_N == pytest.approx(2 * bolt.slab_thickness_m
                                                 * bolt.shear_strength_Pa
                                                 * bolt.embedded_length_m, rel=1e-12)
        assert bolt.slipped_length_m(0.999999 * bolt.peak_load_N) > 0.9 * bolt.embedded_length_m
        assert bolt.slipped_length_m(bolt.peak_load_N) == bolt.embedded_length_m
        assert bolt.first_slip_load_N < bolt.peak_load_N


def test_small_beta_l_is_a_uniform_shear():
    # beta L = 0.01: a bar far stiffer than its interface; the rigid-bar limits.
    bolt = GroutedBolt(axial_stiffness_N=8e6 * 1e4 * 4, embedded_length_m=2.0,
                       shear_stiffness_N_per_m3=2e7, shear_strength_Pa=2e4, slab_thickness_m=0.2)
    assert bolt.beta * bolt.embedded_length_m == pytest.approx(0.01, rel=1e-9)
    # K -> 2 t k_s L (every spring slips by the head's slip), P1 -> Pmax
    assert bolt.head_stiffness_N_per_m == pytest.approx(2 * 0.2 * 2e7 * 2.0, rel=1e-4)
    assert bolt.first_slip_load_N == pytest.approx(bolt.peak_load_N, rel=1e-4)
    x = np.linspace(0.0, 2.0, 21)
    p = 0.5 * bolt.first_slip_load_N
    assert np.allclose(bolt.axial_force_N(p, x), p * (1 - x / 2.0), rtol=0, atol=1e-4 * p)


def test_equilibrium_and_monotonic_curve():
    x = np.linspace(0.0, 2.0, 2001)
    for p in (3000.0, 12000.0, 15900.0):
        n = BOLT.axial_force_N(p, x)
        assert n[0] == pytest.approx(p, rel=1e-9) and abs(n[-1]) < 1e-9 * p
        tau = -np.diff(n) / np.diff(x) / (2 * 0.2)
        assert tau.max() <= 2e4 * (1 + 1e-6)       # never above the strength
        assert np.all(np.diff(n) <= 1e-9)          # N falls from the head
    u, load = BOLT.curve(120)
    assert np.all(np.diff(u) > 0) and np.all(np.diff(load) > 0)


# ---- the DEM, reduced: the coarsest size of the study (about 10 s) --------------------------
@pytest.fixture(scope="module")
def coarse():
    from yade import O
    from yade_scripts.bolts.shear_lag_test import ShearLagTest, run_shear_lag
    O.reset()
    result = run_shear_lag(ShearLagTest(mean_diameter_m=0.2, seed=1))
    O.reset()
    return result


def test_coarse_pull_out_against_the_closed_form(coarse):
    s = coarse["summary"]
    # Measured at d = 0.2 m (L/d = 10): head stiffness 0.945, peak 0.970, N(x) RMS 2.6% of
    # the peak. The shortfall is the contact layout: a stretch of one face near the head
    # has no particle touching the bolt.
    assert s["head_stiffness_over_analytic"] == pytest.approx(1.0, abs=0.07)
    assert s["peak_over_analytic"] == pytest.approx(1.0, abs=0.05)
    assert s["axial_force_rms_error_over_peak"] < 0.05
    # ... which the DEM reproduces as laid: the stiffness of the bolt on springs k_s A at the
    # contacts, rock rigid, and the area in contact.
    assert s["head_stiffness_over_analytic"] == pytest.approx(
        s["layout_head_stiffness_over_analytic"], rel=0.01)
    assert s["peak_over_analytic"] == pytest.approx(s["interface_coverage"], rel=0.005)


def test_coarse_pull_out_measures_what_it_claims(coarse):
    s = coarse["summary"]
    assert coarse["head_ball_interface_force_N"] == 0.0   # the head ball's force is the load
    assert abs(s["reaction_minus_head_over_peak"]) < 0.005  # held rows balance the head
    assert s["block_compliance_ratio"] < 0.01
    assert s["largest_open_area_fraction"] == 0.0          # the seated interface stays closed
    assert s["contacts_arrived_or_ended"] == 0
    assert s["axial_stiffness_over_design"] == pytest.approx(1.0, rel=1e-9)
    assert s["beta_l"] == pytest.approx(2.0, rel=1e-9)
    assert math.isfinite(s["first_slip_over_analytic"])


def test_plain_smooth_joint_misses_the_closed_form_at_coarse_size(fresh_scene):
    from yade_scripts.bolts.interface import Corrections
    from yade_scripts.bolts.shear_lag_test import ShearLagTest, run_shear_lag
    s = run_shear_lag(ShearLagTest(mean_diameter_m=0.2, seed=1,
                                   corrections=Corrections.none()))["summary"]
    # Areas pi min(R, r_bolt)^2 sum to a fifth of the interface: softer and far weaker.
    assert s["peak_over_analytic"] < 0.5
    assert s["head_stiffness_over_analytic"] < 0.5
    assert s["peak_over_analytic"] == pytest.approx(s["interface_coverage"], rel=0.005)
