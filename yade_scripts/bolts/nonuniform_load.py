"""Non-uniform normal load on a bolt interface: a bonded block pressed on a fixed, straight
bolt by a normal stress that varies linearly along it, then slid a few particle diameters
along it across a joint of the bolt, so that contacts end on one bar and arrive on the other
under load (the case that exercises normal force redistribution, and exercised shear force
compensation while it was a correction: in the uniform tests the contacts never change).

Scene (the slab convention of common/conventions.py; x along the bolt)
  * The bolt: two straight bars laid end to end along y = 0, fixed, meeting at the joint
    x_j (each a PIM bolt; the interface of each ends at its end, so the two are one flat
    interface with a seam). A particle crossing the seam hands its contact over: the one
    on the first bar shrinks with its shadow past the bar's end and ends, a new one on the
    second bar starts (at zero force, the law being incremental) and grows. Both bars reach
    beyond the block's ends over the whole slide: the block is supported over its width,
    and no particle arrives or leaves anywhere but at the seam.
  * A dense bonded block [0, W] x [r_b - d/8, r_b - d/8 + H] of never-damaging CPM rock
    (interface_shear.TEST_ROCK), its bottom particles overlapping the bolt surface
    (contacts start at zero force).
  * Normal load: a vertical force on every particle of the top row (centres within 0.75 d
    of the highest), the integral of the target profile over the particle's cell (between
    the midpoints to its neighbours in the row, as laid) times t:
        p(xi) = p_0 + (p_W - p_0) xi / W,   xi = x - u the position in the block,
    p_0 = 1.75 MPa at the trailing end, p_W = 0.25 MPa at the leading end; the forces sum
    to t times the integral of p exactly, and move with the block.
  * Shear: once the normal load has been held, the top row's velocity along x is
    prescribed (its x degree of freedom held; raised-cosine ramps, as platen.PlatenDrive),
    its vertical motion free under its forces. The force the drive applies to each top
    particle (its mass times its prescribed acceleration minus the block's force on it) is
    the boundary shear reaction R_i. The block slides ``slide_in_diameters`` d, at a slow
    rate past the peak and then ``sliding_speedup`` times faster, and is held at the slow
    rate at the end (as interface_shear). The joint lies at x_j = W/2 + slide: the
    particles that cross it are those of the block's middle, xi in [W/2, W/2 + slide].
  * Couple compensation: the drive acts a height h ~ H above the interface plane, a couple
    T h the interface would otherwise balance by tilting its normal stress (at the defaults
    twice the applied profile's own moment: the leading end would open). A block in simple
    shear carries it by the vertical shear of its end faces (a direct-shear box's walls):
    each step, vertical forces on the particles of the two end faces (centres within 0.75 d
    of either end, top row excluded), -V_0 at the trailing face and +V_W at the leading one
    (each spread by particle size), with V_0 / V_W = tau_e(0) / tau_e(W) and moment the
    couple sum_i R_i (y_i - r_b), low-pass filtered over ``compensation_filter_periods``
    loading periods (fed back at once, it rings up the block's rocking on the interface).
    For a linear tau(x) the block is then in the state tau_xy(x, y) = tau(x),
    sigma_xx = 0, sigma_yy linear in x (equilibrium and the free faces' conditions hold),
    whose interface normal stress is the top load plus a uniform mu (p_0 - p_W) H / W (the
    vertical shear's gradient; 0.31 MPa at the defaults).

Expected distributions (from boundary quantities only: the forces this module applies and
the drive's reactions; never from the interface law's bookkeeping)
  * the block's equilibrium (means over each record): the interface's normal resultant
    N_e = minus the applied vertical forces, its first moment M_e = minus the moment of
    every applied force (top loads, compensation, the drive's reactions at their heights)
    about the interface plane under the block's middle (the interface's shear acts on the
    plane: no moment there). The interface normal stress expected is the linear one with
    that resultant and moment over the block's footprint [lo, hi] (in block coordinates:
    the extent of the shadows of the particles that overlap the bolt as laid, ``footprint_m``;
    the whole width but at coarse sizes, whose corners are not resolved),
        sigma_e(xi) = N_e / (L_f t) + 12 M_f (xi - xi_f) / (L_f^3 t),
    L_f = hi - lo, xi_f its middle, M_f = M_e - N_e (xi_f - W/2); exact for a block rigid
    against the interface (its closure under the load, about 5 mm, is more than ten times
    its own compression) and, without shear, for an elastic block too (sigma_yy = p,
    sigma_xx = tau_xy = 0 on a Winkler interface); with no shear and the whole width in
    contact it is the applied profile p (the "applied above each bin", also reported);
  * once the interface slips: tau_e(xi) = mu sigma_e(xi) + c; the boundary's total,
    mu N_e + c W t, against the drive's reaction sum_i R_i.

Measured distributions, in ``bins`` bins of the footprint (block coordinates xi; half of
them on either side of the block's middle, where the joint ends the slide, so that the first
bin past the middle holds the particles that crossed it), each particle's force spread over
its shadow [x - R, x + R] within the footprint:
  * rock side (independent of the law): the interface force on each bottom particle from
    its equilibrium, minus the forces of the block's bonds on it (read from YADE's force
    container before the PIM engine adds its forces) and minus any force applied to it;
    means over each record;
  * law: the interface law's per-contact normal and shear forces (pim.contacts(), at each
    record), labelled as the law's.
Each is read in two windows: "static" (the second half of the hold after the normal load
ramp) and "sliding" (the slow phase after the slide, past its first
``residual_settle_periods``).

Read-outs (``summarize``): RMS over the bins of (measured - expected) over the mean applied
stress (normal) or the mean expected strength (shear); the fitted gradient of the measured
normal stress over the expected one; the bin just past the joint (the arrivals) over its
expected value; the block's force balance (rock side, law and boundary totals); the
boundary's strength at the peak and in the slide over mu N_e + c W t; the boundary shear's
fluctuation during the slide; the rock-side normal forces' first moment against M_e, over
the applied profile's moment and over the moment the interface's shear would have through
the particle centres (1 when the law applies it there, its shear stiffness adjustment;
0 when on the plane); contacts arrived and ended during the slide.
"""
from __future__ import annotations

