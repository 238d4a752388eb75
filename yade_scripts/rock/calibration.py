"""The calibration's machinery (issue 3): the materials' cases (targets, particle size,
start rule), the search over CPM micro-parameters, the evaluation of a candidate by
biaxial tests at 3 packing seeds, and the files it writes.

The method (targets and where they come from, specimens, the search, its stop rule, the
files) is written once, in the study that runs it: ``studies/rock/calibrate.py``
(``make calibrate``).
"""
from __future__ import annotations

import csv
import dataclasses
import hashlib
import json
import math
from dataclasses import dataclass

import numpy as np

from ..common.atomic_write import write_csv
from ..common.provenance import REPO
from . import labtests
from . import parallel_tests
from .materials import CpmParams, PROPERTY_UNITS, load_material
from .specimen import GENERATOR_VERSION, generate_packing

OUT_DIR = REPO / "results" / "calibration"
TOLERANCE = 0.03
"""Stop when every searched property is within 3% (inside the issue's 5%, leaving room
for the scatter between the search and the report)."""
MAX_ITERATIONS = 14
PROCESSES = 1
"""Tests of one evaluation run side by side in this many YADE processes
(``parallel_tests``; 1: in this process). The calibration study sets 2."""
ENVELOPE_TOLERANCE = 0.10
"""Largest error of a mean biaxial peak against the target Mohr-Coulomb line, for a
material with c and phi targets (issue 10: every point within 10% over 0-3 MPa)."""
BIAXIAL_STRAIN_WINDOW = 4.0
"""A biaxial test's strength is its peak up to this many times the UCS test's peak strain:
confined rock with a high contact friction hardens slowly and its stress rises and drops
(stick-slip) at large strain, where a peak would measure the end of the test."""
WIDTH_PARTICLES = 30
"""Specimen width of every calibration (mean diameters; height twice the width): the
smallest whose mean UCS over five seeds is within 2% of the widest tested
(``studies/rock/specimen_size.py``): concrete_shear -0.3% of 60 diameters (20: -8.0%),
tunnel_rock +1.6% of 40 (20: -4.2%; seeds 1-3 alone: 20 -> 30 +10.4%)."""


def steps_for_width(steps_to_peak: int, from_width: float, to_width: float) -> int:
    """A step budget measured at one specimen width carried to another: a stress wave
    needs proportionally more steps to cross a wider specimen."""
    return round(steps_to_peak * to_width / from_width)


CONCRETE_STEPS_TO_PEAK = steps_for_width(15000, 20, WIDTH_PARTICLES)
"""The concretes' uniaxial tests (tension: ``TENSION_RATE_FACTOR`` times slower). 15,000
steps kept 20-wide specimens rate-independent to 0.8-1.1%, but left 30-wide ones at
1.6-1.9% (seed 1), hence 22,500 at 30 wide. Their biaxial tests run slower
(``Case.confined_steps_to_peak``):
concrete_shear at STEPS_TO_PEAK, concrete_pullout at twice it. Halving the rate moved the
biaxial peaks (damping 0.7) by 3.6% and 4.1% at 15,000 steps, 0.36% and 2.2% at 30,000,
concrete_pullout's by 0.27% at 60,000."""
RIDGE = 0.01
"""Weight of the prior Jacobian: about that of one extra evaluation 0.1 away in log knob."""
MAX_LOG_STEP = 0.5
CONFINED_DAMPING = 0.7
"""NewtonIntegrator local damping of the biaxial tests (PFC's default 0.7; the uniaxial and
tension tests keep LoadingSpec's 0.4). A biaxial test goes on to 4 times the UCS peak
strain, past slips that release strain energy. Measured on the earlier calibrated
parameters, seed 1, halving the rate: concrete_shear at 4 MPa moved 2.3% at 0.4, 0.6% at
0.7; tunnel_rock at 192 kPa 5.7% at 0.4 (raw peak; 0.18% window-averaged), 0.12% at 0.7."""
SPREAD_SEEDS = (1, 2, 3)
"""Packing seeds of the seed-spread report (seed_spread.csv)."""
STEPS_TO_PEAK = 30000
"""Loading rate: the expected peak strain is reached in this many steps (15,000 left the
rock's flat-topped UCS peak 3.9% rate-dependent)."""
TENSION_RATE_FACTOR = 2
"""Tension tests run this many times slower than the UCS test of their material. Measured
on seed 1 (tensile strength, steps to the UCS peak strain): tunnel_rock 80.1, 76.3, 75.0
kPa at 30,000, 60,000, 120,000; concrete_shear 10.31, 10.04, 9.84 MPa at 15,000, 30,000,
60,000 (30-wide): the tensile peak keeps falling by about 2% per halving at the UCS rate."""


