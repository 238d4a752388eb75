"""The step-ground probe (studies/tunnel/step_ground_probe.py) runs the basic case at one
time step on the ground built at the other: its two rows differ in the step and in the
ground's key and in nothing else, and it refuses what timestep.table already runs. The
ground-settling probe (studies/tunnel/ground_settling_probe.py) runs the study's own row
and refuses no extra settling."""
import types

import pytest

from yade_scripts.tunnel import ground, study


@pytest.fixture(scope="module")
def probe(load_study):
    return load_study("studies/tunnel/step_ground_probe.py")


def test_the_rows_are_the_basic_case_at_each_step(probe):
    basic = next(r for r in study.read_table(study.REPO / "studies" / "tunnel" / "support.table")
                 if r["support"] == "bolts" and int(r["seed"]) == 1)
    for safety in probe.SAFETIES:
        row = probe.basic_row(safety)
        assert row["timestep_safety"] == safety
        assert {k: v for k, v in row.items() if k not in ("study", "timestep_safety")} == \
            {k: v for k, v in basic.items() if k not in ("study", "timestep_safety")}


def test_the_two_steps_have_two_grounds(probe, monkeypatch):
    # Otherwise the probe would load the ground the case builds anyway. The key reads only
    # the packing's specification, so the 11,000-particle packing is not generated here
    # (about 2 minutes on a machine whose packing cache is empty).
    monkeypatch.setattr(ground, "generate_packing", lambda spec: types.SimpleNamespace(spec=spec))
    keys = {ground.ground_key(study.case_from_row(probe.basic_row(s))) for s in probe.SAFETIES}
    assert len(keys) == 2


def test_equal_or_unknown_safeties_are_refused_before_any_step(probe):
    with pytest.raises(ValueError, match="two different safety factors"):
        probe.run(0.5, 0.5)
    with pytest.raises(ValueError, match="two different safety factors"):
        probe.run(0.8, 0.5)


def test_the_settling_probe_refuses_no_extra_settling(load_study):
    settling = load_study("studies/tunnel/ground_settling_probe.py")
    assert settling.basic_row()["timestep_safety"] == study.OPTIONAL_COLUMNS["timestep_safety"]
    with pytest.raises(ValueError, match="EXTRA_STEPS must be a positive number of steps"):
        settling.run(0)


@pytest.fixture(scope="module")
def settle_probe(load_study):
    return load_study("studies/tunnel/settle_time_probe.py")


def test_the_settle_time_probe_scales_each_step_counted_criterion_to_the_same_time(settle_probe):
    """At 0.25 of the stable step each criterion that counts steps runs twice the steps,
    so steps x safety (the simulated time in units of the stable limit) is the study's;
    the final settling (already in time) and everything else is the case's own."""
    for support in ("bolts", "none"):
        row = settle_probe.basic_row(support, settle_probe.PROBE_SAFETY)
        study_row = settle_probe.basic_row(support, settle_probe.STUDY_SAFETY)
        assert {k: v for k, v in row.items() if k not in ("study", "timestep_safety")} == \
            {k: v for k, v in study_row.items() if k not in ("study", "timestep_safety")}
        base = study.case_from_row(row).control
        scaled = settle_probe.criteria_in_time(
            base, settle_probe.STUDY_SAFETY / settle_probe.PROBE_SAFETY)
        for name in ("geostatic", "stage_equilibrium"):
            old, new = getattr(base, name), getattr(scaled, name)
            for field in ("check_every_steps", "min_steps", "max_steps"):
                assert getattr(new, field) * settle_probe.PROBE_SAFETY == \
                    getattr(old, field) * settle_probe.STUDY_SAFETY
            assert new.max_unbalanced_ratio == old.max_unbalanced_ratio
        assert scaled.final_equilibrium == base.final_equilibrium
        assert scaled.timestep_safety == settle_probe.PROBE_SAFETY


def test_the_settle_time_probe_refuses_an_unknown_support(settle_probe):
    with pytest.raises(ValueError, match="SUPPORT must be bolts or none"):
        settle_probe.run("cable")