import math
import time
from dataclasses import dataclass

import numpy as np

from ..common import scene
from ..common.conventions import PLANAR_BLOCKED_DOFS, slab_thickness_m
from ..common.guards import EnergyWatch
from ..common.runners import python_runner, run_until
from ..common.validation import require_at_least, require_positive
from ..rock.bonding import add_bonded_rock, bond_and_set_timestep, bonding_radius_factor
from ..rock.materials import CpmParams
from ..rock.specimen import SpecimenSpec, generate_packing
from .body import BoltBodyParameters
from .interface import Corrections, InterfaceParameters
from .interface_shear import DAMPING, TEST_ROCK
from .pim_engine import PimInterface, install_bolt

# Loading phases recorded with each row.
NORMAL_RAMP, NORMAL_HOLD, SLOW_RAMP, SLOW, SLIDE_RAMP, SLIDE, SLOWDOWN, RESIDUAL = range(8)
PLATEAU_RISE = 0.01               # past the peak: risen by at most this of the strength
MAX_SLOW_PHASE_PEAK_DISPS = 20.0  # over the last expected peak slip; at most this many
BOLT_BEYOND_BLOCK_M = 1.0         # each bar reaches this far beyond the block's travel
JOINT_GAP_M = 1e-6                # between the two bars' ends (m)
CURVE_COLUMNS = ("iter", "time_s", "phase", "top_disp_m", "drive_force_N",
                 "expected_normal_N", "expected_moment_Nm", "drive_couple_Nm",
                 "compensation_trailing_N", "compensation_leading_N", "rock_normal_N",
                 "rock_shear_N", "rock_moment_Nm", "centre_lever_moment_Nm", "law_normal_N",
                 "law_shear_N", "contacts", "law_area_m2")