def aci_318_modulus_Pa(fc_Pa: float) -> float:
    """ACI 318-19 19.2.2.1(b): E_c = 4700 sqrt(f'c) MPa (normalweight concrete)."""
    return 4700.0 * math.sqrt(fc_Pa / 1e6) * 1e6


CONCRETE_POISSON = 0.2
"""Poisson's ratio of uncracked concrete, EN 1992-1-1:2004 3.1.3(4); a target added to the
issue's two so that ks/kn is set by data rather than by choice."""


@dataclass(frozen=True)
class Case:
    """One material to calibrate.

    mean_diameter_m (m), size_ratio (-): particle size of the study that uses it.
    start: CPM parameters the search starts from.
    targets: {property: value} in materials.PROPERTY_UNITS.
    confining_Pa: confining stresses (Pa) of the biaxial tests.
    calibrate_mohr_coulomb: whether the biaxial tests are part of each evaluation.
    search: the properties the search drives (default: the targets).
    """
    name: str
    description: str
    mean_diameter_m: float
    size_ratio: float
    start: CpmParams
    targets: dict
    confining_Pa: tuple
    calibrate_mohr_coulomb: bool = False
    search: tuple = ()
    steps_to_peak: int = STEPS_TO_PEAK
    width_particles: float = WIDTH_PARTICLES
    confined_steps_to_peak: int = STEPS_TO_PEAK
    """Rate of the biaxial tests: the UCS peak strain in this many steps."""
    seeds: tuple = (1,)
    """Packing seeds the uniaxial targets (UCS, E, nu) are met on, as their mean."""
    mohr_coulomb_on_all_seeds: bool = False
    """Whether the biaxial tests run on every seed (c and phi from the mean peaks) or on
    the first only (their cost, for a material without c and phi targets)."""
    confined_strain_rule: str = "ucs_peak"
    """How a biaxial test's expected peak strain is set: "ucs_peak", the UCS test's peak
    strain of the same seed (a window of BIAXIAL_STRAIN_WINDOW times it); "target",
    1.5 (sigma_1,target - sigma_3) / E_target, which grows with the confinement (a window
    of confined_strain_cap times it), for a material tested far above its UCS."""
    confined_strain_cap: float = BIAXIAL_STRAIN_WINDOW
    start_note: str = ""
    """Where ``start`` comes from (the start rule, ``start_params``)."""
    tolerances: dict = dataclasses.field(default_factory=dict)
    """Search tolerance of a target (relative), where it is not TOLERANCE."""

    def tolerance(self, prop: str) -> float:
        return self.tolerances.get(prop, TOLERANCE)

    @property
    def seed(self) -> int:
        return self.seeds[0]

    @property
    def mohr_coulomb_seeds(self) -> tuple:
        return self.seeds if self.mohr_coulomb_on_all_seeds else self.seeds[:1]

    def search_targets(self) -> dict:
        t = dict(self.targets)
        if "cohesion" in t:
            t["ucs"] = labtests.ucs_from_mohr_coulomb(t["cohesion"], t["friction_angle"])
            t["biaxial_strength_high"] = self.target_sigma1_Pa(max(self.confining_Pa))
        return {n: t[n] for n in (self.search or self.targets)}

    def expected_peak_strain(self) -> float:
        ucs = self.targets.get("ucs") or labtests.ucs_from_mohr_coulomb(
            self.targets["cohesion"], self.targets["friction_angle"])
        # CPM specimens peak at roughly 1.5 times the linear-elastic strain.
        return 1.5 * ucs / self.targets["youngs_modulus"]

    def loading(self, **changes) -> labtests.LoadingSpec:
        return labtests.quasi_static_loading(self.expected_peak_strain(), self.steps_to_peak,
                                             **changes)

    def tension_loading(self) -> labtests.LoadingSpec:
        return labtests.quasi_static_loading(self.expected_peak_strain(),
                                             TENSION_RATE_FACTOR * self.steps_to_peak,
                                             kind="tension")

    def target_sigma1_Pa(self, sigma3_Pa: float) -> float:
        """The target Mohr-Coulomb line at sigma3_Pa (Pa); needs c and phi targets."""
        c, phi = self.targets["cohesion"], self.targets["friction_angle"]
        s = math.sin(math.radians(phi))
        return labtests.ucs_from_mohr_coulomb(c, phi) + (1 + s) / (1 - s) * sigma3_Pa

    def confined_loading(self, sigma3_Pa: float,
                         ucs_peak_strain: float | None = None) -> labtests.LoadingSpec:
        """Biaxial test at sigma3_Pa (Pa): the rate of confined_steps_to_peak, the
        expected peak strain of ``confined_strain_rule``, CONFINED_DAMPING."""
        if self.confined_strain_rule == "target":
            expected = 1.5 * (self.target_sigma1_Pa(sigma3_Pa) - sigma3_Pa) / \
                self.targets["youngs_modulus"]
            return labtests.quasi_static_loading(expected, self.confined_steps_to_peak).replace(
                confining_stress_Pa=sigma3_Pa, max_strain=self.confined_strain_cap * expected,
                damping=CONFINED_DAMPING)
        return labtests.quasi_static_loading(
            self.expected_peak_strain(), self.confined_steps_to_peak).replace(
            confining_stress_Pa=sigma3_Pa, expected_peak_strain=ucs_peak_strain,
            max_strain=self.confined_strain_cap * ucs_peak_strain, damping=CONFINED_DAMPING)

    def protocol(self) -> dict:
        """Everything that decides what an evaluation measures, but not the parameters:
        a stored calibration made with another protocol is not a valid start."""
        return {"generator_version": GENERATOR_VERSION, "width_particles": self.width_particles,
                "mean_diameter_m": self.mean_diameter_m, "size_ratio": self.size_ratio,
                "seeds": list(self.seeds), "targets": self.targets,
                "confining_Pa": list(self.confining_Pa),
                "mohr_coulomb_seeds": list(self.mohr_coulomb_seeds),
                "steps_to_peak": self.steps_to_peak,
                "confined_steps_to_peak": self.confined_steps_to_peak,
                "confined_strain_rule": self.confined_strain_rule,
                "confined_strain_cap": self.confined_strain_cap,
                "confined_damping": CONFINED_DAMPING, "tension_rate_factor": TENSION_RATE_FACTOR,
                "peak_window": labtests.LoadingSpec().peak_window}

    def protocol_key(self) -> str:
        text = json.dumps(self.protocol(), sort_keys=True, default=float)
        return hashlib.sha256(text.encode()).hexdigest()[:16]

    def packing(self, seed: int | None = None):
        return generate_packing(labtests.lab_specimen(
            self.mean_diameter_m, self.size_ratio, width_particles=self.width_particles,
            seed=self.seed if seed is None else seed))

    def packings(self):
        return [self.packing(s) for s in self.seeds]


