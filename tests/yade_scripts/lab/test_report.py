"""Lab figures' helpers: where a curve is cut after failure, and the lab peak's label."""
import numpy as np

from yade_scripts.lab import report


def test_the_curve_is_cut_where_the_load_falls_to_half_its_peak_after_it():
    load = np.array([0.0, 10.0, 20.0, 40.0, 38.0, 15.0, -20.0, 5.0])
    end = report.index_after_failure(load)
    assert end == 5  # 15 < 0.5 * 40, the first record past the peak below half of it
    assert (load[:end + 1] >= -1e-12).all()  # the post-failure swing (-20) is not drawn
    # A dip below half before the peak does not count; no fall means the whole curve.
    assert report.index_after_failure([0.0, 10.0, 2.0, 30.0, 29.0]) == 4


def test_the_lab_peak_is_labelled_a_3d_force_read_per_metre():
    label = report.lab_peak_label((138.0, 4.0))
    assert "138 kN at 4 mm" in label and "per m of thickness" in label and "3D" in label


def test_figure_axes_name_a_parameter_in_words_and_a_readable_unit():
    from yade_scripts.lab import report
    label, factor = report.parameter_axis("confining_stress_Pa")
    assert label == "lateral stress on the block's sides (MPa)" and factor == 1e-6
    assert report.parameter_axis("velocity_m_per_s") == ("velocity_m_per_s (m/s)", 1.0)
    assert report.parameter_value_text("interface_cohesion_Pa", 1e6) == "interface cohesion 1 MPa"
    assert report.parameter_value_text("interface_friction_coefficient", 0.5) == \
        "interface friction coefficient 0.5"
