"""Stage 2: the excavation, by staged stress release (the convergence-confinement method).

The particles whose centres lie inside the tunnel circle are removed. What each of them
pushed on its neighbours (the contact force and its moment about the neighbour's centre,
read from the interaction before removal) is replaced by a permanent force and torque on
that neighbour, so that at release lambda = 0 nothing has changed; the perimeter loads are
then scaled by (1 - lambda) as lambda goes from 0 to 1: the fictitious support pressure
of the convergence-confinement method, p_i = (1 - lambda) p_0. YADE's convention: an
interaction's ``normalForce + shearForce`` is the force on its body ``id2``
(tests/yade_scripts/tunnel/test_tunnel.py checks it).

A perimeter grain that has come loose (none of its contacts carries a force: every bond
broken, nothing pressing on it) is no longer wall, and its loads are released for good
(``Opening.release_loose_grains``, every LOOSE_CHECK_EVERY_STEPS steps by
``Opening.loose_grain_engine``). Why: held constant, the torque of the removed contacts does
work without bound on a grain that turns freely. In the bolted case at 100 m cover, seed 1,
a loose perimeter grain held by a bolt's interface (a force through its centre) spun up to
167 rad/s until the kinetic energy guard stopped the case at lambda 0.53. Letting the
removed contacts' forces turn with the grain instead (forces at material points) makes a
compressed grain unstable in rotation: the basic case's mean convergence at lambda 0.3
read 0.130 m against 0.046 m.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from .parameters import TunnelCase


@dataclass
class Opening:
    """The tunnel in O: centre (m), radius (m), the removed ids, the perimeter particles
    with their released loads, and the positions at excavation (lambda = 0)."""
    centre: tuple
    radius_m: float
    removed_ids: list
    perimeter_ids: np.ndarray
    released_force_N: np.ndarray      # (n, 2), on the perimeter particles at lambda = 0
    released_torque_Nm: np.ndarray    # (n,), about +z
    rock_ids: np.ndarray               # the rock left
    rock_xy0: np.ndarray               # their positions at excavation (m)
    lam: float = 0.0
    history: list = field(default_factory=list)   # (lambda, crown, mean inward) records
    loaded: np.ndarray = None   # (n,) bool: the perimeter grain still carries its loads
    loosened: list = field(default_factory=list)   # (id, lambda, step) of each released grain
    free_body: bool = False
    """True for the hydrostatic check, held on two sides only (``ground.roller_sides``):
    the opening's neighbourhood then also translates a little towards them, and
    displacements are taken relative to the perimeter's mean translation (a uniform
    convergence has none)."""

    @property
    def perimeter_xy0(self) -> np.ndarray:
        index = {int(i): k for k, i in enumerate(self.rock_ids)}
        return self.rock_xy0[[index[int(i)] for i in self.perimeter_ids]]

    def perimeter_angles_deg(self) -> np.ndarray:
        d = self.perimeter_xy0 - np.asarray(self.centre)
        return np.degrees(np.arctan2(d[:, 1], d[:, 0])) % 360.0

    def __post_init__(self):
        if self.loaded is None:
            self.loaded = np.ones(len(self.perimeter_ids), dtype=bool)

    def set_release(self, lam: float):
        """Perimeter loads at release lam (-): (1 - lam) times those at excavation, on the
        grains that have not come loose."""
        from yade import O
        if not 0.0 <= lam <= 1.0:
            raise ValueError(f"release lambda must be in [0, 1] (-), got {lam!r}")
        self.lam = float(lam)
        keep = 1.0 - self.lam
        for i, f, t, on in zip(self.perimeter_ids, self.released_force_N,
                               self.released_torque_Nm, self.loaded):
            k = keep if on else 0.0
            O.forces.setPermF(int(i), (k * f[0], k * f[1], 0.0))
            O.forces.setPermT(int(i), (0.0, 0.0, k * t))

    def release_loose_grains(self):
        """Release for good the loads of each perimeter grain that touches nothing: no real
        interaction of it carries a normal or shear force."""
        from yade import O
        for k in np.flatnonzero(self.loaded):
            i = int(self.perimeter_ids[k])
            if not any(_carries_force(inter) for inter in O.interactions.withBody(i)):
                self.loaded[k] = False
                O.forces.setPermF(i, (0.0, 0.0, 0.0))
                O.forces.setPermT(i, (0.0, 0.0, 0.0))
                self.loosened.append((i, self.lam, int(O.iter)))

    def loose_grain_engine(self):
        """A PyRunner calling release_loose_grains every LOOSE_CHECK_EVERY_STEPS steps."""
        from ..common.runners import python_runner
        return python_runner(self.release_loose_grains, LOOSE_CHECK_EVERY_STEPS, "loose_grains")


LOOSE_CHECK_EVERY_STEPS = 20
"""How often the perimeter grains are checked for having come loose. The loose grain of
the 100 m case gained 0.07 rad/s per step under its torque at lambda 0.5: 1.4 rad/s in 20
steps, about 1e4 J, against the 9.5e7 J at which the guard stopped that case."""


def _carries_force(inter) -> bool:
    if not inter.isReal:
        return False
    ph = inter.phys
    return ph.normalForce.squaredNorm() > 0.0 or ph.shearForce.squaredNorm() > 0.0


def tunnel_centre(case: TunnelCase, surface_y_m: float) -> tuple:
    """(x, y) of the tunnel centre (m): the overburden below the settled surface, or the
    domain's centre for the hydrostatic check."""
    g = case.geometry
    if case.hydrostatic_stress_Pa is not None:
        return (0.5 * g.domain_width_m, 0.5 * g.domain_depth_m)
    return (0.5 * g.domain_width_m, surface_y_m - g.overburden_m - g.radius_m)