# The start rule (``start_params``): a stored calibration made with the case's protocol
# (``Case.protocol_key``, written into the material file) is where a new search starts;
# otherwise ``Case.start``, which each case states and explains (``start_note``), so that
# `make calibrate` repeats what was done on any machine.
CASES = {
    "concrete_pullout": Case(
        "concrete_pullout", "concrete of the pull-out block (Collins et al. 1989)",
        mean_diameter_m=0.0086, size_ratio=1.66,
        start=CpmParams(young_Pa=50053313281.448204, ks_over_kn=0.5557748938501467,
                        friction_angle_deg=38.7, sigma_t_Pa=20682982.601532932,
                        eps_crack_onset=0.00040844565827668805, rel_ductility=30,
                        density_kg_m3=2400),
        start_note="the calibration of 2026-12-13 (30 wide, seeds 1-3, packing generator 2)",
        targets={"ucs": 38e6, "youngs_modulus": aci_318_modulus_Pa(38e6),
                 "poissons_ratio": CONCRETE_POISSON},
        confining_Pa=(0.1 * 38e6, 0.25 * 38e6),
        steps_to_peak=CONCRETE_STEPS_TO_PEAK, seeds=SPREAD_SEEDS,
        # At 30,000 its 3.8 MPa biaxial peak moved by 2.23% when the rate was halved.
        confined_steps_to_peak=2 * STEPS_TO_PEAK),
    "concrete_shear": Case(
        "concrete_shear", "concrete of the direct-shear blocks (Spang 1988)",
        mean_diameter_m=0.004, size_ratio=1.66,
        start=CpmParams(young_Pa=51380111543.91323, ks_over_kn=0.5602560923305293,
                        friction_angle_deg=38.7, sigma_t_Pa=21546623.412882037,
                        eps_crack_onset=0.00041706570222257164, rel_ductility=30,
                        density_kg_m3=2400),
        start_note="the calibration of 2026-12-13 (30 wide, seeds 1-3, packing generator 2)",
        targets={"ucs": 40e6, "youngs_modulus": aci_318_modulus_Pa(40e6),
                 "poissons_ratio": CONCRETE_POISSON},
        confining_Pa=(0.1 * 40e6, 0.25 * 40e6),
        steps_to_peak=CONCRETE_STEPS_TO_PEAK, seeds=SPREAD_SEEDS),
    "tunnel_rock": Case(
        "tunnel_rock", "sandstone of the tunnel (design report: E, nu, c, phi)",
        mean_diameter_m=1.9, size_ratio=1.66,
        start=CpmParams(young_Pa=365149483.4448692, ks_over_kn=0.5009456261758362,
                        friction_angle_deg=55.72287320658138, sigma_t_Pa=310404.29603873024,
                        eps_crack_onset=0.0008722287301536743, rel_ductility=30,
                        density_kg_m3=2600),
        start_note=("the calibration of 2026-12-13 (c and phi over 0-384 kPa) with log knobs "
                    "biaxial_strength_high (contact friction) -0.7, poissons_ratio -0.45, "
                    "ucs (strength) +0.3: over 0.5-3 MPa that material read 18-28% above the "
                    "target line (results/calibration/tunnel_envelope_before_recalibration"
                    ".csv); the knobs come from the scoping evaluations of JACOBIAN_GUESS"),
        targets={"youngs_modulus": 200e6, "poissons_ratio": 0.21, "cohesion": 100e3,
                 "friction_angle": 35.0},
        # The tunnel's stresses: about 2.2 MPa vertical at 86 m, up to 3.3 MPa at 120 m.
        confining_Pa=(0.5e6, 1.0e6, 2.0e6, 3.0e6), calibrate_mohr_coulomb=True,
        seeds=SPREAD_SEEDS, mohr_coulomb_on_all_seeds=True,
        confined_strain_rule="target", confined_strain_cap=2.5,
        # The envelope's two ends drive the search (the fit's c over 0-3 MPa is an
        # intercept 0.4 MPa from points up to 14 MPa: seed scatter moves it by 20-30%);
        # c and phi of the fit are reported, and every point must lie within
        # ENVELOPE_TOLERANCE of the target line.
        search=("youngs_modulus", "poissons_ratio", "ucs", "biaxial_strength_high"),
        tolerances={"ucs": 0.05, "biaxial_strength_high": 0.05},
        # Uniaxial budget measured at 20 wide, carried to 30 (45,000). Biaxial tests to
        # 3 MPa: 30,000 steps to the expected peak left the 3 MPa peak 5% rate-dependent
        # (tunnel_envelope_before_recalibration_tests.csv, seed 1 at half the rate).
        steps_to_peak=steps_for_width(STEPS_TO_PEAK, 20, WIDTH_PARTICLES),
        confined_steps_to_peak=2 * STEPS_TO_PEAK),
}