@dataclass(frozen=True)
class NonuniformLoadTest:
    """Inputs of one run (SI units; module docstring).

    trailing_stress_Pa, leading_stress_Pa: p_0 at the block's trailing end, p_W at its
        leading end (Pa); the block slides towards the leading end (+x).
    slide_in_diameters: how far the top row slides (mean diameters).
    bins: bins of the distributions over the block's footprint.
    shear: False for the normal load alone.
    sliding_speedup: the slide's rate over the slow (pre-peak) rate.
    compensation_filter_periods: time constant of the couple compensation's low-pass
        filter, in loading periods.
    joint: True for the bolt of two bars (contacts come and go at the seam); False for one
        bar (the uniform tests' bolt: contacts never change).
    probe_every: steps between two samples of the rock-side interface forces.
    """
    mean_diameter_m: float = 0.15
    seed: int = 1
    corrections: Corrections = Corrections()
    interface: InterfaceParameters = InterfaceParameters(2e8, 9e7, 0.83, 2e5)
    trailing_stress_Pa: float = 1.75e6
    leading_stress_Pa: float = 0.25e6
    block_width_m: float = 6.0
    block_height_m: float = 1.5
    bolt_diameter_m: float = 0.2
    size_ratio: float = 1.5
    slide_in_diameters: float = 3.0
    bins: int = 6
    shear: bool = True
    joint: bool = True
    normal_load_periods: float = 1.0
    periods_to_peak: float = 3.0
    sliding_speedup: float = 5.0
    residual_periods: float = 2.0
    residual_settle_periods: float = 0.5
    peak_smoothing_periods: float = 0.5
    compensation_filter_periods: float = 1.0
    timestep_safety: float = 0.5
    probe_every: int = 1
    rock: CpmParams = TEST_ROCK

    def __post_init__(self):
        require_positive("mean_diameter_m", self.mean_diameter_m, "m")
        require_positive("trailing_stress_Pa", self.trailing_stress_Pa, "Pa")
        require_positive("leading_stress_Pa", self.leading_stress_Pa, "Pa")
        require_positive("slide_in_diameters", self.slide_in_diameters, "(-)")
        require_at_least("bins", self.bins, 2, "(-)")
        require_at_least("probe_every", self.probe_every, 1, "(-)")
        if self.slide_m > 0.25 * self.block_width_m:
            raise ValueError(f"slide_in_diameters ({self.slide_in_diameters}) slides more than "
                             f"a quarter of block_width_m ({self.block_width_m} m)")
        # Under shear the interface's normal stress is p + mu (p_0 - p_W) H / W: a
        # profile rising towards the leading end lowers it, and must not open the interface.
        low = min(self.trailing_stress_Pa, self.leading_stress_Pa) + self.shear_offset_Pa
        if self.shear and low <= 0.0:
            raise ValueError(f"under shear the interface's normal stress would reach {low:.4g} "
                             "Pa at one end (the load profile plus mu (p_0 - p_W) H / W): "
                             "lower the profile's rise towards the leading end")

    @property
    def slab_thickness_m(self) -> float:
        return slab_thickness_m(self.mean_diameter_m)

    @property
    def slide_m(self) -> float:
        return self.slide_in_diameters * self.mean_diameter_m

    @property
    def joint_x_m(self) -> float:
        """x of the seam between the two bars (m): the block's middle at the slide's end."""
        return 0.5 * self.block_width_m + self.slide_m

    @property
    def mean_stress_Pa(self) -> float:
        return 0.5 * (self.trailing_stress_Pa + self.leading_stress_Pa)

    @property
    def shear_offset_Pa(self) -> float:
        """mu (p_0 - p_W) H / W (Pa): the interface's normal stress over the top load, in
        the simple-shear state of a slipping interface (module docstring)."""
        return (self.interface.friction_coefficient
                * (self.trailing_stress_Pa - self.leading_stress_Pa)
                * self.block_height_m / self.block_width_m)

    @property
    def mean_strength_Pa(self) -> float:
        i = self.interface
        return i.friction_coefficient * self.mean_stress_Pa + i.cohesion_Pa

    @property
    def loading_period_s(self) -> float:
        """2 pi sqrt(rho H / k_s) (s): the block on its interface shear spring."""
        return 2 * math.pi * math.sqrt(self.rock.density_kg_m3 * self.block_height_m
                                       / self.interface.shear_stiffness_N_per_m3)

    def profile_Pa(self, xi_m) -> np.ndarray:
        """The target normal stress p (Pa) at positions xi (m) in the block, 0 outside it."""
        xi = np.asarray(xi_m, float)
        w = self.block_width_m
        p = self.trailing_stress_Pa + (self.leading_stress_Pa - self.trailing_stress_Pa) * xi / w
        return np.where((xi >= 0.0) & (xi <= w), p, 0.0)

    def profile_integral_N_per_m(self, lo_m, hi_m) -> np.ndarray:
        """The integral of p over [lo, hi] within [0, W] (N per m of thickness)."""
        w = self.block_width_m
        lo = np.clip(np.asarray(lo_m, float), 0.0, w)
        hi = np.clip(np.asarray(hi_m, float), 0.0, w)
        p0, g = self.trailing_stress_Pa, (self.leading_stress_Pa - self.trailing_stress_Pa) / w
        prim = lambda x: p0 * x + 0.5 * g * x ** 2  # noqa: E731
        return np.maximum(prim(hi) - prim(lo), 0.0)

    def bin_edges_m(self, footprint_m) -> np.ndarray:
        """Bin edges (m) in block coordinates xi over the footprint (lo, hi): bins // 2 on
        either side of the block's middle W/2 (where the joint ends the slide), as equal as
        that allows."""
        lo, hi = footprint_m
        mid = 0.5 * self.block_width_m
        n_left = self.bins // 2
        return np.concatenate([np.linspace(lo, mid, n_left + 1)[:-1],
                               np.linspace(mid, hi, self.bins - n_left + 1)])

    def arrival_bin(self) -> int:
        """The bin just past the joint at the slide's end (the particles that crossed it,
        xi in [W/2, W/2 + slide])."""
        return self.bins // 2


def cell_bounds(x_m: np.ndarray) -> tuple:
    """Lower and upper bounds (m) of each point's cell along x: the midpoints to its
    neighbours in x order, the outermost cells open (-inf, +inf)."""
    order = np.argsort(x_m)
    xs = x_m[order]
    mids = 0.5 * (xs[1:] + xs[:-1])
    lo, hi = np.empty_like(xs), np.empty_like(xs)
    lo[order] = np.concatenate([[-np.inf], mids])
    hi[order] = np.concatenate([mids, [np.inf]])
    return lo, hi


def shadow_weights(x_m, radius_m, edges_m) -> np.ndarray:
    """(particles, bins): the fraction of each particle's shadow [x - R, x + R] within
    [edges[0], edges[-1]] that lies in each bin (rows sum to 1, or 0 for a shadow wholly
    outside)."""
    x, r = np.asarray(x_m, float), np.asarray(radius_m, float)
    lo = np.clip(x - r, edges_m[0], edges_m[-1])[:, None]
    hi = np.clip(x + r, edges_m[0], edges_m[-1])[:, None]
    inside = np.maximum(np.minimum(hi, edges_m[None, 1:]) - np.maximum(lo, edges_m[None, :-1]),
                        0.0)
    length = (hi - lo)[:, 0]
    w = np.zeros_like(inside)
    ok = length > 0
    w[ok] = inside[ok] / length[ok, None]
    return w


def linear_profile_Pa(normal_N, moment_Nm, about_m, span_m, thickness_m, xi_m) -> np.ndarray:
    """The linear stress (Pa) over span_m (lo, hi) with resultant normal_N (N) and first
    moment moment_Nm (N m) about the point about_m (m), at xi_m (m)."""
    lo, hi = span_m
    length, mid = hi - lo, 0.5 * (lo + hi)
    moment_mid = moment_Nm - normal_N * (mid - about_m)
    xi = np.asarray(xi_m, float)
    return (normal_N / length + 12.0 * moment_mid * (xi - mid) / length ** 3) / thickness_m


