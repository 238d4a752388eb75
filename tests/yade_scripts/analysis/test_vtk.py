"""The legacy-VTK writers: counts and values ParaView will read."""
import numpy as np

from yade_scripts.analysis.vtk import write_points, write_polylines


def test_points_and_polylines_files(tmp_path):
    xy = np.array([[0.0, 0.0], [1.0, 2.0], [3.0, 1.5]])
    write_points(tmp_path / "p.vtk", xy, {"radius_m": [0.5, 0.6, 0.7]})
    text = (tmp_path / "p.vtk").read_text().splitlines()
    assert "POINTS 3 double" in text and "VERTICES 3 6" in text
    assert text[text.index("SCALARS radius_m double 1") + 2:][:3] == ["0.5", "0.6", "0.7"]
    lines = [np.array([[0, 0], [0, 1]]), np.array([[1, 0], [1, 1], [1, 2]])]
    write_polylines(tmp_path / "b.vtk", lines, {"axial_force_N": [[1, 2], [3, 4, 5]]})
    text = (tmp_path / "b.vtk").read_text().splitlines()
    assert "LINES 2 7" in text and "2 0 1" in text and "3 2 3 4" in text