# Knob of each target: how a multiplier m changes the CPM parameters.
KNOBS = {
    "youngs_modulus": lambda p, m: p.replace(young_Pa=p.young_Pa * m,
                                             eps_crack_onset=p.eps_crack_onset / m),
    "ucs": lambda p, m: p.replace(sigma_t_Pa=p.sigma_t_Pa * m,
                                  eps_crack_onset=p.eps_crack_onset * m),
    "cohesion": lambda p, m: p.replace(sigma_t_Pa=p.sigma_t_Pa * m,
                                       eps_crack_onset=p.eps_crack_onset * m),
    "poissons_ratio": lambda p, m: p.replace(ks_over_kn=p.ks_over_kn * m),
    "friction_angle": lambda p, m: p.replace(friction_angle_deg=math.degrees(
        math.atan(math.tan(math.radians(p.friction_angle_deg)) * m))),
}
KNOBS["biaxial_strength_high"] = KNOBS["friction_angle"]


# d log(property) / d log(knob) at the start; entries not listed are 0. Cross-effects of
# ks/kn from scoping runs at ks/kn 0.2-1.1 (E ~ (ks/kn)^0.3, strength ~ (ks/kn)^0.6); the
# friction entries from the affine model fitted to the first rock search (a higher
# contact friction raises phi and, at a given UCS, lowers c).
JACOBIAN_GUESS = {
    ("youngs_modulus", "poissons_ratio"): 0.3,
    ("ucs", "poissons_ratio"): 0.6,
    ("ucs", "friction_angle"): 0.2,
    ("cohesion", "poissons_ratio"): 0.5,
    ("cohesion", "friction_angle"): -0.45,
    ("friction_angle", "poissons_ratio"): -0.3,
    ("friction_angle", "cohesion"): 0.15,
}
JACOBIAN_DIAGONAL = {"youngs_modulus": 1.0, "ucs": 1.0, "cohesion": 1.3,
                     "poissons_ratio": -1.0, "friction_angle": 0.8,
                     "biaxial_strength_high": 0.3}