def footprint_m(x_m, y_m, radius_m, bolt_radius_m: float) -> tuple:
    """(lo, hi) (m): the extent along x of the shadows [x - R, x + R] of the particles that
    overlap the bolt (centre within r_b + R of its axis y = 0), as laid: the stretch of bolt
    the block touches (a geometric property of the specimen; its corners are not resolved
    at coarse sizes)."""
    touching = np.abs(np.asarray(y_m)) < bolt_radius_m + np.asarray(radius_m)
    if not touching.any():
        raise ValueError("no particle of the block overlaps the bolt")
    x, r = np.asarray(x_m)[touching], np.asarray(radius_m)[touching]
    return float(np.min(x - r)), float(np.max(x + r))


class LoadFrame:
    """The loading system of the block (module docstring): the top row's vertical loads
    and, once ``start_drive`` is called, its prescribed x velocity; the couple compensation
    on the end faces; the per-step sums from which each record's means are taken.
    ``engine()`` goes just before NewtonIntegrator, ``probe_engine()`` just before the PIM
    engine."""

    def __init__(self, test: NonuniformLoadTest, top_ids, trailing_ids, leading_ids,
                 bottom_ids, bolt_radius_m: float, footprint: tuple):
        from yade import O
        from .. import _pim
        self.test = test
        self.t = test.slab_thickness_m
        self.y_plane = float(bolt_radius_m)
        self.footprint_m = tuple(float(v) for v in footprint)
        self.top = np.asarray(top_ids, np.int64)
        self.trailing = np.asarray(trailing_ids, np.int64)
        self.leading = np.asarray(leading_ids, np.int64)
        self.bottom = np.asarray(bottom_ids, np.int64)
        self.all_loaded = np.concatenate([self.top, self.trailing, self.leading])
        states = lambda ids: [O.bodies[int(i)].state for i in ids]  # noqa: E731
        radius = lambda ids: np.array([O.bodies[int(i)].shape.radius for i in ids])  # noqa
        self.top_states = states(self.top)
        self.face_states = states(np.concatenate([self.trailing, self.leading]))
        self.bottom_states = states(self.bottom)
        self.top_mass = np.array([s.mass for s in self.top_states])
        self.bottom_radii = radius(self.bottom)
        r_t, r_l = radius(self.trailing), radius(self.leading)
        self.trailing_share, self.leading_share = r_t / r_t.sum(), r_l / r_l.sum()
        xy = _pim.gather_xy(self.top_states, "pos")
        self.x0_top = float(np.mean(xy[:, 0]))
        lo, hi = cell_bounds(xy[:, 0])
        self.top_loads_N = self.t * test.profile_integral_N_per_m(lo, hi)  # full load
        # Forces applied to bottom particles (end-face ones) in the last step, for the
        # rock-side estimate of their interface force.
        where = {int(b): k for k, b in enumerate(self.bottom)}
        self._face_in_bottom = [(k, where[int(i)]) for k, i in
                                enumerate(np.concatenate([self.trailing, self.leading]))
                                if int(i) in where]
        self._face_forces = np.zeros(len(self.face_states))
        self.driving = False
        self.v = 0.0
        self._velocity_ramp = (0.0, 0.0, O.iter, 1)
        self._load_ramp = (0.0, 0.0, O.iter, 1)
        self.filtered_couple_Nm = 0.0
        self.end_stress_Pa = (test.trailing_stress_Pa, test.leading_stress_Pa)
        self._reset_sums()
        self._probe_sum = np.zeros((len(self.bottom), 2))
        self._probe_count = 0

    # ---- programme -------------------------------------------------------------------
    def start_drive(self):
        """Hold the top row's x from now on (its velocity then follows ramp_velocity)."""
        for s in self.top_states:
            s.blockedDOFs = PLANAR_BLOCKED_DOFS + "x"
            s.vel = (0.0, s.vel[1], 0.0)
        self.v = 0.0
        self.driving = True

    def ramp_velocity(self, v_from: float, v_to: float, steps: int):
        """Top row velocity (m/s) along x from v_from to v_to over steps (raised cosine)."""
        from yade import O
        self._velocity_ramp = (float(v_from), float(v_to), O.iter, max(1, int(steps)))

    def ramp_load(self, f_from: float, f_to: float, steps: int):
        """Fraction of the profile applied, linearly from f_from to f_to over steps."""
        from yade import O
        self._load_ramp = (float(f_from), float(f_to), O.iter, max(1, int(steps)))

    def ramps_done(self) -> bool:
        from yade import O
        return all(O.iter >= first + n for _, _, first, n in (self._velocity_ramp,
                                                               self._load_ramp))

    @staticmethod
    def _at(ramp, iteration, smooth):
        a, b, first, n = ramp
        f = min(1.0, max(0.0, (iteration - first) / n))
        if smooth:
            f = 0.5 * (1.0 - math.cos(math.pi * f))
        return a + (b - a) * f

    def engine(self):
        runner = python_runner(self.step, 1, "nonuniform_frame")
        runner.initRun = True
        return runner

    def probe_engine(self):
        runner = python_runner(self.probe, self.test.probe_every, "nonuniform_probe")
        runner.initRun = True
        return runner

    # ---- per step ----------------------------------------------------------------------
    def probe(self):
        """Before the PIM engine: minus the bonds' force on each bottom particle and minus
        the force applied to it, i.e. the interface force on it at rest (the means over a
        record remove the vibration)."""
        from yade import O
        f = O.forces
        f.f(int(self.bottom[0]), sync=True)
        sample = -np.array([[v[0], v[1]] for v in (f.f(int(i)) for i in self.bottom)])
        for k_face, k_bottom in self._face_in_bottom:
            sample[k_bottom, 1] -= self._face_forces[k_face]
        self._probe_sum += sample
        self._probe_count += 1

    def step(self):
        """Just before NewtonIntegrator: velocity, reactions, loads, compensation."""
        from yade import O
        from .. import _pim
        test = self.test
        forces = O.forces
        xy = _pim.gather_xy(self.top_states, "pos")
        if self.driving:
            forces.f(int(self.top[0]), sync=True)
            fx = np.array([forces.f(int(i))[0] for i in self.top])
            v_new = self._at(self._velocity_ramp, O.iter + 1, smooth=True)
            accel = (v_new - self.v) / O.dt
            if v_new != self.v:
                for s in self.top_states:
                    s.vel = (v_new, s.vel[1], 0.0)
                self.v = v_new
            reaction = self.top_mass * accel - fx       # the drive's force on each (N)
        else:
            reaction = np.zeros(len(self.top))
        couple = float(np.sum(reaction * (xy[:, 1] - self.y_plane)))
        u = float(np.mean(xy[:, 0])) - self.x0_top        # the block's slide (m)
        x_mid = u + 0.5 * test.block_width_m
        # Compensation: -V_0 on the trailing face, +V_W on the leading one, in the ratio of
        # the expected strengths at the two ends, with the last step's couple as moment
        # (this step's reactions are read before these loads act).
        xf = _pim.gather_xy(self.face_states, "pos")[:, 0]
        nt = len(self.trailing)
        x0_eff = float(self.trailing_share @ xf[:nt])
        xw_eff = float(self.leading_share @ xf[nt:])
        mu, c = test.interface.friction_coefficient, test.interface.cohesion_Pa
        tau_0, tau_w = (mu * max(s, 0.0) + c for s in self.end_stress_Pa)
        arm = tau_0 * (x_mid - x0_eff) + tau_w * (xw_eff - x_mid)
        k = self.filtered_couple_Nm / arm if arm > 0 else 0.0
        v_0, v_w = k * tau_0, k * tau_w
        # Low-pass filtered (time constant: compensation_filter_periods loading periods):
        # fed back at once, the couple and the end forces excite the block's rocking on
        # the interface, which changes the couple, and the loop rings up.
        self.filtered_couple_Nm += (couple - self.filtered_couple_Nm) * min(
            1.0, O.dt / (test.compensation_filter_periods * test.loading_period_s))
        fraction = self._at(self._load_ramp, O.iter + 1, smooth=False)
        loads = fraction * self.top_loads_N
        face = np.concatenate([-v_0 * self.trailing_share, v_w * self.leading_share])
        self._face_forces = face
        fy = np.concatenate([-loads, face])
        _pim.add_loads(forces, self.all_loaded, np.column_stack([np.zeros_like(fy), fy]), None)
        # The block's equilibrium: the interface's normal resultant N_e = minus the applied
        # vertical forces, its first moment about (x_mid, y_plane) M_e = minus the applied
        # forces' moment about it (the interface's shear acts on the plane: no moment).
        n_e = float(loads.sum() - face.sum())
        applied_moment = (float(np.sum((xy[:, 0] - x_mid) * -loads))
                          + float(np.sum((xf - x_mid) * face)) - couple)
        m_e = -applied_moment
        if self.driving and n_e > 0:
            ends = linear_profile_Pa(n_e, m_e, 0.5 * test.block_width_m, self.footprint_m,
                                     self.t, np.array(self.footprint_m))
            self.end_stress_Pa = (float(ends[0]), float(ends[1]))
        s = self._sums
        s[0] += float(reaction.sum())
        s[1] += couple
        s[2] += n_e
        s[3] += m_e
        s[4] += u
        s[5] += v_0
        s[6] += v_w
        self._count += 1

    def _reset_sums(self):
        self._sums = [0.0] * 7
        self._count = 0

    def take_means(self) -> dict:
        n = max(self._count, 1)
        keys = ("drive_force_N", "drive_couple_Nm", "expected_normal_N", "expected_moment_Nm",
                "top_disp_m", "compensation_trailing_N", "compensation_leading_N")
        out = {k: v / n for k, v in zip(keys, self._sums)}
        self._reset_sums()
        out["rock_force_N"] = self._probe_sum / max(self._probe_count, 1)
        self._probe_sum = np.zeros((len(self.bottom), 2))
        self._probe_count = 0
        return out


