"""The PIM's claim, reduced: an interface direct-shear test in YADE gives the input
stiffness and strength at two particle sizes 2.5x apart with the corrections on, and does
not with them off (the full study is `make interface-law`).

Then the boundary read-outs (the platen's force and displacement, the applied normal
stress) and the bolt direction: the bolt frame and the platen drive alone, the series
model of the block's compliance, the boundary summary of a made-up curve, the boundary
table writer, and the coarse test at 0, 30 and 60 deg."""
import importlib.util
import json
import math
from pathlib import Path

import numpy as np
import pytest

from yade_scripts.bolts.interface import Corrections, InterfaceParameters
from yade_scripts.bolts.interface_shear import (
    FAST, RESIDUAL, SLOW, SLOW_RAMP, InterfaceShearTest, block_stiffness_Pa_per_m,
    boundary_ratios, boundary_summary, interface_stiffness_in_series, run_interface_shear)
from yade_scripts.bolts.platen import BoltFrame, PlatenDrive

TOLERANCE = 0.05  # the issue's bound on macro / input
REPO = Path(__file__).resolve().parents[3]


@pytest.mark.parametrize("mean_diameter_m", [0.375, 0.15])
def test_corrections_on_give_input_stiffness_and_strength(fresh_scene, mean_diameter_m):
    result = run_interface_shear(InterfaceShearTest(mean_diameter_m=mean_diameter_m, seed=1))
    s = result["summary"]
    assert s["ks_macro_over_input"] == pytest.approx(1.0, abs=TOLERANCE)
    assert s["tau_peak_over_expected"] == pytest.approx(1.0, abs=TOLERANCE)
    # No interlocking and no lost contacts after two diameters of slip.
    assert s["tau_at_2d_over_expected"] == pytest.approx(1.0, abs=TOLERANCE)
    # The measured normal stress is the applied one over the contact area.
    assert s["sigma_n_over_applied"] * s["contact_length_over_width"] == pytest.approx(1.0,
                                                                                      abs=0.01)


def test_plain_smooth_joint_misses_the_input_at_coarse_size(fresh_scene):
    s = run_interface_shear(InterfaceShearTest(mean_diameter_m=0.375, seed=1,
                                               corrections=Corrections.none()))["summary"]
    # Areas pi min(R, r_bolt)^2 sum to a fraction of the interface: softer and weaker.
    assert s["ks_macro_over_input"] < 1.0 - TOLERANCE
    assert s["tau_peak_over_expected"] < 1.0 - TOLERANCE


# ---- the bolt frame ---------------------------------------------------------------------
def test_frame_at_zero_is_the_identity_bit_for_bit_and_exact_at_right_angles():
    rng = np.random.default_rng(3)
    pts = rng.uniform(-10.0, 10.0, (50, 2))
    assert np.array_equal(BoltFrame(0.0).to_global(pts), pts)
    assert np.array_equal(BoltFrame(0.0).to_local(pts), pts)
    assert np.array_equal(BoltFrame(90.0).axis, [0.0, 1.0])
    assert np.array_equal(BoltFrame(-90.0).normal, [1.0, 0.0])
    assert np.array_equal(BoltFrame(180.0).to_global([[1.0, 2.0]]), [[-1.0, -2.0]])


@pytest.mark.parametrize("angle", [30.0, 60.0, -135.0])
def test_frame_is_a_rotation_about_its_pivot(angle):
    f = BoltFrame(angle, pivot_m=(2.0, -1.0))
    a = math.radians(angle)
    assert f.axis == pytest.approx([math.cos(a), math.sin(a)], abs=1e-15)
    assert f.axis @ f.normal == pytest.approx(0.0, abs=1e-15)
    assert np.cross(f.axis, f.normal) == pytest.approx(1.0)   # e_n is e_s turned +90 deg
    local = np.array([[0.0, 0.0], [3.0, 0.0], [0.0, 2.0], [1.5, -4.0]])
    g = f.to_global(local)
    assert g[0] == pytest.approx([2.0, -1.0])
    assert np.linalg.norm(g[1] - g[0]) == pytest.approx(3.0)
    assert f.to_local(g) == pytest.approx(local, abs=1e-13)
    assert f.along(g[1] - g[0]) == pytest.approx(3.0)
    assert f.across(np.append(g[2] - g[0], 7.0)) == pytest.approx(2.0)  # z ignored