# The rock's envelope over 0-3 MPa, driven by its two ends (UCS and the strength at 3 MPa):
# scoping evaluations on 10-wide specimens, seeds 1-2, contact friction 71 / 61 / 47 deg
# (log knob 0, -0.5, -1.0) and strength knob +0.3: the friction knob moves the 3 MPa
# strength by 0.16-0.42 per log unit, the UCS hardly (< 0.05), E by -0.2 and nu by +0.67;
# the strength knob moves the 3 MPa strength by 0.17.
JACOBIAN_GUESS.update({
    ("biaxial_strength_high", "ucs"): 0.2,
    ("biaxial_strength_high", "poissons_ratio"): 0.5,
    ("ucs", "biaxial_strength_high"): 0.0,
    ("youngs_modulus", "biaxial_strength_high"): -0.2,
    ("poissons_ratio", "biaxial_strength_high"): 0.67,
})


def initial_jacobian(names):
    """Rows: properties (targets); columns: the knobs paired with them, same order."""
    return np.array([[JACOBIAN_DIAGONAL[p] if p == k else JACOBIAN_GUESS.get((p, k), 0.0)
                      for k in names] for p in names])


def apply_knobs(start: CpmParams, log_m: dict) -> CpmParams:
    p = start
    for prop, x in log_m.items():
        p = KNOBS[prop](p, math.exp(x))
    return p


def start_params(case: Case, materials_dir=None):
    """The start rule: the stored calibration if it was made with this case's protocol
    (``Case.protocol_key``), else ``Case.start``; and which it is."""
    try:
        stored = load_material(case.name, materials_dir)
    except FileNotFoundError:
        stored = None
    if stored is not None and stored.provenance.get("parameters", {}).get(
            "protocol_key") == case.protocol_key():
        return stored.cpm, f"data/materials/{case.name}.json (protocol {case.protocol_key()})"
    return case.start, f"Case.start: {case.start_note or 'the case starting point'}"


def run_tests(jobs) -> list:
    """[(packing, cpm, loading)] run in PROCESSES processes (``parallel_tests``); in order."""
    if PROCESSES <= 1:
        return [labtests.run_test(p, c, lo) for p, c, lo in jobs]
    return parallel_tests.run_tests([(p.spec, c, lo) for p, c, lo in jobs], PROCESSES)


UCS_PROPERTIES = {"ucs": "peak_stress_Pa", "youngs_modulus": "youngs_modulus_Pa",
                  "poissons_ratio": "poissons_ratio"}


@dataclass
class Evaluation:
    """One evaluation of a parameter set: its properties (PROPERTY_UNITS) and the tests
    run for them, per packing seed (first the UCS test, then the biaxial tests)."""
    props: dict
    by_seed: dict
    mean_peaks: tuple = ()
    """(sigma_3, mean sigma_1) pairs (Pa) the Mohr-Coulomb fit went through, if any."""

    @property
    def tests(self):
        """The first seed's tests (curves, rate checks, regression data)."""
        return next(iter(self.by_seed.values()))

    @property
    def ucs_tests(self):
        return [t[0] for t in self.by_seed.values()]