def select_parts(positions, radii, test: NonuniformLoadTest, bolt_radius_m: float):
    """Top row, trailing and leading end faces (top row excluded) and bottom layer (lowest
    point within a quarter diameter above the bolt surface) of the block: index arrays
    into positions (m) and radii (m)."""
    d = test.mean_diameter_m
    x, y = positions[:, 0], positions[:, 1]
    top = y > y.max() - 0.75 * d
    bottom = y - radii < bolt_radius_m + 0.25 * d
    trailing = ~top & (x < x.min() + 0.75 * d)
    leading = ~top & (x > x.max() - 0.75 * d)
    return tuple(np.nonzero(m)[0] for m in (top, trailing, leading, bottom))


def run_nonuniform_load(test: NonuniformLoadTest, record_every: int = 50,
                        verbose: bool = False) -> dict:
    """Build and run one test; returns the records ("curve"), the binned profiles of each
    record ("profiles"), and the read-outs with the windows' mean profiles ("summary")."""
    from yade import O
    from .. import _pim
    started = time.time()
    O.reset()
    d, t = test.mean_diameter_m, test.slab_thickness_m
    rb = 0.5 * test.bolt_diameter_m
    pk = generate_packing(SpecimenSpec(width_m=test.block_width_m, height_m=test.block_height_m,
                                       mean_diameter_m=d, size_ratio=test.size_ratio,
                                       seed=test.seed))
    base = float(np.min(pk.centres_m[:, 1] - pk.radii_m))
    left = float(np.min(pk.centres_m[:, 0] - pk.radii_m))
    rock_ids = list(add_bonded_rock(pk, test.rock,
                                    offset_m=(-left, rb - 0.125 * d - base)))
    O.bodies[rock_ids[0]].material.neverDamage = True
    pim = PimInterface(test.interface, t, test.corrections)
    positions = np.array([[O.bodies[i].state.pos[0], O.bodies[i].state.pos[1]]
                          for i in rock_ids])
    radii = np.array([O.bodies[i].shape.radius for i in rock_ids])
    top, trailing, leading, bottom = select_parts(positions, radii, test, rb)
    ids = np.asarray(rock_ids)
    footprint = footprint_m(positions[:, 0], positions[:, 1], radii, rb)
    frame = LoadFrame(test, ids[top], ids[trailing], ids[leading], ids[bottom], rb, footprint)
    O.engines = scene.planar_engines(interaction_radius_factor=bonding_radius_factor(pk),
                                     after_interactions=[frame.probe_engine(), pim.engine(),
                                                         frame.engine()], damping=DAMPING)
    x_start = -BOLT_BEYOND_BLOCK_M
    x_end = test.block_width_m + test.slide_m + BOLT_BEYOND_BLOCK_M
    # The second bar starts JOINT_GAP_M past the first one's end (balls of two bolts that
    # touch to round-off would be refused as crossing).
    bars = ([(x_start, test.joint_x_m), (test.joint_x_m + JOINT_GAP_M, x_end)] if test.joint
            else [(x_start, x_end)])
    bolts = [install_bolt(pim, (a, 0.0), (b, 0.0), test.bolt_diameter_m,
                          BoltBodyParameters.paper_tunnel()) for a, b in bars]
    for bolt in bolts:
        for i in bolt.ball_ids:
            O.bodies[i].state.blockedDOFs = "xyzXYZ"
    bond_and_set_timestep(pim, test.timestep_safety)

    period = test.loading_period_s
    peak_disp = test.mean_strength_Pa / test.interface.shear_stiffness_N_per_m3
    v_slow = peak_disp / (test.periods_to_peak * period)
    v_slide = test.sliding_speedup * v_slow
    block_mass = sum(O.bodies[i].state.mass for i in rock_ids)
    watch = EnergyWatch(max_kinetic_energy_J=0.5 * block_mass * (10 * v_slide) ** 2 + 1.0)
    O.engines = O.engines + [watch.engine()]
    edges = test.bin_edges_m(footprint)
    centres = 0.5 * (edges[1:] + edges[:-1])
    bin_area = np.diff(edges) * t
    mu, c = test.interface.friction_coefficient, test.interface.cohesion_Pa
    strength_area = test.block_width_m * t
    bar_start = np.array([a for a, _ in bars])
    rows, profiles = [], []
    phase = [NORMAL_RAMP]
    turnover = {"arrived": 0, "ended": 0, "last": None, "counting": False}

    def steps(seconds):
        return max(1, int(seconds / O.dt))

    def record():
        m = frame.take_means()
        u = m["top_disp_m"]
        bxy = _pim.gather_xy(frame.bottom_states, "pos")
        f_rock = m["rock_force_N"]
        w_rock = shadow_weights(bxy[:, 0] - u, frame.bottom_radii, edges)
        cont = pim.contacts()
        cid = cont["rock_id"]
        keys = {(int(b), int(i), int(s)) for b, i, s in zip(cont["bolt"], cid, cont["side"])}
        if turnover["counting"] and turnover["last"] is not None:
            turnover["arrived"] += len(keys - turnover["last"])
            turnover["ended"] += len(turnover["last"] - keys)
        turnover["last"] = keys
        if len(cid):
            cx = bar_start[np.asarray(cont["bolt"])] + np.asarray(cont["arc_length_m"])
            cr = np.array([O.bodies[int(i)].shape.radius for i in cid])
            w_law = shadow_weights(cx - u, cr, edges)
            fn_law = np.asarray(cont["normal_force_N"])
            fs_law = -np.asarray(cont["shear_force_N"])[:, 0]
        else:
            w_law, fn_law, fs_law = np.zeros((0, len(centres))), np.zeros(0), np.zeros(0)
        profiles.append({
            "sigma_rock": (w_rock.T @ f_rock[:, 1]) / bin_area,
            "tau_rock": (w_rock.T @ -f_rock[:, 0]) / bin_area,
            "sigma_law": (w_law.T @ fn_law) / bin_area,
            "tau_law": (w_law.T @ fs_law) / bin_area,
            "sigma_expected": linear_profile_Pa(m["expected_normal_N"], m["expected_moment_Nm"],
                                                0.5 * test.block_width_m, footprint, t,
                                                centres)})
        x_mid = u + 0.5 * test.block_width_m
        rows.append((O.iter, O.time, phase[0], u, m["drive_force_N"], m["expected_normal_N"],
                     m["expected_moment_Nm"], m["drive_couple_Nm"],
                     m["compensation_trailing_N"], m["compensation_leading_N"],
                     float(f_rock[:, 1].sum()), float(-f_rock[:, 0].sum()),
                     float(np.sum((bxy[:, 0] - x_mid) * f_rock[:, 1])),
                     # the moment about the plane of the interface's shear, were it acting
                     # through the particle centres
                     float(np.sum((bxy[:, 1] - rb) * -f_rock[:, 0])),
                     float(fn_law.sum()), float(fs_law.sum()), len(cid),
                     float(np.sum(cont["area_m2"])) if len(cid) else 0.0))

    def control_factory(done, ramp_phase, hold_s=0.0):
        held_since = []

        def control():
            record()
            if verbose and len(rows) % 20 == 0:
                print(rows[-1][:10], flush=True)
            if frame.ramps_done():
                if not held_since:
                    held_since.append(O.time)
                phase[0] = ramp_phase + 1
                return done(rows[-1]) and O.time - held_since[0] >= hold_s
            return False
        return control

    # 1. Normal load: ramp, then hold (the static window: the hold's second half).
    load_steps = steps(test.normal_load_periods * period)
    frame.ramp_load(0.0, 1.0, load_steps)
    run_until(control_factory(lambda r: True, NORMAL_RAMP,
                              hold_s=test.normal_load_periods * period),
              record_every, max_steps=3 * load_steps + 10 * record_every, watch=watch)
    # 2. Shear: slowly past the peak, slide, back to the slow rate and hold.
    if test.shear:
        turnover["counting"] = True
        frame.start_drive()

        def past_the_peak(span_m):
            u = np.array([r[3] for r in rows])
            tau = np.array([r[4] for r in rows])
            last = tau[u > u[-1] - span_m]
            before = tau[(u <= u[-1] - span_m) & (u > u[-1] - 2.0 * span_m)]
            strength = mu * rows[-1][5] + c * strength_area
            return bool(last.size and before.size
                        and last.mean() - before.mean() <= PLATEAU_RISE * strength)

        def shear(v_from, v_to, ramp_phase, done, max_disp, hold_s=0.0):
            frame.ramp_velocity(v_from, v_to, steps(period))
            phase[0] = ramp_phase
            run_until(control_factory(done, ramp_phase, hold_s), record_every,
                      max_steps=50 * steps(max_disp / v_to) + steps(period + hold_s),
                      watch=watch)

        shear(0.0, v_slow, SLOW_RAMP,
              lambda r: r[3] >= 3.0 * peak_disp and (
                  past_the_peak(peak_disp) or r[3] >= MAX_SLOW_PHASE_PEAK_DISPS * peak_disp),
              MAX_SLOW_PHASE_PEAK_DISPS * peak_disp)
        slowdown = 0.5 * (v_slide + v_slow) * period
        shear(v_slow, v_slide, SLIDE_RAMP, lambda r: r[3] >= test.slide_m - slowdown,
              test.slide_m)
        shear(v_slide, v_slow, SLOWDOWN, lambda r: r[3] >= test.slide_m, slowdown,
              hold_s=test.residual_periods * period)
    watch.raise_if_tripped()
    curve = {k: np.array([r[j] for r in rows]) for j, k in enumerate(CURVE_COLUMNS)}
    prof = {k: np.array([p[k] for p in profiles]) for k in profiles[0]}
    result = {"curve": curve, "profiles": prof, "bin_centres_m": centres, "bin_edges_m": edges,
              "applied_profile_Pa": test.profile_Pa(centres), "particles": len(rock_ids),
              "top_row": len(top), "end_faces": [len(trailing), len(leading)],
              "bottom_layer": len(bottom), "bolt_balls": sum(len(b.ball_ids) for b in bolts),
              "contacts_arrived": turnover["arrived"], "contacts_ended": turnover["ended"],
              "steps": O.iter, "dt_s": O.dt, "wall_s": time.time() - started,
              "python_s_per_step": pim.python_seconds_per_step(),
              "period_s": period, "v_slow_m_per_s": v_slow, "v_slide_m_per_s": v_slide,
              "strength_area_m2": strength_area, "footprint_m": footprint,
              "footprint_over_width": (footprint[1] - footprint[0]) / test.block_width_m}
    result["summary"] = summarize(test, result)
    return result


