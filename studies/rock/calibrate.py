"""Calibration of the bonded rock and concrete (issue 3): back-analysis of CPM
micro-parameters against macroscopic targets, at the particle size each study uses.

Conventions: 2D slab, thickness t = mean particle diameter, stress = F / (L t)
(``yade_scripts.conventions``); E and Poisson's ratio are the in-plane values of the 2D
slab; compression positive.

Set-up
  Materials (``CASES``), each at its study's particle size:
    concrete_pullout  pull-out block (Collins et al. 1989): UCS 38 MPa; mean diameter
                      8.6 mm (5,680 balls fill 800 x 500 mm at this size; the paper's 10 mm
                      is nominal, see the brief).
    concrete_shear    direct-shear blocks (Spang 1988): UCS 40 MPa; 4 mm.
    tunnel_rock       sandstone of the tunnel: E 200 MPa, nu 0.21, c 100 kPa, phi 35 deg
                      (UCS = 2 c cos phi / (1 - sin phi) = 384 kPa); 1.9 m (about 11,000
                      particles in 200 x 192 m; mean radius near 1 m, see the brief).
  Concrete moduli: ACI 318-19 sec. 19.2.2.1(b), normalweight concrete,
    E_c = 4700 sqrt(f'c) MPa with f'c the UCS: 28.97 GPa (38 MPa), 29.73 GPa (40 MPa).
  Specimens: ``labtests.lab_specimen``, twice as high as wide, 30 mean diameters wide
    (1,870 particles) for every material: ``studies/rock/specimen_size.py`` measures, over five
    seeds, the width beyond which the mean UCS changes by less than 2%. Packing seeds:
    every target is met by the mean over seeds 1-3 (``Case.seeds``): at this size the
    UCS of one packing still differs from another's by up to 11% (the rock's nu by 24%;
    seed_spread.csv), so a one-seed calibration would calibrate that packing. tunnel_rock's c and phi come from the
    Mohr-Coulomb fit through the mean peak of the three seeds at each confining stress
    (``Case.mohr_coulomb_on_all_seeds``); the concretes' c and phi (reported, not
    targets) from seed 1. The spread over seeds 1-3 is written to seed_spread.csv.
  Concrete Poisson's ratio: 0.2 (EN 1992-1-1:2004 3.1.3(4)), a target added here so that
    ks/kn is fitted, not chosen.
  Fixed parameters (model no more than needed): size ratio 1.66; relative ductility 30;
    concrete density 2400 kg/m^3, rock 2600 kg/m^3 (Table 2).

Back-analysis (automated; no hand tuning)
  Each target is paired with one "knob", a multiplier of a group of CPM parameters:
    youngs_modulus  <- young_Pa, with young * eps_crack_onset kept (the contact tensile
                       strength): CPM is then exactly homogeneous, only strains scale,
                       so this knob moves E alone;
    ucs / cohesion  <- strength scale: sigma_t_Pa and eps_crack_onset together;
    poissons_ratio  <- ks_over_kn (which also moves E and the strengths);
    friction_angle  <- tan(friction_angle_deg).
  The search solves log(achieved) = log(target) for all targets at once by successive
  affine models in the logarithms of the knobs (a quasi-Newton method that tolerates
  scatter): after every evaluation, an affine model log p = a + J log m is fitted by
  least squares to all evaluations so far, each row of J pulled towards a prior
  (``JACOBIAN_GUESS``: the diagonal and the known cross-effects of ks/kn, from scoping
  runs) with weight ``RIDGE``; the next point is the model's Newton step from the best
  evaluation, moving no knob by more than a factor exp(MAX_LOG_STEP). Why not plain
  Broyden: the peaks of an 800-particle specimen scatter by several per cent under tiny
  parameter changes (the crack pattern changes), and a secant through two nearby points
  then reads scatter as sensitivity; a regression over all points does not. Stops when
  every relative error is below ``TOLERANCE`` or after ``MAX_ITERATIONS``; the best
  evaluation is kept. ``--resume`` continues an interrupted search from its log
  (``results/calibration/.<name>_iterations_in_progress.csv``); with
  ``--max-iterations=N`` at or below the evaluations logged, it re-evaluates the best one
  and writes the report (how a search cut short by the time budget is finished).
  One evaluation: a UCS test per seed of ``Case.seeds``, plus (tunnel_rock) two biaxial
  tests per seed for the Mohr-Coulomb fit through the three mean peaks. The search starts
  from the stored calibration if there is one (``start_params``), else from
  ``Case.start``.
Loading: the rate reaches the expected peak strain in ``steps_to_peak`` steps (tension
  ``TENSION_RATE_FACTOR`` times slower); biaxial tests at ``confined_steps_to_peak`` with
  local damping ``CONFINED_DAMPING`` (0.7); every
  strength is the peak of the stress averaged over 2% of the peak strain
  (``labtests.quasi_static_peak``).
Report (with the calibrated parameters): UCS, E50, nu, biaxial at two confining stresses
and the Mohr-Coulomb fit, direct tension (every seed); loading-rate checks (UCS and
tension: the mean over the seeds at half the rate; one biaxial, first seed); the seed
spread (seed_spread.csv); cost
of every test (particles, contacts, steps, wall time).

Known limits (see results/calibration/*.csv for the numbers)
  * One packing of 1,870 particles is not the material: its UCS differs from another
    seed's by 7-11 per cent (seed_spread.csv). Every material is calibrated on the mean
    of three seeds.
  * The rock's strength envelope is curved over 0-384 kPa: the Mohr-Coulomb line that
    meets c and phi passes above the measured mean UCS (362 kPa against 384 kPa,
    materials.csv, row ucs).

Outputs (produced here; ``make calibrate``)
  data/materials/<name>.json           calibrated parameters, loaded by every study
  results/calibration/materials.csv    material, property, unit, target, achieved, rel_error
  results/calibration/tests.csv        every final test: peak, E, nu, rate, cost
  results/calibration/rate_checks.csv  peak at the rate and at half of it (the mean over
                                       the seeds, then one row per seed)
  results/calibration/seed_spread.csv  UCS, E, nu (and c, phi) per seed 1-3; mean, std
  results/calibration/iterations.csv   the search history
  results/calibration/<name>_stress_strain.png, <name>_mohr_coulomb.png
  results/calibration/provenance.json

Run: yade-double -n -j1 -x studies/rock/calibrate.py [--resume] [--max-iterations=N]
     [--start-knobs=name:log_m,...] [material ...]
"""
import os
import sys
import time