def evaluate(case: Case, cpm: CpmParams, packings, *, mohr_coulomb: bool,
             done: Evaluation | None = None) -> Evaluation:
    """Properties of cpm on ``packings`` (one per seed of case.seeds). UCS, E and nu are
    means over the seeds. c and phi: a Mohr-Coulomb fit through the mean peak at each
    confining stress (UCS included) over ``case.mohr_coulomb_seeds``. done: an earlier
    evaluation of the same cpm whose tests are reused (the tests are deterministic)."""
    by_seed = {s: list(t) for s, t in (done.by_seed.items() if done else ())}
    mc_seeds = case.mohr_coulomb_seeds if mohr_coulomb else ()
    needs_confined = [(seed, packing) for seed, packing in zip(case.seeds, packings)
                      if seed in mc_seeds and len(by_seed.get(seed, ())) <= 1]
    # The UCS tests, and with them the biaxial tests that do not wait for their peak strain.
    jobs, where = [], []
    for seed, packing in zip(case.seeds, packings):
        if seed not in by_seed:
            jobs.append((packing, cpm, case.loading()))
            where.append(seed)
    target_rule = case.confined_strain_rule == "target"
    if target_rule:
        for seed, packing in needs_confined:
            for s3 in case.confining_Pa:
                jobs.append((packing, cpm, case.confined_loading(s3)))
                where.append((seed, s3))
    results = run_tests(jobs)
    confined = {}
    for w, r in zip(where, results):
        if isinstance(w, tuple):
            confined[w] = r
        else:
            by_seed[w] = [r]
    if not target_rule:
        jobs = [(packing, cpm, case.confined_loading(s3, by_seed[seed][0].strain_at_peak))
                for seed, packing in needs_confined for s3 in case.confining_Pa]
        for (seed, s3), r in zip([(seed, s3) for seed, _ in needs_confined
                                  for s3 in case.confining_Pa], run_tests(jobs)):
            confined[(seed, s3)] = r
    for seed, _ in needs_confined:
        by_seed[seed] = by_seed[seed][:1] + [confined[(seed, s3)] for s3 in case.confining_Pa]
    ucs_tests = [by_seed[s][0] for s in case.seeds]
    props = {k: float(np.mean([getattr(t, a) for t in ucs_tests]))
             for k, a in UCS_PROPERTIES.items()}
    if mohr_coulomb:
        sigma3 = [0.0, *case.confining_Pa]
        sigma1 = [float(np.mean([by_seed[s][i].peak_stress_Pa for s in mc_seeds]))
                  for i in range(len(sigma3))]
        props["cohesion"], props["friction_angle"] = labtests.mohr_coulomb_fit(sigma3, sigma1)
        props["biaxial_strength_high"] = sigma1[-1]
        return Evaluation(props, by_seed, tuple(zip(sigma3, sigma1)))
    return Evaluation(props, by_seed)


def fit_affine_model(xs, ys, jac_prior, ridge=RIDGE):
    """Affine model y = a + J x of the log properties over the evaluations so far:
    least squares over every evaluation, with each row of J pulled towards the prior
    (ridge) so that one or two evaluations, or nearly equal ones, cannot make it
    singular or let scatter pass for sensitivity."""
    xs, ys = np.atleast_2d(xs), np.atleast_2d(ys)
    n, m = xs.shape
    design = np.hstack([np.ones((n, 1)), xs])
    prior_rows = np.hstack([np.zeros((m, 1)), math.sqrt(ridge) * np.eye(m)])
    a = np.empty(m)
    jac = np.empty((m, m))
    for k in range(m):
        lhs = np.vstack([design, prior_rows])
        rhs = np.concatenate([ys[:, k], math.sqrt(ridge) * jac_prior[k]])
        coef = np.linalg.lstsq(lhs, rhs, rcond=None)[0]
        a[k], jac[k] = coef[0], coef[1:]
    return a, jac