def excavate(case: TunnelCase, ground) -> Opening:
    """Remove the particles inside the circle; put their loads on the perimeter."""
    from yade import O
    g = case.geometry
    centre = tunnel_centre(case, ground.surface_y_m)
    if centre[1] - g.radius_m < g.tunnel_diameter_m:
        raise ValueError(f"overburden_m {g.overburden_m} m puts the invert less than one "
                         f"tunnel diameter above the base: the tunnel does not fit")
    cx, cy = centre
    inside = set()
    for i in ground.rock_ids:
        p = O.bodies[int(i)].state.pos
        if math.hypot(p[0] - cx, p[1] - cy) < g.radius_m:
            inside.add(int(i))
    if not inside:
        raise ValueError("no particle lies inside the tunnel: check tunnel_diameter_m (m)")
    loads = {}
    for inside_id in inside:
        for inter in O.interactions.withBody(inside_id):
            if not inter.isReal:
                continue
            other = inter.id2 if inter.id1 == inside_id else inter.id1
            if other in inside:
                continue
            f12 = inter.phys.normalForce + inter.phys.shearForce   # on id2
            f = f12 if other == inter.id2 else -f12
            arm = inter.geom.contactPoint - O.bodies[other].state.pos
            torque = arm[0] * f[1] - arm[1] * f[0]
            fx, fy, tz = loads.get(other, (0.0, 0.0, 0.0))
            loads[other] = (fx + f[0], fy + f[1], tz + torque)
    for i in inside:
        O.bodies.erase(i)
    perimeter = np.array(sorted(loads), dtype=np.int64)
    rock = np.array([int(i) for i in ground.rock_ids if int(i) not in inside], dtype=np.int64)
    xy0 = np.array([[O.bodies[int(i)].state.pos[0], O.bodies[int(i)].state.pos[1]]
                    for i in rock])
    opening = Opening(centre, g.radius_m, sorted(inside), perimeter,
                      np.array([loads[i][:2] for i in perimeter]),
                      np.array([loads[i][2] for i in perimeter]), rock, xy0,
                      free_body=case.hydrostatic_stress_Pa is not None)
    opening.set_release(0.0)
    O.engines = O.engines + [opening.loose_grain_engine()]
    return opening


def inward_displacement_m(opening: Opening) -> np.ndarray:
    """Inward (towards the centre) displacement of each perimeter particle since the
    excavation (m)."""
    from yade import O
    c = np.asarray(opening.centre)
    xy0 = opening.perimeter_xy0
    now = np.array([[O.bodies[int(i)].state.pos[0], O.bodies[int(i)].state.pos[1]]
                    for i in opening.perimeter_ids])
    radial = (xy0 - c) / np.linalg.norm(xy0 - c, axis=1)[:, None]
    d = now - xy0
    if opening.free_body:
        d = d - d.mean(axis=0)   # a uniform convergence has no mean translation
    return -np.sum(d * radial, axis=1)


def crown_and_mean_inward_m(opening: Opening, window_deg: float = 15.0) -> tuple:
    """(crown, mean) inward displacement (m): the crown is the median over the perimeter
    particles within window_deg of 90 deg (a median, so that one grain dropping into the
    opening, 1.9 m in a few steps, does not read as the crown: ``wall``), the mean is over
    every perimeter particle."""
    u = inward_displacement_m(opening)
    a = opening.perimeter_angles_deg()
    crown = np.abs(a - 90.0) <= window_deg
    return float(np.median(u[crown])) if crown.any() else float("nan"), float(np.mean(u))


def release(opening: Opening, lam_to: float, time_per_unit_s: float, record_every: int,
            watch=None, progress=None, stage="release", on_record=None):
    """Ramp lambda from its value to lam_to at time_per_unit_s seconds per unit of lambda
    (at the current O.dt), in chunks of record_every steps; each chunk ends with a record
    (lambda, crown and mean inward displacement). Returns the steps run."""
    from yade import O
    lam0 = opening.lam
    total = max(1, int(round(abs(lam_to - lam0) * time_per_unit_s / O.dt)))
    done = 0
    while done < total:
        chunk = min(record_every, total - done)
        done += chunk
        # The last chunk ends at lam_to exactly: the ramp's arithmetic gave 1 - 2e-16
        # for a full release, which left that share of the loads on the perimeter.
        opening.set_release(lam_to if done == total else lam0 + (lam_to - lam0) * done / total)
        O.run(chunk, True)
        if watch is not None:
            watch.raise_if_tripped()
        crown, mean = crown_and_mean_inward_m(opening)
        opening.history.append((opening.lam, crown, mean, int(O.iter)))
        if on_record is not None:
            on_record()
        if progress is not None:
            progress.update(stage, done, total, f"lambda {opening.lam:.3f}, crown inward "
                            f"{crown:.4f} m")
    return total
