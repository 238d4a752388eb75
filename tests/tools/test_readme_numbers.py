"""tools/readme_numbers.py: the tunnel's effects against the basic case of the same seed
are differences of the crown changes, counted beyond the band only with the mean's sign."""
import importlib.util
from pathlib import Path

import pandas as pd
import pytest

spec = importlib.util.spec_from_file_location(
    "readme_numbers_tool", Path(__file__).resolve().parents[2] / "tools" / "readme_numbers.py")
readme_numbers = importlib.util.module_from_spec(spec)
spec.loader.exec_module(readme_numbers)


def _row(study, case, seed, value, changes, ground="built", bolt_model="rigid", floor=False):
    return dict(study=study, case=case, seed=seed, value=value, ground=ground,
                bolt_model=bolt_model, floor_run=floor,
                mass_scaling_run=study == "bolt_mass", **{f"crown_change_at_{x:g}": c
                                          for x, c in zip((0.6, 0.9, 1.0), changes)})


def test_effects_are_seed_by_seed_differences_from_the_basic_case():
    rows = [
        # what one case resolves: range 0.01 (1 point) at every lambda
        _row("bolt_mass", "basic_s1", 1, 1.0, (-0.10, -0.20, -0.30), floor=True),
        _row("bolt_mass", "mass_s1", 1, 0.99, (-0.11, -0.21, -0.31), floor=True),
        # the mass scaling's range (x4) is an effect, not the floor: it widens no band
        _row("bolt_mass", "mass4_s1", 1, 4.0, (-0.20, -0.40, -0.50)),
        _row("length", "basic_s2", 2, 8.0, (-0.05, -0.05, -0.05)),
        # seed 1: 3 points lower at 0.6; seed 2: 2 points higher (against the mean's sign)
        _row("length", "L14_s1", 1, 14.0, (-0.13, -0.20, -0.30)),
        _row("length", "L14_s2", 2, 14.0, (-0.03, -0.05, -0.05)),
        # reloaded grounds and bonded bolts never enter
        _row("length", "L6_s1", 1, 6.0, (0.5, 0.5, 0.5), ground="reloaded"),
        _row("length", "L6b_s1", 1, 6.0, (0.5, 0.5, 0.5), bolt_model="bonded"),
    ]
    band, effects = readme_numbers.effects_against_basic(
        pd.DataFrame(rows), lambda seed: f"basic_s{seed}", lambda case: case == "L14_s2")
    assert band[0.6] == pytest.approx(1.0)
    assert [(e["study"], e["value"]) for e in effects] == [("length", 14.0)]
    e = effects[0]
    assert e["seeds"] == [1, 2] and e["stale"] == [False, True]
    assert e["at_0.6"]["diffs"] == pytest.approx([-3.0, 2.0])
    assert e["at_0.6"]["mean"] == pytest.approx(-0.5)
    assert e["at_0.6"]["beyond"] == 1           # only seed 1 is beyond, with the mean's sign
    assert e["at_1"]["diffs"] == pytest.approx([0.0, 0.0]) and e["at_1"]["beyond"] == 0


def test_without_two_resolution_runs_there_is_no_band():
    rows = [_row("bolt_mass", "basic_s1", 1, 1.0, (-0.1, -0.2, -0.3), floor=True),
            _row("bolt_mass", "mass4_s1", 1, 4.0, (-0.2, -0.4, -0.5))]
    band, effects = readme_numbers.effects_against_basic(
        pd.DataFrame(rows), lambda seed: f"basic_s{seed}", lambda case: False)
    assert band is None and effects == []


def test_final_states_count_each_case_once_by_support():
    basic = {"name": "basic_s1", "settled": True, "wall": 0.7}
    cases = [({"support": "bolts"}, basic), ({"support": "bolts"}, basic),  # two tables
             ({"support": "bolts"}, {"name": "L6_s1", "settled": False, "wall": 5.0}),
             ({"support": "none"}, {"name": "none_s1", "settled": False, "wall": 18.0})]
    groups = readme_numbers.final_states_by_support(cases, lambda d: d["settled"],
                                                    lambda d: d["wall"])
    assert groups["bolts"] == ([("basic_s1", 0.7)], [("L6_s1", 5.0)])
    assert groups["none"] == ([], [("none_s1", 18.0)])


def test_settle_time_probe_table_reads_each_run_against_the_study_step(tmp_path, monkeypatch):
    """One row per run of results/tunnel/settle_time_probe.csv, the crown in mm with its
    change against the study's step, the ground's settling time with its ratio and stress."""
    row = {"support": "bolts", "step_safety": 0.25, "criteria": "criteria in time",
           "case": "c", "dt_s": 5e-4, "git_revision": "abc1234", "ground_steps": 18000,
           "ground_settled_s": 11.46, "ground_unbalanced_ratio": 9.7e-5,
           "ground_sigma_v_mid_over_rho_g_h": 0.995, "ground_K0_mid_depth": 0.34,
           "wall_s": 2847.4}
    for lam in ("0.1", "0.3", "0.6", "0.9", "1"):
        row.update({f"crown_inward_at_{lam}_m": 0.2, f"crown_inward_change_at_{lam}": -0.03,
                    f"mean_inward_at_{lam}_m": 0.1, f"mean_inward_change_at_{lam}": 0.177})
    out = tmp_path / "results" / "tunnel"
    out.mkdir(parents=True)
    pd.DataFrame([row, dict(row, support="none", criteria="study", step_safety=0.5)]).to_csv(
        out / "settle_time_probe.csv", index=False)
    monkeypatch.setattr(readme_numbers, "REPO", tmp_path)
    lines = readme_numbers.settle_time_probe().splitlines()
    assert len(lines) == 4                          # header, rule, two runs
    assert lines[2].startswith("| bolted | 0.25 | criteria in time | 11.5 (9.7e-05, 0.995) | "
                               "200 (-3.0%) |")
    assert "+17.7% / +17.7% | 2847 | abc1234 |" in lines[2]
    assert lines[3].startswith("| unsupported | 0.5 | study |")