# ---- the platen drive -------------------------------------------------------------------
def _pressed_clump(angle_deg, damping, normal_force_N, height=0.999):
    """A clump of two spheres on a fixed sphere below it in the frame's axes (touching it
    for height < 1), the contact frictional; returns frame, drive, clump and member ids."""
    from yade import O, utils
    from yade import wrapper as w
    frame = BoltFrame(angle_deg, pivot_m=(1.0, 2.0))
    mat = O.materials.append(w.FrictMat(young=1e8, poisson=0.3, density=2000.0,
                                        frictionAngle=math.atan(0.5)))
    base = utils.sphere(tuple(frame.to_global((0.0, 0.0))) + (0.0,), 0.5, material=mat,
                        fixed=True)
    base_id = O.bodies.append(base)
    top = [utils.sphere(tuple(frame.to_global((dx, height))) + (0.0,), 0.5, material=mat)
           for dx in (0.0, 1.0)]
    members = O.bodies.append(top)
    clump = O.bodies.clump(members)
    drive = PlatenDrive(clump, frame, damping, reference_ids=[base_id])
    O.engines = [w.ForceResetter(), w.InsertionSortCollider([w.Bo1_Sphere_Aabb()]),
                 w.InteractionLoop([w.Ig2_Sphere_Sphere_ScGeom()],
                                   [w.Ip2_FrictMat_FrictMat_FrictPhys()],
                                   [w.Law2_ScGeom_FrictPhys_CundallStrack()]),
                 drive.engine(), w.NewtonIntegrator(damping=damping)]
    O.dt = 0.2 * utils.PWaveTimeStep()
    drive.ramp_normal_force(normal_force_N, normal_force_N, 1)
    return frame, drive, clump, members


def test_platen_moves_along_an_inclined_axis_without_rotating_under_its_applied_load(
        fresh_scene):
    """At 30 deg: the platen, pressed on a sphere by a normal force and driven along the
    axis, slides along e_s at the prescribed speed, never rotates, comes to rest normal to
    the axis with the block's normal force equal to the applied one, and the axial force it
    reports is the friction the contact books (its Coulomb limit, mu N); the block's force
    it sums equals what NewtonIntegrator puts on the clump body (O.forces.f(clump))."""
    from yade import O
    from yade_scripts.common.runners import python_runner
    normal = 2000.0
    frame, drive, clump, members = _pressed_clump(30.0, 0.3, normal)
    O.run(4000, True)                         # settle under the normal load
    assert drive.block_force_N[1] == pytest.approx(normal, rel=1e-3)
    speed = 0.001   # slides 0.7 mm: the contact normal turns by under 0.1%
    drive.ramp_velocity(0.0, speed, 500)
    orientation = tuple(O.bodies[clump].state.ori)
    after_newton = []
    O.engines = O.engines + [python_runner(
        lambda: after_newton.append(np.array(O.forces.f(clump, sync=True))[:2]), 1,
        "after_newton_probe")]
    start = frame.to_local(np.array(O.bodies[clump].state.pos)[:2])
    O.run(2000, True)
    assert drive.ramps_done()
    state = O.bodies[clump].state
    moved = frame.to_local(np.array(state.pos)[:2]) - start
    assert frame.along(np.array(state.vel)) == pytest.approx(speed, rel=1e-12)
    assert moved[0] == pytest.approx(speed * O.dt * (2000 - 250), rel=0.01)
    assert abs(moved[1]) < 1e-6                # stays pressed
    assert tuple(state.ori) == orientation and tuple(state.angVel) == (0.0, 0.0, 0.0)
    assert drive.normal_force_N == normal
    # Sliding at constant speed: the loading force is the contact's friction, mu N.
    assert drive.axial_force_N == pytest.approx(0.5 * normal, rel=5e-3)
    # The block's force the drive summed (members + clump) is the clump's after Newton.
    assert frame.along(after_newton[-1]) == pytest.approx(drive.block_force_N[0], rel=1e-9)
    assert frame.across(after_newton[-1]) == pytest.approx(drive.block_force_N[1], rel=1e-9)
    drive.take_means()
    O.run(200, True)
    means = drive.take_means()
    assert means["normal_force_N"] == normal
    assert means["axial_force_N"] == pytest.approx(0.5 * normal, rel=5e-3)
    assert means["axial_disp_m"] == pytest.approx(
        frame.along(np.array(state.pos)[:2] - frame.to_global((0.0, 0.0))) - 0.5
        - 99.5 * speed * O.dt, abs=0.05 * speed * O.dt)   # the mean over the 200 steps


