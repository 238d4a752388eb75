"""The study scripts' own computations that their results rest on: the methods study's
pre-peak stiffness and Pareto front, the stability map's energy and outcome rules, the
benchmark's bolt layouts."""
import math

import numpy as np
import pytest


@pytest.fixture(scope="module")
def methods_study(load_study):
    return load_study("studies/methods/pullout_methods.py")


@pytest.fixture(scope="module")
def stability(load_study):
    return load_study("studies/methods/stability.py")


@pytest.fixture(scope="module")
def deviation(load_study):
    return load_study("studies/lab/table1_deviation.py")


@pytest.fixture(scope="module")
def bench(load_study):
    return load_study("studies/bolts/bench_coupling.py")


def test_prepeak_stiffness_is_the_slope_below_half_the_peak(methods_study):
    # Linear at 30 kN/mm to 60 kN, then softer to the peak at 100 kN, then falling.
    d = np.linspace(0.0, 8.0, 801)
    load = np.where(d <= 2.0, 30.0 * d, 60.0 + 10.0 * (d - 2.0))
    load = np.where(d <= 6.0, load, 100.0 - 20.0 * (d - 6.0))
    assert methods_study.prepeak_stiffness_kN_per_mm(d, load) == pytest.approx(30.0, rel=1e-9)


def test_prepeak_stiffness_needs_points_on_the_rising_branch(methods_study):
    d = np.array([0.0, 1.0, 2.0])
    assert math.isnan(methods_study.prepeak_stiffness_kN_per_mm(d, np.array([0.0, 100.0, 50.0])))


def test_pareto_front_keeps_only_points_no_other_beats(methods_study):
    points = [(1.0, 10.0), (2.0, 5.0), (3.0, 7.0), (4.0, 1.0), (0.5, 20.0)]
    assert methods_study._pareto_front(points) == [(0.5, 20.0), (1.0, 10.0), (2.0, 5.0),
                                                    (4.0, 1.0)]


@pytest.mark.parametrize("n", [13, 52, 208])
def test_grid_bolts_are_distinct_inside_and_clear_of_the_tunnel(bench, n):
    axes = bench.grid_axes(n)
    assert len(set(axes)) == n
    cx, cy = bench.CENTRE
    for (x0, y), (x1, y1) in axes:
        assert y1 == y and x1 - x0 == pytest.approx(bench.BOLT_LENGTH)
        assert 0.0 < x0 and x1 < bench.WIDTH and 0.0 < y < bench.DEPTH
        nearest = min(max(cx, x0), x1)
        assert math.hypot(nearest - cx, y - cy) > bench.TUNNEL_RADIUS + 2.0


def test_grid_refuses_more_bolts_than_it_holds(bench):
    with pytest.raises(ValueError, match="bolts"):
        bench.grid_axes(10_000)


def _leapfrog_energies(stability, omega_dt, steps=4000):
    """A unit mass on a unit spring, leapfrog as YADE steps it, its energy paired as the
    stability probe pairs it, and the plain 0.5 m v^2 at half steps beside it."""
    dt = omega_dt  # omega = 1
    x, v_half = 1.0, 0.0
    paired, plain = [], []
    for _ in range(steps):
        v_next = v_half - dt * x
        one = [(1.0, 1.0, 1.0, 0.0, 0.0, 0.0)]
        paired.append(stability.paired_kinetic_energy_J(
            one, [(v_half, 0, 0, 0, 0, 0)], [(v_next, 0, 0, 0, 0, 0)]) + 0.5 * x * x)
        plain.append(0.5 * v_next * v_next + 0.5 * x * x)
        x, v_half = x + dt * v_next, v_next
    return paired, plain


def test_paired_energy_is_conserved_below_the_critical_step_and_not_above(stability):
    paired, plain = _leapfrog_energies(stability, 1.9)   # omega dt = 1.9 < 2
    assert stability.energy_swing(paired) < 1e-9
    assert stability.energy_drift(paired) < 1e-9
    assert stability.energy_swing(plain) > 0.5           # what the pairing avoids
    paired, _ = _leapfrog_energies(stability, 2.02, steps=500)  # just above the limit
    assert stability.energy_drift(paired) > 1e6


def test_a_swing_with_the_phase_is_not_a_drift(stability):
    t = np.linspace(0.0, 5.5 * 2 * np.pi, 600)
    swing = 1.0 - 0.011 * np.sin(t) ** 2         # the bonded element's 1.1% read swing
    assert stability.energy_swing(swing) > 0.01
    assert stability.energy_drift(swing) < 0.002
    assert stability.energy_drift(1.0 + 0.02 * t / t[-1]) == pytest.approx(0.02, rel=1e-6)


def test_energy_drift_of_a_non_finite_run_is_infinite(stability):
    assert stability.energy_drift([1.0, float("nan")]) == math.inf


