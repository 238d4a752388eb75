"""Laboratory tests of a bonded 2D specimen in YADE: uniaxial and biaxial compression,
direct tension, and what is read from them (UCS, E50, Poisson's ratio, Mohr-Coulomb c and
phi, tensile strength).

Set-up (one function, ``run_test``, for every test; a test is a ``LoadingSpec``)
  * The specimen is a bonded packing (``rock``) of a width x height rectangle.
  * Platens: the particles of the top and bottom rows (lowest point within half a mean
    diameter of the boundary) are the platens. Their y velocity is prescribed (equal and
    opposite, ramped up over ``ramp_fraction`` of the expected loading, because an abrupt
    start sends a stress wave), their rotation is blocked, their x motion is free:
    smooth (frictionless) platens, so the test measures the material, not end friction.
  * Confinement (biaxial): a flexible membrane of constant forces. Each side is cut into
    bins one mean diameter high; the outermost particle of each bin carries
    ``confining_stress * bin_height * t`` along the inward normal (a YADE permanent
    force), so the side load is exactly ``confining_stress * height * t`` and follows the
    side as it bulges. The confinement is ramped on with the platens held, then held
    until the specimen is at rest, then the axial loading starts.
  * Measurement every ``record_every_steps``: axial strain from the platen separation
    (compression positive), axial stress ``conventions.stress_on_boundary`` of the mean
    of the platen reactions over the initial width (compression positive), lateral strain
    from the mean x of the membrane particles of the middle half of the height
    (expansion positive).
  * Stop: when the stress gained since loading began has fallen below ``stop_fraction``
    of its largest value, or at ``max_strain``.
Slab thickness ``t`` is the packing's mean diameter (``conventions``).

Read-outs
  * UCS / peak stress: the largest axial stress averaged over a centred window of
    ``peak_window`` (2%) of the expected peak strain (``quasi_static_peak``: a failure
    event's one-record ring of the platen force is not strength); tensile strength for a
    tension test. The raw largest value is kept as ``raw_peak_stress_Pa``.
  * E50 (Pa): slope of stress vs axial strain over 40-60% of the peak, pre-peak (the
    tangent modulus at 50% of peak, ISRM). Poisson's ratio: lateral over axial strain
    increments over the same range.
  * Mohr-Coulomb (``mohr_coulomb_fit``): least squares of sigma_1 = A + B sigma_3 over the
    peaks, B = (1 + sin phi) / (1 - sin phi), A = 2 c cos phi / (1 - sin phi).
Quasi-static loading is shown, not assumed: ``rate_check`` repeats a test at half the
rate and reports the change of peak stress.
"""
from __future__ import annotations

import dataclasses
import math
import time
from dataclasses import dataclass, field

import numpy as np

from ..common import conventions

from . import bonding as rock

from ..common import scene
from ..common.validation import require_at_least, require_non_negative, require_positive


_RECORD = None
"""The running test's recorder, called by its PyRunner (which takes a command string)."""