def test_platen_normal_motion_is_newtons_under_the_applied_force(fresh_scene):
    """Free of contacts and of damping, the platen falls along -e_n at N / m exactly as
    NewtonIntegrator's leapfrog would move a free body, at any angle."""
    from yade import O
    ends = []
    for angle in (0.0, 60.0):
        O.reset()
        frame, drive, clump, _ = _pressed_clump(angle, 0.0, 0.0, height=1.01)
        state = O.bodies[clump].state
        frame_start = frame.to_local(np.array(state.pos)[:2])
        drive.ramp_normal_force(-5.0, -5.0, 1)   # pulls it away from the base sphere
        n = 300
        O.run(n, True)
        a = 5.0 / drive.mass
        expected = a * O.dt ** 2 * n * (n + 1) / 2      # leapfrog: v_k = k a dt
        moved = frame.to_local(np.array(state.pos)[:2]) - frame_start
        assert moved[1] == pytest.approx(expected, rel=1e-9)
        assert moved[0] == pytest.approx(0.0, abs=1e-12)
        ends.append(moved)
    assert ends[0] == pytest.approx(ends[1], rel=1e-9, abs=1e-15)


# ---- the series model and the summaries -----------------------------------------------
def test_interface_stiffness_in_series_and_block_from_a_half_stiffness_run():
    k_i, k_b = 9e7, 3.6e8
    k_p = 1.0 / (1.0 / k_i + 1.0 / k_b)
    k_half = 1.0 / (2.0 / k_i + 1.0 / k_b)
    assert interface_stiffness_in_series(k_p, k_b) == pytest.approx(k_i)
    assert block_stiffness_Pa_per_m("half", k_half, k_p) == pytest.approx(k_b)
    assert block_stiffness_Pa_per_m("stiff", k_b) == k_b
    assert math.isnan(interface_stiffness_in_series(k_p, 0.9 * k_p))
    with pytest.raises(ValueError):
        block_stiffness_Pa_per_m("half", k_half)


def _made_up_curve(test, k_platen, plateau, record_s=1e-3):
    """Boundary records of an elastic-perfectly plastic test: slow ramp, slow, fast, then
    the slow residual phase; a block vibration on the plateau; law columns alike."""
    period = test.loading_period_s
    expected = 0.83 * 0.5e6 + 2e5
    d = test.mean_diameter_m
    u_slow = np.linspace(0.0, 4.0 * plateau * expected / k_platen, 400)
    u_fast = np.linspace(u_slow[-1], 2.0 * d, 200)[1:]
    u_res = 2.0 * d + np.linspace(0.0, 1e-3, int(3 * period / record_s))
    u = np.concatenate([u_slow, u_fast, u_res])
    phase = np.concatenate([np.where(u_slow < 1e-3, SLOW_RAMP, SLOW),
                            np.full(len(u_fast), FAST), np.full(len(u_res), RESIDUAL)])
    tau = np.minimum(k_platen * u, plateau * expected)
    tau = tau + np.where(tau >= plateau * expected, 0.02 * expected, 0.0) * np.sin(
        np.arange(len(u)) * 2.0)                     # block vibration on the plateau
    tau[phase == FAST] *= 1.1                         # the fast phase's drag: not read
    n = len(u)
    return {"iter": np.arange(n), "time_s": np.arange(n) * record_s, "phase": phase,
            "platen_disp_m": u, "platen_normal_disp_m": np.zeros(n),
            "boundary_shear_stress_Pa": tau, "applied_normal_stress_Pa": np.full(n, 0.5e6),
            "shear_disp_m": 0.8 * u, "shear_stress_Pa": tau, "normal_stress_Pa": np.full(n, 0.5e6),
            "contacts": np.full(n, 10), "contact_length_over_width": np.ones(n)}


