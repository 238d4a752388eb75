"""Lab cases: the packing seeds the back analysis fits the mean of, and their spread."""
import pytest

from yade_scripts.lab import cases


def test_each_seed_packs_its_own_blocks_and_seed_1_is_the_base_case():
    pull, shear = cases.table1_case("pullout"), cases.table1_case("shear")
    assert cases.with_packing_seed(pull, 1) == pull
    assert cases.with_packing_seed(shear, 1) == shear
    assert cases.with_packing_seed(pull, 3).seed == 3
    blocks = [b for k in cases.FIT_SEEDS for b in cases.with_packing_seed(shear, k).seeds]
    assert len(set(blocks)) == len(blocks)  # no block shared between two seeds


def test_a_bad_seed_is_refused_with_its_name():
    for bad in (0, -1, 1.5, True):
        with pytest.raises(ValueError, match="packing seed"):
            cases.with_packing_seed(cases.table1_case("pullout"), bad)


def test_cracks_written_and_read_back_keep_position_and_kind(tmp_path):
    import numpy as np
    cracks = {"x_m": np.array([0.1, 0.4005]), "y_m": np.array([0.25, 0.4995]),
              "kind": np.array(["tensile", "shear"], dtype=object)}
    cases.write_cracks(tmp_path / "c.csv", cracks)
    back = cases.read_cracks(tmp_path / "c.csv")
    assert np.allclose(back["x_m"], cracks["x_m"]) and np.allclose(back["y_m"], cracks["y_m"])
    assert list(back["kind"]) == ["tensile", "shear"]


def test_the_mechanism_pullout_keeps_table_1s_interface_and_adds_only_its_free_values():
    """Issue 13 item 2: Table 1's interface as it is (mu, c = 0, k_n, k_s), the bolt
    included, and only psi and s_d, the values Table 1 leaves free, set."""
    from yade_scripts.bolts.interface import InterfaceParameters
    case = cases.table1_dilation_pullout(0.9, 3.5e-3)
    paper = InterfaceParameters.paper_lab("pullout")
    for field in ("normal_stiffness_N_per_m3", "shear_stiffness_N_per_m3",
                  "friction_coefficient", "cohesion_Pa"):
        assert getattr(case.interface, field) == getattr(paper, field), field
    assert paper.cohesion_Pa == 0.0
    assert case.included
    assert (case.interface.dilation_angle_deg, case.interface.dilation_slip_limit_m) == (0.9, 3.5e-3)
    # A trend changes one value and keeps the fitted pair.
    lateral = cases.with_parameter(case, "confining_stress_Pa", 2e6)
    assert lateral.confining_stress_Pa == 2e6 and lateral.interface == case.interface
    with pytest.raises(ValueError, match="dilation_slip_limit_m.*m"):
        cases.with_parameter(case, "interface_dilation_slip_limit_m", -1e-3)