@dataclass(frozen=True)
class LoadingSpec:
    """One laboratory test.

    kind: "compression" (uniaxial if confining_stress_Pa is 0, else biaxial) or "tension".
    strain_per_step (-): axial strain increment per time step at full rate.
    confining_stress_Pa (Pa): lateral stress of the membrane (compression only).
    max_strain (-): cap of the axial strain.
    stop_fraction (-): stop once the stress falls below this fraction of its peak.
    damping (-): NewtonIntegrator local damping (quasi-static test).
    timestep_safety (-): O.dt over the P-wave critical time step.
    record_every_steps (-): steps between records.
    ramp_fraction (-): fraction of ``expected_peak_strain`` over which the rate ramps up.
    expected_peak_strain (-): rough peak strain; sets the ramp and the confinement hold.
    peak_window (-): the strength is the peak of the stress averaged over a centred axial
        strain window of ``peak_window * expected_peak_strain`` (``quasi_static_peak``).
    """
    kind: str = "compression"
    strain_per_step: float = 5e-8
    confining_stress_Pa: float = 0.0
    max_strain: float = 0.02
    stop_fraction: float = 0.8
    damping: float = 0.4
    timestep_safety: float = 0.5
    record_every_steps: int = 50
    ramp_fraction: float = 0.1
    expected_peak_strain: float = 2e-3
    peak_window: float = 0.02

    def __post_init__(self):
        if self.kind not in ("compression", "tension"):
            raise ValueError(f"kind must be 'compression' or 'tension', got {self.kind!r}")
        require_positive("strain_per_step", self.strain_per_step, "(-/step)")
        require_non_negative("confining_stress_Pa", self.confining_stress_Pa, "Pa")
        if self.kind == "tension" and self.confining_stress_Pa:
            raise ValueError("confining_stress_Pa must be 0 Pa in a tension test")
        require_positive("max_strain", self.max_strain, "(-)")
        s = require_positive("stop_fraction", self.stop_fraction, "(-)")
        if s >= 1:
            raise ValueError(f"stop_fraction must be < 1 (-), got {s}")
        require_non_negative("damping", self.damping, "(-)")
        require_positive("timestep_safety", self.timestep_safety, "(-)")
        require_at_least("record_every_steps", self.record_every_steps, 1, "(steps)")
        require_non_negative("ramp_fraction", self.ramp_fraction, "(-)")
        require_positive("expected_peak_strain", self.expected_peak_strain, "(-)")
        pw = require_non_negative("peak_window", self.peak_window, "(-)")
        if pw >= 0.5:
            raise ValueError(f"peak_window must be < 0.5 (-, of the expected peak strain), "
                             f"got {self.peak_window!r}")

    def replace(self, **changes) -> "LoadingSpec":
        return dataclasses.replace(self, **changes)


@dataclass
class TestResult:
    """Curves (axial strain, axial stress in Pa, lateral strain) and read-outs of a test."""
    loading: LoadingSpec
    strain_axial: np.ndarray
    stress_axial_Pa: np.ndarray
    strain_lateral: np.ndarray
    peak_stress_Pa: float
    strain_at_peak: float
    youngs_modulus_Pa: float
    poissons_ratio: float
    particles: int
    contacts: int
    steps: int
    wall_s: float
    timestep_s: float
    cost: dict = field(default_factory=dict)
    raw_peak_stress_Pa: float = float("nan")
    """The largest recorded stress (Pa), transients included; peak_stress_Pa is the
    window-averaged one (``quasi_static_peak``)."""

    @property
    def strain_rate_per_s(self) -> float:
        return self.loading.strain_per_step / self.timestep_s

    def summary(self) -> dict:
        return dict(kind=self.loading.kind, confining_stress_Pa=self.loading.confining_stress_Pa,
                    strain_per_step=self.loading.strain_per_step,
                    strain_rate_per_s=self.strain_rate_per_s,
                    peak_stress_Pa=self.peak_stress_Pa,
                    raw_peak_stress_Pa=self.raw_peak_stress_Pa,
                    strain_at_peak=self.strain_at_peak,
                    youngs_modulus_Pa=self.youngs_modulus_Pa,
                    poissons_ratio=self.poissons_ratio, particles=self.particles,
                    contacts=self.contacts, steps=self.steps, wall_s=self.wall_s)


def _boundary_sets(packing):
    """Platen rows (bottom, top) and membrane particles (left, right) as index arrays."""
    c, r = packing.centres_m, packing.radii_m
    w, h = packing.spec.width_m, packing.spec.height_m
    band = 0.5 * packing.mean_diameter_m
    bottom = np.flatnonzero(c[:, 1] - r < band)
    top = np.flatnonzero(c[:, 1] + r > h - band)
    nbins = max(1, int(round(h / packing.mean_diameter_m)))
    bins = np.minimum((c[:, 1] / h * nbins).astype(int), nbins - 1)
    left, right = [], []
    for k in range(nbins):
        members = np.flatnonzero(bins == k)
        if members.size:
            left.append(members[np.argmin(c[members, 0] - r[members])])
            right.append(members[np.argmax(c[members, 0] + r[members])])
    return bottom, top, np.array(left), np.array(right), h / nbins


def _build_scene(packing, cpm, loading):
    from yade import O
    O.reset()
    ids = rock.add_bonded_rock(packing, cpm)
    O.engines = scene.planar_engines(
        interaction_radius_factor=rock.bonding_radius_factor(packing), damping=loading.damping)
    rock.bond_and_set_timestep(None, loading.timestep_safety)
    return ids