def calibrate(case: Case, log_rows: list, history=(), start_log_knobs=None,
              max_iterations: int = MAX_ITERATIONS):
    """Successive affine-model search (module docstring) from ``start_params`` (the stored
    calibration if there is one); returns (cpm, its Evaluation, packings).
    history: earlier evaluations (x, y) of the same case and start, resumed."""
    packings = case.packings()
    base, _ = start_params(case)
    goal = case.search_targets()
    names = list(goal)
    target = np.log([goal[n] for n in names])
    jac0 = initial_jacobian(names)
    xs = [np.asarray(h[0], float) for h in history]
    ys = [np.asarray(h[1], float) for h in history]
    best = None
    x = (_next_point(xs, ys, jac0, target) if xs else
         np.array([(start_log_knobs or {}).get(n, 0.0) for n in names]))
    last = max_iterations
    if len(xs) >= max_iterations:
        # A resumed search with no iteration left: evaluate its best point once more,
        # for the curves and the report.
        x = xs[int(np.argmin([np.abs(y - target).max() for y in ys]))]
        last = len(xs) + 1
    for it in range(len(xs) + 1, last + 1):
        cpm = apply_knobs(base, dict(zip(names, x)))
        ev = evaluate(case, cpm, packings, mohr_coulomb=case.calibrate_mohr_coulomb)
        props = ev.props
        err = {n: props[n] / goal[n] - 1 for n in names}
        # Score: the worst error in units of its tolerance; the envelope joins when the
        # case has one (every mean biaxial peak within ENVELOPE_TOLERANCE of the line).
        envelope = envelope_errors(case, ev)
        worst = max([abs(e) / case.tolerance(n) for n, e in err.items()]
                    + [abs(e) / ENVELOPE_TOLERANCE for e in envelope.values()])
        log_rows.append(dict(material=case.name, iteration=it,
                             **{f"log_m_{n}": float(v) for n, v in zip(names, x)},
                             **{f"{n}": v for n, v in props.items()},
                             **{f"rel_error_{n}": err[n] for n in names},
                             **{f"envelope_error_{s3 / 1e6:g}MPa": e for s3, e in envelope.items()},
                             wall_s=sum(t.wall_s for ts in ev.by_seed.values() for t in ts)))
        write_csv(OUT_DIR / f".{case.name}_iterations_in_progress.csv", log_rows)
        print(case.name, "iteration", it, {n: f"{props[n]:.4g} ({err[n]:+.1%})" for n in names},
              {f"{s3 / 1e6:g} MPa": f"{e:+.1%}" for s3, e in envelope.items()}, flush=True)
        if best is None or worst < best[0]:
            best = (worst, cpm, ev)
        if worst < 1.0:
            break
        xs.append(x.copy())
        ys.append(np.log([max(props[n], 1e-30) for n in names]))
        x = _next_point(xs, ys, jac0, target)
    (OUT_DIR / f".{case.name}_iterations_in_progress.csv").unlink(missing_ok=True)
    return best[1], best[2], packings


def envelope_errors(case: Case, ev: Evaluation) -> dict:
    """{sigma_3 (Pa): mean biaxial peak over the target line - 1} of an evaluation, for a
    case with c and phi targets (else empty). The search drives c and phi of the fit; the
    shape of the envelope between its points is the model's, and this reports it."""
    if "cohesion" not in case.targets or not ev.mean_peaks:
        return {}
    return {s3: s1 / case.target_sigma1_Pa(s3) - 1 for s3, s1 in ev.mean_peaks if s3 > 0}


def _next_point(xs, ys, jac0, target):
    """Newton step of the affine model from the evaluation nearest the targets, at most
    MAX_LOG_STEP in any knob."""
    a, jac = fit_affine_model(xs, ys, jac0)
    x_new = np.linalg.lstsq(jac, target - a, rcond=None)[0]
    misfit = [np.abs(y - target).max() for y in ys]
    x_best = xs[int(np.argmin(misfit))]
    step = x_new - x_best
    return x_best + step / max(1.0, np.abs(step).max() / MAX_LOG_STEP)


def load_history(case: Case, path):
    """Evaluations (x, y) of an interrupted search, from its iterations file."""
    names = list(case.search_targets())
    with open(path) as f:
        rows = [r for r in csv.DictReader(f) if r["material"] == case.name]
    return [([float(r[f"log_m_{n}"]) for n in names], [math.log(float(r[n])) for n in names])
            for r in rows], rows


