"""Stress in a region of a 2D slab, from the contact forces (Love-Weber), not from the
loads that were applied: sigma = (1 / (A t)) sum_i V_i sigma_i over the particles whose
centres lie in the region, with V_i sigma_i = sum_c (x_c - x_i) (x) f_c the contour sum of
YADE's ``utils.bodyStressTensors`` (V_i: the sphere's volume) and A t the region's area
times the slab thickness (``conventions``). Compression positive here."""
from __future__ import annotations

import math

import numpy as np


def region_stress_Pa(select, area_m2: float, slab_thickness_m: float, ids=None) -> np.ndarray:
    """2x2 stress (Pa, compression positive) of the particles i with select(x, y) true.
    ids: the bodies to consider (default all spheres)."""
    from yade import O, utils
    from yade import wrapper as w
    tensors = utils.bodyStressTensors()
    total = np.zeros((2, 2))
    candidates = ids if ids is not None else range(len(O.bodies))
    for i in candidates:
        b = O.bodies[int(i)]
        if b is None or not isinstance(b.shape, w.Sphere):
            continue
        p = b.state.pos
        if not select(p[0], p[1]):
            continue
        s = tensors[b.id]
        volume = 4.0 / 3.0 * math.pi * b.shape.radius ** 3
        total += volume * np.array([[s[0, 0], s[0, 1]], [s[1, 0], s[1, 1]]])
    return -total / (area_m2 * slab_thickness_m)


def horizontal_band_stress_Pa(y_m: float, half_height_m: float, x_range_m: tuple,
                              slab_thickness_m: float, ids=None) -> np.ndarray:
    """Stress of the band |y - y_m| <= half_height_m, x in x_range_m (m)."""
    x0, x1 = x_range_m
    return region_stress_Pa(lambda x, y: abs(y - y_m) <= half_height_m and x0 <= x <= x1,
                            2.0 * half_height_m * (x1 - x0), slab_thickness_m, ids)


def line_stress_Pa(axis: int, position_m: float, span_m: tuple, slab_thickness_m: float) -> float:
    """Normal stress (Pa, compression positive) on the line {x_axis = position_m} over
    span_m of the other coordinate: the contact forces of the pairs whose centres lie on
    either side of the line (their midpoint within the span), summed, over the line's
    length times t. axis 1: a horizontal line, sigma_yy; axis 0: a vertical one, sigma_xx.
    This is the static traction across the line: at rest it equals the load above it."""
    from yade import O
    lo, hi = span_m
    other = 1 - axis
    total = 0.0
    for inter in O.interactions:
        if not inter.isReal:
            continue
        p1, p2 = O.bodies[inter.id1].state.pos, O.bodies[inter.id2].state.pos
        if (p1[axis] - position_m) * (p2[axis] - position_m) >= 0:
            continue
        if not lo <= 0.5 * (p1[other] + p2[other]) <= hi:
            continue
        f2 = inter.phys.normalForce + inter.phys.shearForce   # on id2 (YADE)
        # the force on the particle below (or left of) the line, from the one beyond it
        f_low = f2[axis] if p2[axis] < position_m else -f2[axis]
        total += -f_low
    return total / ((hi - lo) * slab_thickness_m)
