"""tools/reproduced.py: a rerun that differs only in provenance and wall time is
"identical"; one changed number, or a changed shape, is named with its size."""
import importlib.util
from pathlib import Path

spec = importlib.util.spec_from_file_location(
    "reproduced_tool", Path(__file__).resolve().parents[2] / "tools" / "reproduced.py")
reproduced = importlib.util.module_from_spec(spec)
spec.loader.exec_module(reproduced)


def _case(crown=0.5, revision="aaa", wall=100.0, steps=9000):
    return {"git_revision": revision, "wall_time_s": wall,
            "summary": {"crown_inward_m": crown, "max_inward_m": float("nan")},
            "perimeter": {"angle_deg": [0.0, 90.0], "inward_m": [0.1, crown]},
            "release_curve": [{"lambda": 0.3, "crown_inward_m": 0.2}],
            "bolts": [], "grc_points": [], "crack_counts": {"tensile": 3, "shear": 1},
            "stages": {"total": {"steps": steps, "wall_s": wall}}}


def test_provenance_and_wall_time_do_not_count():
    assert reproduced.compare(_case(), _case(revision="bbb", wall=250.0)) == {}


def test_a_changed_number_is_named_with_its_relative_size():
    diff = reproduced.compare(_case(crown=0.5), _case(crown=0.55))
    assert set(diff) == {"summary", "perimeter"}
    assert abs(diff["summary"] - 0.05 / 0.55) < 1e-12


def test_a_changed_step_count_or_shape_is_a_difference():
    assert "stages.total.steps" in reproduced.compare(_case(), _case(steps=9001))
    longer = _case()
    longer["release_curve"].append({"lambda": 0.4, "crown_inward_m": 0.25})
    assert reproduced.compare(_case(), longer)["release_curve"] != 0.0


def test_a_table_differs_only_where_a_number_moved_timing_aside():
    old = "corrections,seed,ks,wall_s\non,1,0.99873,8.9\noff,1,0.69554,11.6\n"
    assert reproduced.compare_tables(old, old.replace("8.9", "12.0")) == {}
    diff = reproduced.compare_tables(old, old.replace("0.69554", "0.7"))
    assert set(diff) == {"ks"} and abs(diff["ks"] - 0.00446 / 0.7) < 1e-12
    assert reproduced.compare_tables(old, old + "on,2,1.0,3.0\n") == {"rows_added": 1}
    assert set(reproduced.compare_tables(old, old.replace("wall_s", "wall"))) == {"shape"}


def test_rows_are_matched_by_key_so_a_removed_row_hides_no_change():
    old = "case,metric,value\na,x,1.0\nb,x,2.0\nc,x,3.0\n"
    new = "case,metric,value\na,x,1.0\nc,x,3.3\n"
    diff = reproduced.compare_tables(old, new)
    assert diff["rows_removed"] == 1 and set(diff) == {"rows_removed", "value"}
    assert abs(diff["value"] - 0.3 / 3.3) < 1e-12