def test_boundary_summary_reads_a_made_up_curve():
    test = InterfaceShearTest(mean_diameter_m=0.375, seed=1)
    curve = _made_up_curve(test, k_platen=6.7e7, plateau=0.98)
    b = boundary_summary(test, curve, footprint_width_m=5.7)
    assert b["platen_stiffness_Pa_per_m"] == pytest.approx(6.7e7, rel=1e-9)
    assert b["peak_over_expected"] == pytest.approx(0.98, abs=2e-3)   # vibration averaged
    assert b["peak_unsmoothed_over_expected"] > 0.995
    assert b["after_2d_over_expected"] == pytest.approx(0.98, abs=2e-3)  # fast phase unread
    assert b["normal_stress_over_applied"] == 1.0
    assert b["footprint_over_width"] == pytest.approx(0.95)
    r = boundary_ratios(test, b, block_stiffness=4.0 * 9e7)
    assert r["ks_over_input"] == pytest.approx(
        1.0 / (1.0 / 6.7e7 - 1.0 / 3.6e8) / 9e7, rel=1e-9)
    glued = boundary_summary(test.for_block_compliance("stiff"), curve)
    assert glued["block_stiffness_Pa_per_m"] == pytest.approx(6.7e7, rel=1e-9)
    assert "block_stiffness_Pa_per_m" not in boundary_summary(
        test.for_block_compliance("half"), curve)


def test_block_compliance_runs_keep_the_packing_and_the_programme():
    test = InterfaceShearTest(mean_diameter_m=0.15, seed=2, angle_deg=30.0,
                              corrections=Corrections.none())
    stiff, half = test.for_block_compliance("stiff"), test.for_block_compliance("half")
    for b in (stiff, half):
        assert (b.mean_diameter_m, b.seed, b.angle_deg) == (0.15, 2, 30.0)
        assert b.corrections == Corrections()      # one block run for the on and off tests
        assert b.loading_period_s == test.loading_period_s
    assert stiff.law_interface().shear_stiffness_N_per_m3 == 1000 * 9e7
    assert stiff.law_interface().normal_stiffness_N_per_m3 == 2e8
    assert half.law_interface().shear_stiffness_N_per_m3 == 0.5 * 9e7
    with pytest.raises(ValueError):
        InterfaceShearTest(mean_diameter_m=0.15, seed=1, block_run="glue")