def test_sliding_outcome_tells_plateau_rise_and_fall(stability):
    u = np.linspace(0.0, 5.0, 501)
    peak = np.where(u < 0.5, 200.0 * u, 100.0)
    assert stability.sliding_outcome(u, peak)["outcome"] == "plateau"
    assert stability.sliding_outcome(u, np.where(u < 3.0, peak, 100.0 + 30.0 * (u - 3.0)))[
        "outcome"] == "rise"
    assert stability.sliding_outcome(u, np.where(u < 3.0, peak, 100.0 - 30.0 * (u - 3.0)))[
        "outcome"] == "fall"
    assert stability.sliding_outcome(u[u < 3.5], peak[u < 3.5])["outcome"] == "not reached"


def test_sliding_outcome_flags_a_climb_after_the_fall(stability):
    # The strengthened zone's shape: a peak, a fall to near nothing, a climb to 0.4 of the
    # peak at 2.5-3 d, and a fall again; the 2-3 d and 4-5 d means alone call it a fall.
    u = np.linspace(0.0, 5.0, 1001)
    load = np.interp(u, [0.0, 0.2, 1.0, 2.0, 2.5, 3.0, 3.5, 5.0],
                     [0.0, 500.0, 20.0, 20.0, 200.0, 200.0, 10.0, 10.0])
    out = stability.sliding_outcome(u, load)
    assert out["outcome"] == "second rise, then fall"
    assert 0.3 < out["second_rise_over_peak"] < 0.4
    # The zone's record: the largest load is a spike inside the climb, not the first peak.
    spiked = load.copy()
    spiked[np.argmin(np.abs(u - 3.2))] = 600.0
    assert stability.sliding_outcome(u, spiked)["outcome"] == "second rise, then fall"
    # A load that only falls has no climb, whatever its noise below a tenth of the peak.
    falling = np.interp(u, [0.0, 0.2, 5.0], [0.0, 500.0, 0.0]) + 20.0 * np.sin(40.0 * u)
    assert stability.second_rise_over_peak(u, falling) < 0.1


def test_timestep_row_gives_the_largest_stable_factor_below_the_first_unstable(stability):
    def run(f, stable):
        return {"probe": "timestep", "method": "pim", "value": f, "stable": stable,
                "energy_drift": 1e-4 if stable else 10.0, "periods": 3.0, "steps": 60000,
                "dt_crit_s": 1e-6, "limits_s": {"combined": 1e-6}}
    runs = [run(0.5, True), run(1.0, True), run(1.5, False), run(1.25, True),
            run(1.375, False)]
    (row,) = stability.rows_of(runs)
    assert row["value"] == 1.25
    assert row["outcome"] == "stable to 1.25, unstable at 1.375"


def test_every_changed_table1_field_is_a_deviation_row(deviation):
    import dataclasses
    from yade_scripts.bolts.body import BoltBodyParameters
    from yade_scripts.bolts.interface import InterfaceParameters
    from yade_scripts.lab.pullout import PullOutTest
    itf, body = InterfaceParameters.paper_lab("pullout"), BoltBodyParameters.paper_lab("pullout")
    case = PullOutTest(interface=dataclasses.replace(itf, cohesion_Pa=1e5), body=body,
                       bolt_density_scale=4.0)
    rows = deviation.deviations(case, itf, body)
    assert rows == [("interface.cohesion_Pa", "Pa", 1e5, 0.0), ("bolt_density_scale", "-", 4.0, 1.0)]
    assert deviation.deviations(PullOutTest(interface=itf, body=body), itf, body) == []


@pytest.fixture(scope="module")
def scene_size(load_study):
    return load_study("studies/methods/scene_size.py")


def _scene_runs(peaks):
    import pandas as pd
    rows = []
    for domain, values in peaks.items():
        for seed, (peak, particles) in enumerate(values, start=1):
            rows.append({"domain": domain, "width_m": 0.8, "height_m": 0.5, "seed": seed,
                         "particles": particles, "peak_kN_per_m": peak,
                         "disp_at_peak_mm": peak / 34.5,
                         "prepeak_stiffness_kN_per_m_per_mm": 30.0, "failure_mode": "bond",
                         "wall_s": particles / 50.0})
    return pd.DataFrame(rows)


def test_scene_size_holds_within_3_percent_of_the_full_mean(scene_size):
    # w600's mean is 2% below the full block's, h350's 5% below: only w600 holds, and it is
    # the smallest that does although h350 has fewer particles.
    runs = _scene_runs({"full": [(137.0, 5600), (139.0, 5610), (138.0, 5620)],
                        "w600": [(134.0, 4200), (136.0, 4210), (135.72, 4190)],
                        "h350": [(131.1, 3900), (131.1, 3910), (131.1, 3890)]})
    s = scene_size.domain_summary(runs).set_index("domain")
    assert s.loc["w600", "peak_change"] == pytest.approx(-0.0199, abs=2e-4)
    assert s.loc["w600", "holds"] and not s.loc["h350", "holds"]
    assert s.loc["full", "peak_kN_per_m_se"] == pytest.approx(1.0 / math.sqrt(3))
    assert s.loc["w600", "particles_over_full"] == pytest.approx(4200 / 5610)
    assert scene_size.smallest_that_holds(s.reset_index()).domain == "w600"