def run_test(packing, cpm, loading: LoadingSpec) -> TestResult:
    """Run one laboratory test on a fresh YADE scene (module docstring)."""
    from yade import O, Vector3, wrapper as w
    t0 = time.time()
    ids = _build_scene(packing, cpm, loading)
    contacts = sum(1 for i in O.interactions if i.isReal)
    bottom, top, left, right, bin_h = _boundary_sets(packing)
    t = conventions.slab_thickness_m(packing.mean_diameter_m)
    width = packing.spec.width_m
    b = [O.bodies[i] for i in ids]            # cached references: halves the read cost
    bot_b, top_b = [b[i] for i in bottom], [b[i] for i in top]
    for body in bot_b + top_b:
        body.state.blockedDOFs = "yzXYZ"
    h_mid = packing.spec.height_m
    mid = lambda idx: [b[i] for i in idx if 0.25 * h_mid <= packing.centres_m[i, 1] <= 0.75 * h_mid]
    left_mid, right_mid = mid(left), mid(right)

    def separation():
        return (np.mean([x.state.pos[1] for x in top_b])
                - np.mean([x.state.pos[1] for x in bot_b]))

    def lateral_width():
        return (np.mean([x.state.pos[0] for x in right_mid])
                - np.mean([x.state.pos[0] for x in left_mid]))

    def axial_stress():
        f_top = sum(O.forces.f(x.id)[1] for x in top_b)
        f_bot = sum(O.forces.f(x.id)[1] for x in bot_b)
        return conventions.stress_on_boundary(0.5 * (f_top - f_bot), width, t)

    def set_platen_speed(v):
        for x in top_b:
            x.state.vel = Vector3(x.state.vel[0], -0.5 * v, 0)
        for x in bot_b:
            x.state.vel = Vector3(x.state.vel[0], 0.5 * v, 0)

    chunk = loading.record_every_steps
    sigma3 = loading.confining_stress_Pa
    if sigma3 > 0:
        # Ramp the membrane on in 10 increments over the loading's ramp, then hold as long.
        hold = max(chunk, int(loading.ramp_fraction * loading.expected_peak_strain
                              / loading.strain_per_step))
        for k in range(1, 11):
            f = sigma3 * bin_h * t * k / 10
            for i in left:
                O.forces.setPermF(int(ids[i]), Vector3(f, 0, 0))
            for i in right:
                O.forces.setPermF(int(ids[i]), Vector3(-f, 0, 0))
            O.run(max(1, hold // 10), True)
        O.run(hold, True)
    sep0, lat0 = separation(), lateral_width()
    stress0 = axial_stress()
    sign = 1.0 if loading.kind == "compression" else -1.0   # tension: platens move apart
    # Platen speed (m/s) at full rate: strain per step times separation over dt.
    v_full = loading.strain_per_step * sep0 / O.dt
    ramp_steps = max(1, int(loading.ramp_fraction * loading.expected_peak_strain
                            / loading.strain_per_step))
    eps_a, sig_a, eps_l = [0.0], [stress0 * sign], [0.0]
    smooth = [stress0 * sign]          # trailing window means, for the stop criterion only
    window = loading.peak_window * loading.expected_peak_strain
    start_iter = O.iter

    def record():
        # Called by a PyRunner every `chunk` steps: one O.run per record would cost
        # about 25 ms of thread start-up each.
        steps = O.iter - start_iter
        e = sign * (sep0 - separation()) / sep0
        s = sign * axial_stress()
        eps_a.append(e)
        sig_a.append(s)
        eps_l.append(sign * (lateral_width() - lat0) / lat0)
        k = len(eps_a) - 1
        while k > 0 and eps_a[k - 1] >= e - window:
            k -= 1
        smooth.append(float(np.mean(sig_a[k:])))
        # Softening is judged on the stress gained since loading began (a biaxial test
        # starts from the axial stress its confinement induced), and only after the ramp;
        # on the window means, so that a one-record transient does not stop the test.
        rise = max(smooth) - smooth[0]
        softened = rise > 0 and smooth[-1] - smooth[0] < loading.stop_fraction * rise
        if (softened and steps > ramp_steps) or e > loading.max_strain:
            stopped["done"] = True
            O.pause()
            return
        set_platen_speed(sign * v_full * min(1.0, (steps + 0.5 * chunk) / ramp_steps))

    global _RECORD
    _RECORD = record
    stopped = {"done": False}
    set_platen_speed(sign * v_full * min(1.0, 0.5 * chunk / ramp_steps))
    O.engines = O.engines + [w.PyRunner(
        command="import yade_scripts.rock.labtests as _lt; _lt._RECORD()", iterPeriod=chunk,
        label="lab_recorder")]
    # Bounded: twice the steps to max_strain at the full rate, plus the ramp.
    bound = int(2 * loading.max_strain / loading.strain_per_step) + ramp_steps + chunk
    O.run(bound, True)
    _RECORD = None
    if not stopped["done"]:
        raise RuntimeError(
            f"{loading.kind} test did not reach its end (softening or max_strain "
            f"{loading.max_strain:g} (-)) within {bound} steps: check strain_per_step "
            f"{loading.strain_per_step:g} (-/step)")
    wall = time.time() - t0
    eps_a, sig_a, eps_l = map(np.asarray, (eps_a, sig_a, eps_l))
    k_peak, peak = quasi_static_peak(eps_a, sig_a, window)
    e50, nu = _modulus_and_poisson(eps_a[:k_peak + 1], sig_a[:k_peak + 1], eps_l[:k_peak + 1])
    total_steps = O.iter
    result = TestResult(loading, eps_a, sig_a, eps_l, peak, float(eps_a[k_peak]),
                        e50, nu, len(ids), contacts, int(total_steps), wall, float(O.dt),
                        raw_peak_stress_Pa=float(sig_a.max()))
    O.reset()
    return result


def quasi_static_peak(eps_a, sig_a, window_strain: float):
    """(index, value Pa) of the peak of the stress averaged over a centred window of
    axial strain ``window_strain`` (-); 0 gives the raw peak.

    Why: when a shear band or a column of particles fails suddenly, the released strain
    energy makes the platen reaction ring for a few records (a one-record jump of 20% was
    measured in a confined rock test, absent at half the rate). That transient is inertia,
    not strength. A window of a few per cent of the peak strain removes it; on smooth
    curves it lowers the peak by 0.04-0.2% (compression) and 0.6-0.8% (the sharper
    tension peaks), measured on the calibration's concrete tests (tests.csv)."""
    require_non_negative("window_strain", window_strain, "(-)")
    eps_a, sig_a = np.asarray(eps_a, float), np.asarray(sig_a, float)
    if sig_a.size == 0:
        raise ValueError("quasi_static_peak needs a non-empty curve (Pa)")
    if window_strain == 0:
        k = int(np.argmax(sig_a))
        return k, float(sig_a[k])
    half = 0.5 * window_strain
    means = np.array([sig_a[np.abs(eps_a - e) <= half].mean() for e in eps_a])
    k = int(np.argmax(means))
    return k, float(means[k])


def _modulus_and_poisson(eps_a, sig_a, eps_l):
    """Tangent E and Poisson's ratio over 40-60% of the peak, on the pre-peak curve."""
    peak = sig_a[-1] if sig_a.size else 0.0
    base = sig_a[0]
    # The range is of the stress increase since loading began (a biaxial test starts at
    # the stress its confinement induced).
    rise = peak - base
    sel = (sig_a >= base + 0.4 * rise) & (sig_a <= base + 0.6 * rise)
    if sel.sum() < 3:
        return float("nan"), float("nan")
    e = np.polyfit(eps_a[sel], sig_a[sel], 1)[0]
    nu = np.polyfit(eps_a[sel], eps_l[sel], 1)[0]
    return float(e), float(nu)


def mohr_coulomb_fit(sigma3_Pa, sigma1_Pa):
    """(cohesion Pa, friction angle deg) of sigma_1 = A + B sigma_3 fitted to the peaks."""
    s3, s1 = np.asarray(sigma3_Pa, float), np.asarray(sigma1_Pa, float)
    if s3.size < 2 or np.ptp(s3) == 0:
        raise ValueError("mohr_coulomb_fit needs >= 2 distinct confining stresses (Pa)")
    slope, intercept = np.polyfit(s3, s1, 1)
    if slope <= 1:
        raise ValueError(
            f"mohr_coulomb_fit: the peaks do not rise with the confinement (slope "
            f"d sigma_1 / d sigma_3 = {slope:.4g} (-), at most 1): no friction angle; peaks "
            f"{list(np.round(s1))} Pa at confining stresses {list(s3)} Pa")
    sin_phi = (slope - 1) / (slope + 1)
    phi = math.asin(sin_phi)
    c = intercept * (1 - sin_phi) / (2 * math.cos(phi))
    return float(c), math.degrees(phi)


def ucs_from_mohr_coulomb(cohesion_Pa: float, friction_angle_deg: float) -> float:
    """UCS (Pa) = 2 c cos(phi) / (1 - sin(phi))."""
    phi = math.radians(friction_angle_deg)
    return 2 * cohesion_Pa * math.cos(phi) / (1 - math.sin(phi))


def half_rate(loading: LoadingSpec) -> LoadingSpec:
    """The same test at half the loading rate."""
    return loading.replace(strain_per_step=0.5 * loading.strain_per_step)


def rate_check(packing, cpm, loading: LoadingSpec, base: TestResult | None = None,
               half: TestResult | None = None) -> dict:
    """Peak stress at the given rate and at half of it; relative change (-). base, half:
    those tests if already run (they are deterministic)."""
    base = base or run_test(packing, cpm, loading)
    half = half or run_test(packing, cpm, half_rate(loading))
    return dict(kind=loading.kind, confining_stress_Pa=loading.confining_stress_Pa,
                strain_per_step=loading.strain_per_step, peak_Pa=base.peak_stress_Pa,
                peak_half_rate_Pa=half.peak_stress_Pa,
                rel_change=abs(half.peak_stress_Pa / base.peak_stress_Pa - 1),
                wall_s=base.wall_s + half.wall_s, half=half, base=base)


def mean_rate_check(packings, cpm, loading: LoadingSpec, bases=None, halves=None) -> dict:
    """``rate_check`` of the mean peak over several packings (seeds), the quantity a
    calibration meets. One brittle packing's peak can jump by a few per cent under any
    perturbation, the rate included, as its crack path changes; the largest change of a
    single packing is reported beside the mean's (``max_single_packing_change``)."""
    bases = list(bases) if bases is not None else [None] * len(packings)
    halves = list(halves) if halves is not None else [None] * len(packings)
    checks = [rate_check(p, cpm, loading, base=b, half=h)
              for p, b, h in zip(packings, bases, halves)]
    peak = float(np.mean([c["peak_Pa"] for c in checks]))
    half = float(np.mean([c["peak_half_rate_Pa"] for c in checks]))
    return dict(kind=loading.kind, confining_stress_Pa=loading.confining_stress_Pa,
                strain_per_step=loading.strain_per_step, packings=len(checks), peak_Pa=peak,
                peak_half_rate_Pa=half, rel_change=abs(half / peak - 1),
                max_single_packing_change=max(c["rel_change"] for c in checks),
                wall_s=sum(c["wall_s"] for c in checks), checks=checks)


def lab_specimen(mean_diameter_m: float, size_ratio: float, *, width_particles: float = 20,
                 aspect: float = 2.0, seed: int = 1):
    """SpecimenSpec of a laboratory specimen ``width_particles`` mean diameters wide and
    ``aspect`` times as high (m); the size is chosen by ``studies/rock/specimen_size.py``."""
    require_positive("width_particles", width_particles, "(mean diameters)")
    require_positive("aspect", aspect, "(-, height/width)")
    from .specimen import SpecimenSpec
    w = width_particles * mean_diameter_m
    return SpecimenSpec(width_m=w, height_m=aspect * w, mean_diameter_m=mean_diameter_m,
                        size_ratio=size_ratio, seed=seed)


def quasi_static_loading(expected_peak_strain: float, steps_to_peak: int = 15000,
                         **changes) -> LoadingSpec:
    """LoadingSpec whose rate reaches ``expected_peak_strain`` in about ``steps_to_peak``
    steps: the rate scales with the material's peak strain, so one step budget (checked
    by ``rate_check``) serves every material."""
    require_positive("expected_peak_strain", expected_peak_strain, "(-)")
    require_at_least("steps_to_peak", steps_to_peak, 100, "(steps)")
    base = dict(strain_per_step=expected_peak_strain / steps_to_peak,
                expected_peak_strain=expected_peak_strain,
                max_strain=6.0 * expected_peak_strain)
    base.update(changes)
    return LoadingSpec(**base)
