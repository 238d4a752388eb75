"""Calibrated material files: they load, validate, meet their targets, and a small
specimen's UCS reproduces the stored value."""
import json
import math

import numpy as np
import pytest

from yade_scripts.rock import labtests
from yade_scripts.rock.calibration import CASES, ENVELOPE_TOLERANCE

from yade_scripts.rock import materials
from yade_scripts.rock.materials import CalibratedMaterial, CpmParams, load_material
from yade_scripts.rock.specimen import SpecimenSpec, generate_packing

EXPECTED = ["concrete_pullout", "concrete_shear", "tunnel_rock"]
GOOD = dict(young_Pa=30e9, ks_over_kn=1.0, friction_angle_deg=38.7, sigma_t_Pa=3e6,
            eps_crack_onset=1e-4, rel_ductility=30, density_kg_m3=2400)


@pytest.mark.parametrize("bad, words", [
    (dict(young_Pa=-1), "young_Pa"), (dict(ks_over_kn=0), "ks_over_kn"),
    (dict(friction_angle_deg=95), "friction_angle_deg"), (dict(sigma_t_Pa=0), "sigma_t_Pa"),
    (dict(eps_crack_onset=0.5), "eps_crack_onset"), (dict(rel_ductility=0.5), "rel_ductility"),
    (dict(density_kg_m3=float("inf")), "density_kg_m3"),
])
def test_bad_cpm_parameters_raise(bad, words):
    with pytest.raises(ValueError, match=words):
        CpmParams(**dict(GOOD, **bad))


def test_round_trip_and_unknown_property(tmp_path):
    m = CalibratedMaterial("probe", CpmParams(**GOOD), 0.004, 1.66, targets={"ucs": 4e7})
    materials.save_material(m, tmp_path)
    assert load_material("probe", tmp_path) == m
    d = json.loads((tmp_path / "probe.json").read_text())
    d["targets"] = {"strength": 1.0}
    (tmp_path / "probe.json").write_text(json.dumps(d))
    with pytest.raises(ValueError, match="unknown property"):
        load_material("probe", tmp_path)
    with pytest.raises(FileNotFoundError, match="make calibrate"):
        load_material("absent", tmp_path)


@pytest.mark.parametrize("name", EXPECTED)
def test_calibrated_file_loads_and_meets_targets_within_5_percent(name):
    """Each material meets the acceptance its calibration searched for: every searched
    property within 5%, and (a material with c and phi targets) every mean biaxial peak
    within ENVELOPE_TOLERANCE of the target line. Such a material's fitted c and phi are
    reported, not targets: tunnel_rock's c is the intercept of a line fitted over
    0.5-3 MPa, which seed scatter moves by 20-30% while every point stays within 2.3%."""
    m = load_material(name)
    case = CASES[name]
    assert m.name == name and m.mean_diameter_m > 0
    for prop, target in case.search_targets().items():
        assert prop in m.achieved, f"{name}: no achieved {prop}"
        assert abs(m.achieved[prop] / target - 1) < 0.05, (name, prop, m.achieved[prop], target)
    if "cohesion" in m.targets:
        envelope = m.provenance["parameters"]["envelope_errors"]
        assert len(envelope) == len(case.confining_Pa), envelope
        assert all(abs(e) < ENVELOPE_TOLERANCE for e in envelope.values()), envelope
    else:
        for prop, target in m.targets.items():
            assert abs(m.achieved[prop] / target - 1) < 0.05, (name, prop, m.achieved[prop])
    assert all(math.isfinite(v) for v in m.achieved.values())


UCS_TOLERANCE = 0.03
"""A rerun of the stored regression test must give the stored UCS within 3%: the test is
deterministic on one thread, the margin is for YADE builds and summation order."""


def test_small_specimen_ucs_matches_stored_value(tmp_path, monkeypatch):
    """Rerun a calibration's UCS test (seed 1) from its recorded specimen and loading:
    the material whose stored test is the cheapest (particles x steps; about 40 s)."""
    monkeypatch.setenv("ROCKBOLT_CACHE", str(tmp_path))

    def cost(name):
        t = load_material(name).provenance["parameters"]["ucs_test_for_regression"]
        return t["particles"] * t["steps"]

    m = load_material(min(EXPECTED, key=cost))
    spec = SpecimenSpec(**m.provenance["parameters"]["specimen"])
    stored = m.provenance["parameters"]["ucs_test_for_regression"]
    loading = labtests.LoadingSpec(**stored["loading"])
    r = labtests.run_test(generate_packing(spec), m.cpm, loading)
    # The stored test's own values: the achieved ones are means over packing seeds.
    assert r.peak_stress_Pa == pytest.approx(stored["peak_stress_Pa"], rel=UCS_TOLERANCE)
    assert r.youngs_modulus_Pa == pytest.approx(stored["youngs_modulus_Pa"], rel=UCS_TOLERANCE)


