"""Minimal legacy-VTK writers (ASCII POLYDATA, read by ParaView): particles as points with
point data, bolts as polylines. The 2D slab lies in z = 0. Written then renamed."""
from __future__ import annotations

import numpy as np

from ..common.atomic_write import write_text


def _points_block(xy) -> list:
    lines = [f"POINTS {len(xy)} double"]
    lines += [f"{x:.9g} {y:.9g} 0" for x, y in xy]
    return lines


def _point_data(n: int, scalars: dict) -> list:
    out = [f"POINT_DATA {n}"]
    for name, values in scalars.items():
        values = np.asarray(values, float).reshape(-1)
        if values.size != n:
            raise ValueError(f"point data {name!r} has {values.size} values for {n} points")
        out += [f"SCALARS {name} double 1", "LOOKUP_TABLE default"]
        out += [f"{v:.9g}" for v in values]
    return out


def write_points(path, xy, scalars: dict):
    """Points (n, 2) m with scalar point data {name: (n,)}."""
    xy = np.asarray(xy, float)
    n = len(xy)
    lines = ["# vtk DataFile Version 3.0", "rockbolt particles", "ASCII", "DATASET POLYDATA"]
    lines += _points_block(xy)
    lines += [f"VERTICES {n} {2 * n}"] + [f"1 {k}" for k in range(n)]
    lines += _point_data(n, scalars)
    write_text(path, "\n".join(lines) + "\n")


def write_polylines(path, polylines, scalars: dict):
    """Polylines [(m_k, 2)] m with point data {name: [(m_k,)]}."""
    xy = np.vstack([np.asarray(p, float) for p in polylines])
    n = len(xy)
    lines = ["# vtk DataFile Version 3.0", "rockbolt bolts", "ASCII", "DATASET POLYDATA"]
    lines += _points_block(xy)
    total = sum(len(p) + 1 for p in polylines)
    lines.append(f"LINES {len(polylines)} {total}")
    first = 0
    for p in polylines:
        lines.append(" ".join([str(len(p))] + [str(first + k) for k in range(len(p))]))
        first += len(p)
    lines += _point_data(n, {k: np.concatenate([np.asarray(v, float) for v in vals])
                             for k, vals in scalars.items()})
    write_text(path, "\n".join(lines) + "\n")
