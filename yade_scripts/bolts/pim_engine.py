"""The PIM engine: couples every bolt of a scene to the rock through the C++ interface law.

YADE's Debian build ships no headers, so the law cannot be a YADE functor. It runs instead
from one ``PyRunner`` placed between ``InteractionLoop`` and ``NewtonIntegrator``: once per
time step it gathers the positions of the bolt balls and of the rock particles near the
bolts, lets the C++ law (engines/include/pim) update every interface contact in one call,
and adds the resulting forces and torques to the bodies, so they join the forces of YADE's
own contact laws before the positions are integrated.

Which rock particles are near a bolt (the candidates) is found from all rock positions,
with a margin, and found again once bodies may have moved half the margin relative to a
bolt: NewtonIntegrator's largest body speed bounds how far any particle or bolt ball went
since the last search, so particles that reach a bolt later are found in time, and a scene
at rest is searched once.
"""
from __future__ import annotations

import math
import time

import numpy as np

from .body import Bolt, lay_bolt_balls
from .interface import Corrections, InterfaceParameters
from ..common.runners import python_runner
from ..common.scene import is_rock_mask
from ..common.validation import require_positive


class PimInterface:
    """The interface law of every bolt of one scene.

    parameters: interface micro-parameters (k_n, k_s per area, mu, c).
    slab_thickness_m: the scene's slab thickness t (conventions.py); areas are length * t.
    corrections: which PIM corrections are on (all by default).
    candidate_margin_m: how far beyond touching a rock particle is tracked (m); default a
        quarter of the mean rock radius.
    max_search_interval: most steps between two searches, whatever the speeds.
    """

    def __init__(self, parameters: InterfaceParameters, slab_thickness_m: float,
                 corrections: Corrections = Corrections(), candidate_margin_m: float | None = None,
                 max_search_interval: int = 10_000, label: str = "pim"):
        from .. import _pim
        self.parameters = parameters
        self.corrections = corrections
        self.slab_thickness_m = require_positive("slab_thickness_m", slab_thickness_m, "m")
        self.system = _pim.InterfaceSystem(parameters.to_engine(), corrections.to_engine(),
                                           self.slab_thickness_m)
        self.bolts: list[Bolt] = []
        self.label = label
        self._margin = candidate_margin_m
        self._max_interval = int(max_search_interval)
        self._node_ids = np.zeros(0, dtype=np.int64)
        self._node_states = []
        self._rock = None  # ids, states, radii of all rock particles
        self._steps_to_search = 0
        self._travel_bound = 0.0   # how far bodies may have moved since the search (m)
        self._newton = None
        self.last_forces = None  # (rock ids, rock force, rock torque, node ids, node force)
        self.seconds_in_engine = 0.0  # the whole engine: Python gather/scatter/search + law
        self.seconds_in_law = 0.0     # the C++ law call alone
        self.steps = 0
        self.searches = 0

    # ---- building the scene ---------------------------------------------------------
    def add_bolt(self, bolt: Bolt) -> Bolt:
        from yade import O
        self.system.add_bolt(bolt.radius_m, len(bolt.ball_ids))
        self.bolts.append(bolt)
        self._node_ids = np.concatenate([self._node_ids, np.asarray(bolt.ball_ids, np.int64)])
        self._node_states = [O.bodies[int(i)].state for i in self._node_ids]
        self._steps_to_search = 0
        return bolt

    def engine(self):
        """The PyRunner to place between InteractionLoop and NewtonIntegrator."""
        return python_runner(self.step, 1, f"{self.label}_engine")

    def forget_rock(self):
        """Call after rock bodies were added or erased (e.g. excavation)."""
        self._rock = None
        self._steps_to_search = 0

    # ---- one time step --------------------------------------------------------------
    def step(self):
        from yade import O
        from .. import _pim
        started = time.perf_counter()
        if self._newton is None:
            from yade import wrapper as w
            self._newton = next(e for e in O.engines if isinstance(e, w.NewtonIntegrator))
        # A rock particle and a bolt ball can each have moved at most v_max dt this step.
        self._travel_bound += 2.0 * math.sqrt(self._newton.maxVelocitySq) * O.dt
        if self._steps_to_search <= 0 or self._travel_bound >= 0.5 * self._margin:
            self._search_candidates()
        self._steps_to_search -= 1
        nodes = _pim.gather_xy(self._node_states, "pos")
        rock_xy = _pim.gather_xy(self._cand_states, "pos")
        # Rock spins enter the law only when the shear force acts on the bolt surface (shear
        # stiffness adjustment off); otherwise skip reading them.
        if self.corrections.shear_stiffness_adjustment:
            spin = self._no_spin
        else:
            spin = _pim.gather_z(self._cand_states, "angVel") * O.dt
        law_started = time.perf_counter()
        f_rock, t_rock, f_node = self.system.step(nodes, self._cand_ids, rock_xy,
                                                  self._cand_radii, spin, self._pair_bolt,
                                                  self._pair_rock)
        self.seconds_in_law += time.perf_counter() - law_started
        _pim.add_loads(O.forces, self._cand_ids, f_rock, t_rock)
        _pim.add_loads(O.forces, self._node_ids, f_node)
        self.last_forces = (self._cand_ids, f_rock, t_rock, self._node_ids, f_node)
        self.steps += 1
        self.seconds_in_engine += time.perf_counter() - started

    def _load_rock(self):
        from yade import O
        from yade import wrapper as w
        ids, radii = [], []
        for b in O.bodies:
            if b is not None and isinstance(b.shape, w.Sphere) and is_rock_mask(b.groupMask):
                ids.append(b.id)
                radii.append(b.shape.radius)
        if not ids:
            raise ValueError("the scene has no rock particles (groupMask of scene.is_rock_mask) for the "
                             "bolts to act on")
        self._rock = (np.asarray(ids, np.int64), [O.bodies[i].state for i in ids],
                      np.asarray(radii))
        if self._margin is None:
            self._margin = 0.25 * float(np.mean(radii))

    def _search_candidates(self):
        """Find the rock particles within touching distance plus the margin of any bolt."""
        from .. import _pim
        if self._rock is None:
            self._load_rock()
        rock_ids, rock_states, rock_radii = self._rock
        xy = _pim.gather_xy(rock_states, "pos")
        nodes = _pim.gather_xy(self._node_states, "pos")
        pair_bolt, pair_rock = [], []
        first = 0
        for index, bolt in enumerate(self.bolts):
            pts = nodes[first:first + len(bolt.ball_ids)]
            first += len(bolt.ball_ids)
            axis = _extended(pts, bolt.radius_m)
            reach_max = bolt.radius_m + rock_radii.max() + self._margin
            box = np.nonzero(np.all((xy >= axis.min(0) - reach_max) &
                                    (xy <= axis.max(0) + reach_max), axis=1))[0]
            reach = bolt.radius_m + rock_radii[box] + self._margin
            hits = box[_distance_to_polyline(xy[box], axis) < reach]
            pair_bolt.extend([index] * len(hits))
            pair_rock.extend(hits.tolist())
        unique, local = np.unique(np.asarray(pair_rock, np.int64), return_inverse=True)
        self._cand_ids = rock_ids[unique]
        self._cand_states = [rock_states[i] for i in unique]
        self._cand_radii = rock_radii[unique]
        self._no_spin = np.zeros(len(unique))
        self._pair_bolt = np.asarray(pair_bolt, np.int64)
        self._pair_rock = np.asarray(local, np.int64).reshape(-1)
        self._steps_to_search = self._max_interval
        self._travel_bound = 0.0
        self.searches += 1

    # ---- what the scene needs to know -----------------------------------------------
    def critical_timestep_s(self) -> float:
        """Largest stable time step (s) of the interface springs alone: sqrt(m / k) of the
        lightest movable body under the stiffest interface contact it can get (a bolt held
        in place does not limit it)."""
        from yade import O
        if self._rock is None:
            self._load_rock()
        rock_ids, rock_states, rock_radii = self._rock
        masses = np.array([s.mass for s in rock_states])
        dt = math.inf
        for bolt_index, bolt in enumerate(self.bolts):
            k_rock = np.array([self.system.max_contact_stiffness_on_rock(r, bolt.radius_m)
                               for r in rock_radii])
            dt = min(dt, float(np.min(np.sqrt(masses / k_rock))))
            k_node = self.system.max_contact_stiffness_on_node(bolt_index, bolt.ball_spacing_m,
                                                               float(rock_radii.max()))
            movable = [O.bodies[i].state.mass for i in bolt.ball_ids
                       if O.bodies[i].state.blockedDOFs != "xyzXYZ"]
            if movable:
                dt = min(dt, math.sqrt(min(movable) / k_node))
        return dt

    def contacts(self) -> dict:
        """Every interface contact now: bolt, rock_id, side, arc_length_m, area_m2,
        normal_force_N, shear_force_N (x, y on the rock), slipping, gap_m, ..."""
        return self.system.contacts()

    def python_seconds_per_step(self) -> float:
        return self.seconds_in_engine / max(self.steps, 1)


def _extended(nodes: np.ndarray, radius: float) -> np.ndarray:
    """The bolt axis through the ball centres, extended by one radius at both ends."""
    t0 = nodes[1] - nodes[0]
    t1 = nodes[-1] - nodes[-2]
    return np.vstack([nodes[0] - radius * t0 / np.hypot(*t0), nodes,
                      nodes[-1] + radius * t1 / np.hypot(*t1)])


def _distance_to_polyline(points: np.ndarray, polyline: np.ndarray) -> np.ndarray:
    """Distance (m) of each point to the nearest segment of the polyline."""
    best = np.full(len(points), np.inf)
    for a, b in zip(polyline[:-1], polyline[1:]):
        r = b - a
        s = np.clip(((points - a) @ r) / (r @ r), 0.0, 1.0)
        d = np.hypot(*(points - (a + s[:, None] * r)).T)
        best = np.minimum(best, d)
    return best


def install_bolt(interface: PimInterface, start_m, end_m, diameter_m: float, body) -> Bolt:
    """Lay a bolt from start to end (m) over the rock and couple it through the interface."""
    bolt = lay_bolt_balls(start_m, end_m, diameter_m, body, interface.slab_thickness_m)
    return interface.add_bolt(bolt)
