"""The back-analysis search on a model whose answer is known."""
import pytest

from yade_scripts.lab.back_analysis import (LAB_ACCEPTANCE, Target, broyden_fit,
                                            fit_mean_of_seeds, seed_spread)


def test_broyden_fit_finds_the_parameters_of_a_power_law_model():
    # peak = 2 c^1.1 k^0.1, displacement = c / k^0.8: the guess J ignores the cross terms.
    def run(p):
        c, k = p["c"], p["k"]
        return 2.0 * c ** 1.1 * k ** 0.1, c / k ** 0.8
    targets = (Target("peak", 50.0, 0.01), Target("disp", 0.2, 0.01))
    log = []
    params, out, ok = broyden_fit(run, {"c": 10.0, "k": 10.0}, targets,
                                  [[1.0, 0.0], [1.0, -1.0]], max_runs=10, log=log)
    assert ok and len(log) <= 10
    assert out[0] == pytest.approx(50.0, rel=0.01) and out[1] == pytest.approx(0.2, rel=0.01)


def test_bad_targets_are_refused():
    with pytest.raises(ValueError, match="tolerance"):
        Target("peak", 1.0, 0.0)
    with pytest.raises(ValueError, match="two parameters"):
        broyden_fit(lambda p: (1.0,), {"a": 1.0}, (Target("x", 1.0, 0.1),), [[1.0]])


def test_a_refit_starts_from_the_stored_fit(tmp_path, monkeypatch):
    """studies/back_analysis.start_point: the physics estimate without a stored fit (or
    with one of other parameters), the stored values with one."""
    import json
    from studies.lab import back_analysis
    from yade_scripts.lab import cases as lab_study
    monkeypatch.setattr(lab_study, "FITTED_DIR", tmp_path)
    monkeypatch.setattr(back_analysis, "REPO", tmp_path.parent)
    start, source = back_analysis.start_point("pullout")
    assert start == lab_study.starting_values("pullout") and "starting_values" in source
    (tmp_path / "pullout.json").write_text(json.dumps({"fitted": {"other_Pa": 1.0}}))
    assert back_analysis.start_point("pullout")[0] == lab_study.starting_values("pullout")
    stored = {"interface_cohesion_Pa": 3.8e5, "interface_shear_stiffness_N_per_m3": 8.8e7}
    (tmp_path / "pullout.json").write_text(json.dumps({"fitted": stored}))
    assert back_analysis.start_point("pullout") == (stored, f"{tmp_path.name}/pullout.json")


def test_the_stored_fit_is_not_an_input_of_its_refit(tmp_path, monkeypatch):
    """A refit reads the stored fit and overwrites it: were it recorded as an input, every
    refit (its runs and data/fitted/<test>.json itself) would read as stale."""
    import json
    from studies.lab import back_analysis
    from yade_scripts.common import provenance
    from yade_scripts.lab import cases as lab_study
    fitted_dir = provenance.REPO / "data" / "fitted"
    monkeypatch.setattr(provenance, "_inputs", {})
    start, source = back_analysis.start_point("pullout")
    assert source == "data/fitted/pullout.json"
    assert start == json.loads((fitted_dir / "pullout.json").read_text())["fitted"]
    assert "data/fitted/pullout.json" not in provenance.inputs()
    lab_study.load_fitted("pullout")  # a lab study that reads it does record it
    assert "data/fitted/pullout.json" in provenance.inputs()


def test_seed_spread_is_the_sample_statistics():
    s = seed_spread([(130.0, 4.0), (140.0, 4.2), (150.0, 3.8)])
    assert s["peak_kN_per_m_mean"] == pytest.approx(140.0)
    assert s["peak_kN_per_m_std"] == pytest.approx(10.0)  # ddof = 1
    assert (s["peak_kN_per_m_min"], s["peak_kN_per_m_max"]) == (130.0, 150.0)
    assert s["disp_at_peak_mm_mean"] == pytest.approx(4.0)


def test_a_fit_on_the_mean_of_seeds_meets_the_lab_with_the_mean_and_keeps_each_seed():
    """Three packings that differ by a factor each (0.9, 1.0, 1.15 on the peak): the fit
    matches their mean, not one of them, and records every seed of the run it returns."""
    factor = {1: 0.9, 2: 1.0, 3: 1.15}
    calls = []

    def measure_seeds(p, k):
        calls.append(k)
        c, s = p["c"], p["s"]
        return {seed: (f * 30.0 * c ** 0.9 * s ** 0.2, 1.1 * s / f ** 0.5)
                for seed, f in factor.items()}

    found = fit_mean_of_seeds(measure_seeds, {"c": 1.0, "s": 1.0}, (138.0, 4.0),
                              [[1.0, 0.0], [0.0, 1.0]], max_runs=8)
    assert calls == list(range(len(found.log)))   # run k is told its number
    assert found.converged and found.accepted
    assert abs(found.rel_errors["peak_kN"]) <= 0.5 * LAB_ACCEPTANCE["peak_kN"]
    peaks = [p for p, _ in found.fitted_seeds.values()]
    assert sum(peaks) / 3 == pytest.approx(found.outputs[0])
    assert min(peaks) < 138.0 * 0.95 < 138.0 * 1.05 < max(peaks)  # no single seed was fitted
    row = found.log[found.best_run]
    assert row["peak_kN_per_m_s3"] == pytest.approx(found.fitted_seeds[3][0])
    rec = found.record()
    assert rec["best_run"] == f"run{found.best_run}" and rec["seeds"] == [1, 2, 3]
    assert rec["seed_spread"]["peak_kN_per_m_max"] == pytest.approx(max(peaks))