def windows(test: NonuniformLoadTest, curve: dict) -> dict:
    """Boolean masks of the records of the static and sliding windows (module docstring)."""
    phase, time_s = curve["phase"], curve["time_s"]
    hold = phase == NORMAL_HOLD
    static = hold.copy()
    if hold.any():
        static &= time_s >= 0.5 * (time_s[hold].min() + time_s[hold].max())
    residual = phase == RESIDUAL
    if residual.any():
        residual &= time_s >= time_s[residual][0] + test.residual_settle_periods \
            * test.loading_period_s
    return {"static": static, "sliding": residual}


def _moving_mean(x: np.ndarray, n: int) -> np.ndarray:
    n = max(1, min(int(n), len(x)))
    c = np.cumsum(np.concatenate([[0.0], x]))
    return (c[n:] - c[:-n]) / n


def _rms(x) -> float:
    return float(np.sqrt(np.mean(np.square(x))))


def profile_moment_Nm(test: NonuniformLoadTest) -> float:
    """|First moment| (N m) of the target profile about the block's middle: the scale of a
    tilt of the distribution."""
    w = test.block_width_m
    return abs(test.trailing_stress_Pa - test.leading_stress_Pa) * w ** 2 / 12.0 \
        * test.slab_thickness_m


def summarize(test: NonuniformLoadTest, result: dict) -> dict:
    """The read-outs of one run (module docstring), and the windows' mean profiles (Pa)
    under "profiles"."""
    curve, prof = result["curve"], result["profiles"]
    win = windows(test, curve)
    centres = result["bin_centres_m"]
    mu, c = test.interface.friction_coefficient, test.interface.cohesion_Pa
    p_mean, tau_mean = test.mean_stress_Pa, test.mean_strength_Pa
    x_c = centres - centres.mean()
    arrival = test.arrival_bin()
    out, means = {}, {}
    for name, mask in win.items():
        if not mask.any():
            continue
        m = {k: v[mask].mean(axis=0) for k, v in prof.items()}
        m["sigma_applied"] = np.asarray(result["applied_profile_Pa"], float)
        means[name] = m
        sig_e = m["sigma_expected"]
        for side in ("rock", "law"):
            sig = m[f"sigma_{side}"]
            out[f"{name}_normal_rms_error_{side}"] = _rms(sig - sig_e) / p_mean
            out[f"{name}_normal_gradient_over_expected_{side}"] = float(
                np.polyfit(x_c, sig, 1)[0] / np.polyfit(x_c, sig_e, 1)[0])
            out[f"{name}_arrival_bin_normal_over_expected_{side}"] = float(
                sig[arrival] / sig_e[arrival])
        out[f"{name}_expected_minus_applied_mean_over_mean"] = float(
            np.mean(sig_e - m["sigma_applied"]) / p_mean)
        rows = {k: v[mask].mean() for k, v in curve.items()}
        n_e = rows["expected_normal_N"]
        out[f"{name}_rock_normal_over_expected"] = rows["rock_normal_N"] / n_e
        out[f"{name}_law_normal_over_expected"] = rows["law_normal_N"] / n_e
        out[f"{name}_moment_error_over_profile_moment"] = (
            rows["rock_moment_Nm"] - rows["expected_moment_Nm"]) / profile_moment_Nm(test)
        if name == "sliding":
            tau_e = mu * sig_e + c
            for side in ("rock", "law"):
                out[f"sliding_shear_rms_error_{side}"] = _rms(m[f"tau_{side}"] - tau_e) / tau_mean
                out[f"sliding_arrival_bin_shear_over_expected_{side}"] = float(
                    m[f"tau_{side}"][arrival] / tau_e[arrival])
            # Local Coulomb: the law's shear against its own normal stress, bin by bin.
            out["sliding_local_coulomb_rms_error_law"] = _rms(
                m["tau_law"] - (mu * m["sigma_law"] + c)) / tau_mean
            expected_t = mu * n_e + c * result["strength_area_m2"]
            out["sliding_strength_over_expected"] = rows["drive_force_N"] / expected_t
            out["sliding_rock_shear_over_drive"] = rows["rock_shear_N"] / rows["drive_force_N"]
            out["sliding_law_shear_over_drive"] = rows["law_shear_N"] / rows["drive_force_N"]
            out["sliding_moment_error_over_centre_lever"] = (
                rows["expected_moment_Nm"] - rows["rock_moment_Nm"]) \
                / rows["centre_lever_moment_Nm"]
    if win["sliding"].any():
        phase = curve["phase"]
        expected_t = mu * curve["expected_normal_N"] + c * result["strength_area_m2"]
        ratio = curve["drive_force_N"] / np.where(expected_t > 0, expected_t, np.nan)
        slow = (phase == SLOW) | (phase == SLOW_RAMP)
        record_s = float(np.median(np.diff(curve["time_s"])))
        smoothed = _moving_mean(ratio[slow], round(test.peak_smoothing_periods
                                                    * test.loading_period_s / record_s))
        out["peak_over_expected"] = float(np.nanmax(smoothed))
        slide = phase == SLIDE
        if slide.sum() > 2:
            out["slide_strength_over_expected"] = float(np.mean(ratio[slide]))
            out["slide_shear_fluctuation"] = float(np.std(ratio[slide]) / np.mean(ratio[slide]))
        out["contacts_arrived"] = result["contacts_arrived"]
        out["contacts_ended"] = result["contacts_ended"]
    out["profiles"] = means
    return out
