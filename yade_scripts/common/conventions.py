"""Conventions of the 2D model, stated once and used everywhere.

2D in YADE
    A 2D specimen is a single layer of spheres whose centres lie in the plane z = 0.
    Every body moves in the x-y plane: translation along z and rotation about x and y
    are blocked (``PLANAR_BLOCKED_DOFS``). Gravity, if any, acts along -y.

Slab thickness
    PFC2D works with disks of unit thickness; YADE with spheres. Stiffness per area
    (N/m^3), bond and interface areas, and stresses need a thickness. Here the slab
    thickness ``t`` of a scene is the mean particle diameter of its rock (the thickness
    of the particle layer): a contact area on a plane of length L is ``L * t``, a stress
    on a boundary of length L carrying force F is ``F / (L * t)``.
    Forces reported "per unit thickness" (the PFC2D convention, the unit of the paper's
    load-displacement curves) are ``F / t`` times 1 m: ``force_per_unit_thickness``.

Signs
    Interface normal force is positive in compression. Tensile stresses are positive in
    the specimen tests (compressive strength is reported as a positive number).
"""
from __future__ import annotations

PLANAR_BLOCKED_DOFS = "zXY"
"""YADE ``State.blockedDOFs`` for planar motion: no z translation, no x/y rotation."""

UNIT_THICKNESS_M = 1.0
"""The thickness of a PFC2D disk, to which reported per-unit-thickness forces refer."""


def slab_thickness_m(mean_particle_diameter_m: float) -> float:
    """Slab thickness (m) of a scene whose rock has this mean particle diameter (m)."""
    if not mean_particle_diameter_m > 0:
        raise ValueError(
            f"mean_particle_diameter_m must be > 0 m, got {mean_particle_diameter_m!r}")
    return float(mean_particle_diameter_m)


def force_per_unit_thickness(force_N: float, slab_thickness: float) -> float:
    """Force (N) in the slab converted to the PFC2D unit-thickness convention (N per 1 m)."""
    return force_N / slab_thickness * UNIT_THICKNESS_M


def stress_on_boundary(force_N: float, boundary_length_m: float, slab_thickness: float) -> float:
    """Mean stress (Pa) of a force (N) carried by a boundary of this length (m)."""
    return force_N / (boundary_length_m * slab_thickness)