def report_tests(case: Case, cpm: CpmParams, packings, ev: Evaluation):
    """The full set of tests on the calibrated parameters and the rate checks; the
    search's best evaluation is reused (the tests are deterministic). Tension tests run on
    every seed (the tensile strength is their mean). Rate checks at half the rate: the UCS
    and tension tests on the mean of the seeds (``labtests.mean_rate_check``; what is
    calibrated), the biaxial test at the highest confinement on the mean of the seeds the
    biaxial tests ran on. Returns (props, the first seed's tests with its tension test,
    rate checks, the evaluation, the tension test of every seed)."""
    if not case.calibrate_mohr_coulomb:
        ev = evaluate(case, cpm, packings, mohr_coulomb=True, done=ev)
    props, tests = dict(ev.props), list(ev.tests)
    mc = [(p, ev.by_seed[s][-1]) for s, p in zip(case.seeds, packings)
          if s in case.mohr_coulomb_seeds]
    confined_loading = mc[0][1].loading
    # One batch: tension on every seed, then every half-rate test.
    jobs = ([(p, cpm, case.tension_loading()) for p in packings]
            + [(p, cpm, labtests.half_rate(case.loading())) for p in packings]
            + [(p, cpm, labtests.half_rate(case.tension_loading())) for p in packings]
            + [(p, cpm, labtests.half_rate(confined_loading)) for p, _ in mc])
    done = run_tests(jobs)
    n = len(packings)
    tension, half_ucs, half_tension, half_confined = (done[:n], done[n:2 * n],
                                                      done[2 * n:3 * n], done[3 * n:])
    tests.append(tension[0])
    props["tensile_strength"] = float(np.mean([t.peak_stress_Pa for t in tension]))
    checks = [labtests.mean_rate_check(packings, cpm, case.loading(), bases=ev.ucs_tests,
                                       halves=half_ucs),
              labtests.mean_rate_check(packings, cpm, case.tension_loading(), bases=tension,
                                       halves=half_tension),
              labtests.mean_rate_check([p for p, _ in mc], cpm, confined_loading,
                                       bases=[t for _, t in mc], halves=half_confined)]
    return props, tests, checks, ev, tension


SPREAD_PROPERTIES = ("ucs", "youngs_modulus", "poissons_ratio", "cohesion", "friction_angle")


def seed_spread(case: Case, cpm: CpmParams, ev: Evaluation):
    """Every SPREAD_SEEDS packing tested with the calibrated cpm: UCS, E, nu (UCS test),
    and, for a material whose targets include c and phi, the biaxial tests and each seed's
    own Mohr-Coulomb fit. Tests of ``ev`` are reused. Returns (rows of seed_spread.csv,
    tests run here as (seed, test))."""
    rows, new_tests, values = [], [], {p: [] for p in SPREAD_PROPERTIES}
    for seed in SPREAD_SEEDS:
        packing = case.packing(seed)
        seed_tests = list(ev.by_seed.get(seed, ()))
        if not seed_tests:
            seed_tests = [labtests.run_test(packing, cpm, case.loading())]
            new_tests.append((seed, seed_tests[0]))
        if case.calibrate_mohr_coulomb and len(seed_tests) == 1:
            for sigma3 in case.confining_Pa:
                b = labtests.run_test(packing, cpm,
                                      case.confined_loading(sigma3, seed_tests[0].strain_at_peak))
                seed_tests.append(b)
                new_tests.append((seed, b))
        u = seed_tests[0]
        props = {k: getattr(u, a) for k, a in UCS_PROPERTIES.items()}
        if case.calibrate_mohr_coulomb:
            comp = [t for t in seed_tests if t.loading.kind == "compression"]
            props["cohesion"], props["friction_angle"] = labtests.mohr_coulomb_fit(
                [t.loading.confining_stress_Pa for t in comp],
                [t.peak_stress_Pa for t in comp])
        for prop, v in props.items():
            values[prop].append(v)
            rows.append(dict(material=case.name, property=prop, unit=PROPERTY_UNITS[prop],
                             seed=seed, value=v, particles=packing.count))
    for prop, vs in values.items():
        if not vs:
            continue
        mean, std = float(np.mean(vs)), float(np.std(vs, ddof=1))
        unit = PROPERTY_UNITS[prop]
        rows += [dict(material=case.name, property=prop, unit=unit, seed="mean", value=mean),
                 dict(material=case.name, property=prop, unit=unit, seed="std", value=std),
                 dict(material=case.name, property=prop, unit="-", seed="std_over_mean",
                      value=std / abs(mean)),
                 dict(material=case.name, property=prop, unit="-", seed="range_over_mean",
                      value=(max(vs) - min(vs)) / abs(mean))]
    return rows, new_tests