def test_scene_size_needs_the_full_block_and_a_known_domain(scene_size):
    with pytest.raises(ValueError, match="full block"):
        scene_size.domain_summary(_scene_runs({"w600": [(134.0, 4200)]}))
    with pytest.raises(ValueError, match="domain must be one of"):
        scene_size.domain_case("w100", 1)
    with pytest.raises(ValueError, match="seed"):
        scene_size.domain_case("full", 0)


@pytest.fixture(scope="module")
def table1_shear(load_study):
    return load_study("studies/lab/table1_shear.py")


def test_table1_shear_reads_the_curve_at_a_displacement_and_its_work(table1_shear):
    d = np.array([0.0, 10.0, 20.0])
    p = np.array([0.0, 40.0, 20.0])
    assert table1_shear.load_at(d, p, 15.0) == pytest.approx(30.0)
    assert math.isnan(table1_shear.load_at(d, p, 25.0))
    # trapezoids: 0.5 * 40 kN/m * 10 mm + 0.5 * (40 + 20) kN/m * 10 mm = 500 J/m
    assert table1_shear.work_J_per_m(d, p) == pytest.approx(500.0)
    with pytest.raises(ValueError, match="case must be one of"):
        table1_shear.shear_case("table2")


@pytest.fixture(scope="module")
def lab_ablation(load_study):
    return load_study("studies/lab/correction_ablation.py")


def test_lab_ablation_counts_a_change_beyond_the_time_step_noise_only(lab_ablation):
    import pandas as pd
    rows = pd.DataFrame([
        ("shear", "none", 40.0, 15.0), ("shear", "timestep_0.9", 40.2, 15.0),
        # 0.75% on the peak: below twice the noise (2 x 0.5%): not measurable
        ("shear", "surplus_force_recapture", 40.3, 15.0),
        # 2% on the displacement: measurable
        ("shear", "area_equalization", 40.0, 15.3),
        ("pullout", "none", 138.0, 4.0)],
        columns=["test", "corrections_off", "peak_kN_per_m", "disp_at_peak_mm"])
    t = lab_ablation.changes(rows).set_index(["test", "corrections_off"])
    assert t.loc[("shear", "surplus_force_recapture"), "peak_change"] == \
        pytest.approx(0.0075)
    assert not t.loc[("shear", "surplus_force_recapture"), "measurable"]
    assert t.loc[("shear", "area_equalization"), "measurable"]
    assert not t.loc[("shear", "none"), "measurable"]
    assert not t.loc[("shear", "timestep_0.9"), "measurable"]
    # no noise run: nothing is called measurable
    assert not t.loc[("pullout", "none"), "measurable"]
    with pytest.raises(ValueError, match="correction off must be one of"):
        lab_ablation.variant_case("shear", "no_such_correction")


@pytest.fixture(scope="module")
def lab_sensitivity(load_study):
    return load_study("studies/lab/lab_sensitivity.py")


def test_lab_sensitivity_rerun_flag_is_not_read_as_a_test(lab_sensitivity):
    # `run shear --rerun` once passed "--rerun" to base_case as a test name.
    assert lab_sensitivity.run_arguments(["shear", "--rerun"]) == (["shear"], True)
    assert lab_sensitivity.run_arguments(["--rerun"]) == (["pullout", "shear"], True)
    assert lab_sensitivity.run_arguments([]) == (["pullout", "shear"], False)


@pytest.mark.parametrize("argv", [["tension"], ["shear", "--redo"]])
def test_lab_sensitivity_unknown_test_or_option_stops_before_any_run(lab_sensitivity, argv):
    with pytest.raises(SystemExit, match="unknown"):
        lab_sensitivity.run_arguments(argv)


@pytest.fixture(scope="module")
def trend_report(load_study):
    return load_study("studies/tunnel/trend_report.py")


@pytest.mark.parametrize("case, roles", [
    (("bolt_mass", 1, "rigid", "built", 1.01), (True, True)),
    (("bolt_mass", 1, "rigid", "built", 1.0), (True, True)),
    # x1/4 and x4 reach the crown: the mass scaling's range, never the floor
    (("bolt_mass", 1, "rigid", "built", 4.0), (True, False)),
    (("bolt_mass", 1, "rigid", "built", 0.25), (True, False)),
    (("bolt_mass", 1, "rigid", "reloaded", 0.99), (False, False)),
    (("bolt_mass", 2, "rigid", "built", 0.99), (False, False)),
    (("bolt_mass", 1, "bonded", "built", 0.99), (False, False)),
    (("length", 1, "rigid", "built", 1.0), (False, False)),
])
def test_trend_noise_floor_is_the_one_percent_mass_runs_of_seed_1(trend_report, case, roles):
    assert trend_report.noise_roles(*case) == roles