# ---- the boundary table -----------------------------------------------------------------
def _study():
    spec = importlib.util.spec_from_file_location(
        "interface_invariance", REPO / "studies" / "bolts" / "interface_invariance.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_batch_table_is_the_studys_table():
    study = _study()
    table = (REPO / "studies" / "bolts" / "interface_invariance.table").read_text()
    assert table == study.table_text()
    geometries = study.boundary_geometries()
    assert (0.375, 1, 60.0) in geometries and (0.06, 3, 0.0) in geometries
    assert (0.15, 2, 30.0) not in geometries


def test_boundary_table_writer_has_exactly_the_issues_columns(tmp_path):
    study = _study()
    raw = tmp_path / "raw"
    raw.mkdir()
    ks = 9e7
    k_i, k_b = 0.93 * ks, 3.7 * ks
    k_on = 1.0 / (1.0 / k_i + 1.0 / k_b)
    k_half = 1.0 / (2.0 / k_i + 1.0 / k_b)
    k_off = 1.0 / (1.0 / (0.2 * ks) + 1.0 / k_b)
    runs = {"on": {"platen_stiffness_Pa_per_m": k_on, "ks_platen_over_input": k_on / ks,
                   "peak_over_expected": 0.98, "after_2d_over_expected": 0.979,
                   "footprint_over_width": 0.93},
            "off": {"platen_stiffness_Pa_per_m": k_off, "ks_platen_over_input": k_off / ks,
                    "peak_over_expected": 0.74, "after_2d_over_expected": 0.74},
            "half": {"platen_stiffness_Pa_per_m": k_half},
            "stiff": {"platen_stiffness_Pa_per_m": 3.9 * ks, "block_stiffness_Pa_per_m": 3.9 * ks}}
    for angle in (0.0, 30.0):
        for run, boundary in runs.items():
            row = {"run": run, "mean_diameter_m": 0.375, "seed": 1, "angle_deg": angle,
                   "particles": 111, "boundary": boundary,
                   "law": {"ks_macro_over_input": 1.0} if run == "on" else {},
                   "steps": 100, "wall_s": 1.0}
            (raw / f"{run}_{angle:g}.json").write_text(json.dumps(
                {"row": row, "curve": {}, "provenance": {}}))
    table = study.collect_boundary(raw, tmp_path)
    header = (tmp_path / "boundary.csv").read_text().splitlines()[0]
    assert header.split(",") == study.BOUNDARY_COLUMNS == [
        "corrections", "mean_diameter_m", "seed", "angle_deg", "particles",
        "peak_over_expected", "after_2d_over_expected", "ks_over_input"]
    assert list(table.corrections) == ["on", "on", "off", "off"]
    on = table[table.corrections == "on"].iloc[0]
    assert on.ks_over_input == pytest.approx(0.93, rel=1e-9)
    assert on.block_stiffness_over_input == pytest.approx(3.7, rel=1e-9)
    assert on.ks_over_input_stiff_glue == pytest.approx(
        1.0 / (1.0 / k_on - 1.0 / (3.9 * ks)) / ks, rel=1e-9)
    assert on.law_ks_macro_over_input == 1.0
    off = table[table.corrections == "off"].iloc[0]
    assert off.ks_over_input == pytest.approx(0.2, rel=1e-9)   # the same block as "on"
    diagnostics = (tmp_path / "boundary_diagnostics.csv").read_text().splitlines()[0]
    assert diagnostics.split(",") == study.BOUNDARY_COLUMNS + study.BOUNDARY_DIAGNOSTICS
    angles = (tmp_path / "boundary_angles.csv").read_text().splitlines()
    assert len(angles) == 3 and "ks_over_input_spread" in angles[0]


# ---- the coarse test at 0, 30 and 60 deg ------------------------------------------------
@pytest.fixture(scope="module")
def coarse_by_angle():
    """The d = 0.375 m, seed 1 test (corrections on) and its half-stiffness block run at
    0, 30 and 60 deg, and the plain smooth joint at 0 deg: about 45 s."""
    from yade import O
    out = {}
    for angle in (0.0, 30.0, 60.0):
        test = InterfaceShearTest(mean_diameter_m=0.375, seed=1, angle_deg=angle)
        on = run_interface_shear(test)
        half = run_interface_shear(test.for_block_compliance("half"))
        k_b = block_stiffness_Pa_per_m("half", half["boundary"]["platen_stiffness_Pa_per_m"],
                                       on["boundary"]["platen_stiffness_Pa_per_m"])
        out[angle] = (test, on, k_b)
    off_test = InterfaceShearTest(mean_diameter_m=0.375, seed=1, corrections=Corrections.none())
    out["off"] = (off_test, run_interface_shear(off_test), out[0.0][2])
    O.reset()
    return out


def test_boundary_ratios_do_not_depend_on_the_bolt_direction(coarse_by_angle):
    ratios = {a: boundary_ratios(t, r["boundary"], k_b)
              for a, (t, r, k_b) in coarse_by_angle.items() if a != "off"}
    for name in ("peak_over_expected", "after_2d_over_expected", "ks_over_input"):
        values = [ratios[a][name] for a in (0.0, 30.0, 60.0)]
        assert max(values) / min(values) - 1.0 < 0.01, (name, values)
    # The law's own diagnostics too.
    for name in ("ks_macro_over_input", "tau_peak_over_expected", "tau_at_2d_over_expected"):
        values = [coarse_by_angle[a][1]["summary"][name] for a in (0.0, 30.0, 60.0)]
        assert max(values) / min(values) - 1.0 < 0.01, (name, values)
    # The block's stiffness from the half-stiffness run is a difference of two compliances
    # (2/k_platen - 1/k_half, each read to about 0.1%): known to a few percent, which moves
    # the interface's by a quarter of that (k_interface / k_block is about 0.25).
    blocks = [coarse_by_angle[a][2] for a in (0.0, 30.0, 60.0)]
    assert max(blocks) / min(blocks) - 1.0 < 0.04


def test_boundary_read_outs_at_coarse_size(coarse_by_angle):
    """The boundary ratios at d = 0.375 m, seed 1: strength within 3% of the input. The
    stiffness is the interface's once the block's compliance is out, but over the nominal
    W t: this packing's block touches the bolt over 93% of W (its bottom right corner sits
    higher), so the interface, whose areas sum to the length in contact, is 93% as stiff
    per nominal area; per touched length it is within 3%. Without the block correction the
    platen reads about 0.74. The plain smooth joint is visibly worse."""
    test, on, k_b = coarse_by_angle[0.0]
    b = on["boundary"]
    r = boundary_ratios(test, b, k_b)
    assert r["peak_over_expected"] == pytest.approx(1.0, abs=0.03)
    assert r["after_2d_over_expected"] == pytest.approx(1.0, abs=0.03)
    assert b["footprint_over_width"] == pytest.approx(0.93, abs=0.005)
    assert r["ks_over_input"] / b["footprint_over_width"] == pytest.approx(1.0, abs=0.03)
    assert b["ks_platen_over_input"] < 0.8 < r["ks_over_input"]
    # The boundary agrees with the law's own totals (its stress over L_c, times L_c / W).
    law = on["summary"]
    expected_law = 0.83 * 0.5e6 * law["sigma_n_over_applied"] + 2e5
    total = law["tau_at_2d_over_expected"] * expected_law * law["contact_length_over_width"]
    assert r["after_2d_over_expected"] * test.expected_peak_Pa == pytest.approx(total, rel=0.01)
    off_test, off, _ = coarse_by_angle["off"]
    r_off = boundary_ratios(off_test, off["boundary"], k_b)
    assert r_off["peak_over_expected"] < 0.9 and r_off["after_2d_over_expected"] < 0.9
    assert r_off["ks_over_input"] < 0.5


# ---- a dilation that ends, read from the boundary -----------------------------------------
def test_dilation_that_ends_lifts_the_platen_by_tan_psi_then_lets_it_down(fresh_scene):
    """Under a constant normal load the interface's dilation shows as the platen's rise: by
    tan(psi) times the slip up to the slip limit s_d, back down by 2 s_d (engines/include/
    pim/contact_law.hpp: dilation_opening). Read from the platen, not from the law."""
    psi_deg, s_d = 5.0, 0.25
    interface = InterfaceParameters(2e8, 9e7, 0.83, 2e5, dilation_angle_deg=psi_deg,
                                    dilation_slip_limit_m=s_d)
    test = InterfaceShearTest(mean_diameter_m=0.375, seed=1, interface=interface)
    c = run_interface_shear(test)["curve"]
    u, rise = c["platen_disp_m"], c["platen_normal_disp_m"]
    # Slip: the platen's travel less its elastic part at the peak (the interface and the
    # block in series), read where the boundary shear stress first reaches 95% of its peak.
    elastic = u[np.argmax(c["boundary_shear_stress_Pa"] >= 0.95 * test.expected_peak_Pa)]
    top = int(np.argmax(rise))
    tan_psi = math.tan(math.radians(psi_deg))
    assert rise[top] == pytest.approx(tan_psi * s_d, rel=0.10)
    assert u[top] - elastic == pytest.approx(s_d, rel=0.10)
    after = u - elastic >= 2.0 * s_d + 0.05
    assert after.any()
    assert np.abs(rise[after]).max() < 0.15 * tan_psi * s_d