sys.path.insert(0, os.getcwd())  # yade -x: the package is found from the repository root

from yade_scripts.rock import calibration, calibration_report  # noqa: E402


def main(names, *, resume=False, start_log_knobs=None,
         max_iterations=calibration.MAX_ITERATIONS, processes=2):
    started = time.time()
    calibration.PROCESSES = processes  # tests of an evaluation side by side
    for name in names:
        # 1. the search; 2. the report tests and the seed spread on its result;
        # 3. the material file with its tables, written together.
        result = calibration_report.calibrate_material(
            calibration.CASES[name], resume=resume, start_log_knobs=start_log_knobs,
            max_iterations=max_iterations)
        calibration_report.write_material(result)
        print(name, "done", {k: f"{v:.4g}" for k, v in result.props.items()}, flush=True)
    calibration_report.write_run_provenance(names, time.time() - started)


if __name__ == "__main__":
    args = sys.argv[1:]
    knobs = {}
    for arg in args:
        if arg.startswith("--start-knobs="):
            knobs = {k: float(v) for k, v in (item.split(":") for item in
                                              arg.split("=", 1)[1].split(","))}
    iterations = next((int(a.split("=", 1)[1]) for a in args
                       if a.startswith("--max-iterations=")), calibration.MAX_ITERATIONS)
    processes = next((int(a.split("=", 1)[1]) for a in args
                      if a.startswith("--processes=")), 2)
    main([a for a in args if not a.startswith("-")] or list(calibration.CASES),
         resume="--resume" in args, start_log_knobs=knobs, max_iterations=iterations,
         processes=processes)
