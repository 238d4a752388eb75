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