def test_search_model_recovers_a_known_affine_response():
    """The calibration's affine model: exact on an affine response once it has enough
    evaluations, and its Newton step then lands on the targets."""
    from yade_scripts.rock import calibration as calibrate
    rng = np.random.default_rng(0)
    true_j = np.array([[1.0, 0.3, 0.0], [0.0, -0.8, 0.1], [0.2, 0.5, 1.2]])
    a = np.array([0.1, -0.2, 0.3])
    xs = [rng.normal(0, 0.2, 3) for _ in range(8)]
    ys = [a + true_j @ x for x in xs]
    a_fit, j_fit = calibrate.fit_affine_model(xs, ys, np.eye(3), ridge=1e-10)
    assert np.allclose(j_fit, true_j, atol=1e-6) and np.allclose(a_fit, a, atol=1e-6)
    target = np.array([0.0, 0.0, 0.0])
    x = calibrate._next_point(xs, ys, true_j, target)
    # Within the step limit of the best point, towards the exact solution.
    exact = np.linalg.solve(true_j, target - a)
    best = xs[int(np.argmin([np.abs(y - target).max() for y in ys]))]
    assert np.abs(x - best).max() <= calibrate.MAX_LOG_STEP + 1e-12
    assert np.linalg.norm(x - exact) < np.linalg.norm(best - exact)


def test_knobs_act_on_the_parameters_they_name():
    from yade_scripts.rock import calibration as calibrate
    p = CpmParams(**GOOD)
    e = calibrate.KNOBS["youngs_modulus"](p, 2.0)
    # young doubles, the contact tensile strength young * eps_crack_onset is kept.
    assert e.young_Pa == 2 * p.young_Pa
    assert e.young_Pa * e.eps_crack_onset == pytest.approx(p.young_Pa * p.eps_crack_onset)
    s = calibrate.KNOBS["ucs"](p, 1.5)
    assert (s.sigma_t_Pa, s.eps_crack_onset, s.young_Pa) == pytest.approx(
        (1.5 * p.sigma_t_Pa, 1.5 * p.eps_crack_onset, p.young_Pa))
    f = calibrate.KNOBS["friction_angle"](p, 1.2)
    assert math.tan(math.radians(f.friction_angle_deg)) == pytest.approx(
        1.2 * math.tan(math.radians(p.friction_angle_deg)))


def test_mohr_coulomb_of_a_multi_seed_evaluation_is_fitted_to_the_mean_peaks(monkeypatch):
    """Each seed's peaks lie on sigma_1 = A_seed + B sigma_3: the evaluation's c and phi
    are those of the mean line (A mean, B), with UCS, E and nu averaged over the seeds,
    and each test run once."""
    import dataclasses as dc
    from yade_scripts.rock import calibration as calibrate
    ucs = {1: 300e3, 2: 420e3, 3: 360e3}
    slope = 3.69
    calls = []

    def fake_run_test(seed, cpm, loading):
        calls.append((seed, loading.confining_stress_Pa))
        return dc.make_dataclass("R", ["peak_stress_Pa", "youngs_modulus_Pa", "poissons_ratio",
                                       "strain_at_peak", "loading", "wall_s"])(
            ucs[seed] + slope * loading.confining_stress_Pa, 2e8 * seed, 0.2 + 0.01 * seed,
            2e-3, loading, 1.0)

    monkeypatch.setattr(calibrate.labtests, "run_test", fake_run_test)
    case = dc.replace(calibrate.CASES["tunnel_rock"], seeds=(1, 2, 3),
                      mohr_coulomb_on_all_seeds=True)
    ev = calibrate.evaluate(case, None, [1, 2, 3], mohr_coulomb=True)
    sin_phi = (slope - 1) / (slope + 1)
    c = np.mean(list(ucs.values())) * (1 - sin_phi) / (2 * math.sqrt(1 - sin_phi ** 2))
    assert ev.props["cohesion"] == pytest.approx(c, rel=1e-9)
    assert ev.props["friction_angle"] == pytest.approx(math.degrees(math.asin(sin_phi)))
    assert ev.props["youngs_modulus"] == pytest.approx(4e8)
    assert ev.props["poissons_ratio"] == pytest.approx(0.22)
    runs = len(case.seeds) * (1 + len(case.confining_Pa))
    assert len(calls) == runs == len(set(calls))
    assert ev.mean_peaks[0] == pytest.approx((0.0, np.mean(list(ucs.values()))))
    # Reusing the evaluation runs nothing more; one seed for the fit uses seed 1 only.
    calibrate.evaluate(case, None, [1, 2, 3], mohr_coulomb=True, done=ev)
    assert len(calls) == runs
    one = calibrate.evaluate(dc.replace(case, mohr_coulomb_on_all_seeds=False), None,
                             [1, 2, 3], mohr_coulomb=True)
    assert one.props["cohesion"] == pytest.approx(c * ucs[1] / np.mean(list(ucs.values())))


def test_start_rule_uses_a_stored_calibration_only_if_made_with_the_case_protocol(tmp_path):
    """make calibrate repeats what was done: a stored file made with another protocol (an
    older packing generator, other confining stresses) is not a valid start."""
    import dataclasses as dc
    from yade_scripts.rock import calibration
    from yade_scripts.rock.materials import CalibratedMaterial, save_material
    case = calibration.CASES["concrete_shear"]
    stored_cpm = case.start.replace(young_Pa=1.1 * case.start.young_Pa)
    def store(key):
        save_material(CalibratedMaterial(name=case.name, cpm=stored_cpm,
                                         mean_diameter_m=case.mean_diameter_m,
                                         size_ratio=case.size_ratio,
                                         provenance={"parameters": {"protocol_key": key}}),
                      tmp_path)
    store("another protocol")
    cpm, source = calibration.start_params(case, tmp_path)
    assert cpm == case.start and "Case.start" in source
    store(case.protocol_key())
    cpm, source = calibration.start_params(case, tmp_path)
    assert cpm == stored_cpm and case.protocol_key() in source
    # The protocol key follows what decides an evaluation.
    assert dc.replace(case, confining_Pa=(1e6,)).protocol_key() != case.protocol_key()
