"""The tunnel wall's convergence from its perimeter particles, robust to single grains.

``measure`` reports the largest inward displacement of any perimeter particle still part
of the rock mass (bonded to it by intact CPM bonds). One grain decides that maximum: in the
quick preset a perimeter particle that dropped 1.9 m into the opening counted as fallen in
the unsupported run and as wall in the bolted one (it kept an intact bond to a neighbour),
and the bolted "maximum" read 1.86 m against a wall that moved 0.13 m. An engineer reads a
wall's convergence over a stretch of wall, not a grain, so this module reads it so:

* a particle is detached when it counts as fallen (``measure``) or stands out of its
  stretch of wall: its inward displacement exceeds the median of its sector (+-
  ``SECTOR_HALF_WIDTH_DEG``, itself excluded) by more than ``DETACHED_DIAMETERS`` mean
  diameters, which no wall in one piece does (the wall's own curvature over 30 deg of a
  20 m tunnel moves neighbours apart by centimetres, not a metre);
* the wall's convergence at an angle is the median over that sector of the particles not
  detached; the maximum wall convergence is the largest of these over every perimeter
  particle's angle; crown, sidewalls, invert are the sector medians at 90, 0 and 180, 270.

Pure numpy: it reads stored perimeters (results/tunnel/perimeter.csv), no YADE needed.
Angles in degrees from +x counter-clockwise, displacements in m, inward positive.
"""
from __future__ import annotations

import numpy as np

SECTOR_HALF_WIDTH_DEG = 15.0
"""Half-width of a stretch of wall (deg): about three perimeter particles of the 1.9 m rock
around the 20 m tunnel, the sector of ``measure``'s crown, sidewall and invert means."""
DETACHED_DIAMETERS = 0.5
"""How far (mean particle diameters) a particle may stand out of its stretch of wall
before it counts as detached from it."""


def _angular_distance_deg(a, b):
    return np.abs((np.asarray(a, float) - b + 180.0) % 360.0 - 180.0)


def detached(angle_deg, inward_m, fallen, mean_diameter_m: float) -> np.ndarray:
    """Mask of the perimeter particles that are not wall (see the module docstring)."""
    a = np.asarray(angle_deg, float)
    u = np.asarray(inward_m, float)
    fallen = np.asarray(fallen, bool)
    out = fallen.copy()
    if mean_diameter_m <= 0:
        raise ValueError(f"mean_diameter_m must be > 0 m, got {mean_diameter_m}")
    # Every particle is tested against the same set (all but the fallen), so the answer
    # does not depend on the particles' order: a set updated while testing read a block of
    # three grains as three detached grains in one order and as one in the reverse order.
    for k in range(len(a)):
        near = (_angular_distance_deg(a, a[k]) <= SECTOR_HALF_WIDTH_DEG) & ~fallen
        near[k] = False
        if near.any() and u[k] - np.median(u[near]) > DETACHED_DIAMETERS * mean_diameter_m:
            out[k] = True
    return out


def sector_median_m(angle_deg, inward_m, keep, centre_deg: float) -> float:
    """Median inward displacement of the kept particles within the sector at centre_deg
    (m; NaN when the sector holds none)."""
    a = np.asarray(angle_deg, float)
    sel = (_angular_distance_deg(a, centre_deg) <= SECTOR_HALF_WIDTH_DEG) & np.asarray(keep)
    return float(np.median(np.asarray(inward_m, float)[sel])) if sel.any() else float("nan")


def wall_convergence(angle_deg, inward_m, fallen, mean_diameter_m: float) -> dict:
    """{max_wall_inward_m, angle_of_max_deg, crown_wall_m, sidewall_wall_m, invert_wall_m,
    mean_wall_m, detached}: the wall's convergence read over stretches of wall."""
    a = np.asarray(angle_deg, float)
    u = np.asarray(inward_m, float)
    if len(a) != len(u) or len(a) != len(np.asarray(fallen)):
        raise ValueError("angle_deg, inward_m and fallen must have one value per particle")
    gone = detached(a, u, fallen, mean_diameter_m)
    keep = ~gone
    medians = np.array([sector_median_m(a, u, keep, c) for c in a[keep]])
    if not np.isfinite(medians).any():
        # No wall left to read (every perimeter particle fell or stands out): NaN, so that
        # a case whose whole perimeter fell is reported, not lost to an exception.
        nan = float("nan")
        return {"max_wall_inward_m": nan, "angle_of_max_deg": nan, "crown_wall_m": nan,
                "sidewall_wall_m": nan, "invert_wall_m": nan, "mean_wall_m": nan,
                "detached": int(gone.sum())}
    k = int(np.nanargmax(medians))
    return {"max_wall_inward_m": float(medians[k]), "angle_of_max_deg": float(a[keep][k]),
            "crown_wall_m": sector_median_m(a, u, keep, 90.0),
            "sidewall_wall_m": float(np.nanmean([sector_median_m(a, u, keep, 0.0),
                                                 sector_median_m(a, u, keep, 180.0)])),
            "invert_wall_m": sector_median_m(a, u, keep, 270.0),
            "mean_wall_m": float(np.mean(u[keep])), "detached": int(gone.sum())}


def geometric_detached(angle_deg, inward_m, mean_diameter_m: float) -> np.ndarray:
    """``detached`` from the wall's geometry alone, with no bonding information: what
    the tunnel's readers use. Why: in a squeezing or bolted wall the perimeter ring is
    crushed, its bonds broken, and it still is the wall: in the basic case the bolts held a
    crown of unbonded grains 1.7-1.9 m in, which a bond-based rule counted as fallen,
    leaving no crown to read. A grain that drops out of its stretch of wall stands out of
    the sector median and is detached all the same; a whole crown that caves in reads as
    the crown's convergence, metres, which is what it is."""
    return detached(angle_deg, inward_m, np.zeros(len(np.asarray(angle_deg)), bool),
                    mean_diameter_m)


def geometric_wall(angle_deg, inward_m, mean_diameter_m: float) -> dict:
    """``wall_convergence`` from the wall's geometry alone (``geometric_detached``)."""
    return wall_convergence(angle_deg, inward_m, np.zeros(len(np.asarray(angle_deg)), bool),
                            mean_diameter_m)
