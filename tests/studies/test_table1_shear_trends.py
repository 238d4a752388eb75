"""The shear trends on the parallel-bond rule (studies/lab/table1_shear_trends.py) run the
force rule's sensitivity rows on the fitted case with moment breakage: the same parameter
values as the force rule's runs (so the figure compares like with like), and a case that
differs from the force rule's only in the breakage rule."""
import pytest

from yade_scripts.lab import cases


@pytest.fixture(scope="module")
def trends(load_study):
    return load_study("studies/lab/table1_shear_trends.py")


def test_the_rows_resolve_to_the_force_rules_values(trends):
    force_base = cases.base_case("shear")
    for row in trends.lab_sensitivity.table_rows("shear"):
        name, value = trends.run_name(row["parameter"], row["value"])
        assert value == trends.lab_sensitivity.resolve(force_base, row["parameter"], row["value"])
        assert name == f"{row['parameter']}={value:.4g}"


def test_the_base_is_the_fitted_case_breaking_on_moment(trends):
    base = trends.base_case()
    assert base.bonds_break_on_moment
    assert base.replace(bonds_break_on_moment=False) == cases.base_case("shear")
