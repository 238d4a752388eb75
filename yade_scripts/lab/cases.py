"""The laboratory validation cases (pull-out, direct shear): base cases, named parameter
changes, the back-analysed values, and how a run is stored.

Study settings (shown quasi-static by studies/lab/pullout.py and studies/lab/shear.py, which
repeat the base case at half the rate and, for the pull-out, half the mass scaling):
  * pull-out: bolt pulled at 0.5 m/s; bolt ball density x12 (the stiff Table 1 bolt would
    otherwise set a time step 3.3x below the concrete's); brittle interface cohesion;
  * direct shear: box moved at 0.5 m/s; no mass scaling (the bolt's step is the
    concrete's).

Back-analysed parameters (studies/lab/back_analysis.py writes data/fitted/<test>.json; every
study loads them from there):
  * pull-out: interface cohesion and interface shear stiffness. Table 1 gives c = 0; in
    this 2D model an unconfined block gives the interface no normal force under an axial
    pull, so without cohesion the bolt meets no resistance at all. A first fit starts
    from the rigid-bolt estimate c = P / (2 L * 1 m), k_s = c / u_peak.
  * direct shear: interface normal stiffness and the bolt's bond shear strength. With
    Table 1's bond strengths (7e10, 1.6e9 Pa) no bond of this bolt can break (CohFrict
    bonds break on force, not on bending moment; bolt.py), so there would be no peak.
    A first fit starts from Table 1's k_n and tau = P / (2 R * 1 m).
  A refit starts from the stored fit (studies/back_analysis.start_point). Both are fitted
  to the mean over the packing seeds FIT_SEEDS (``with_packing_seed``), so a fit holds
  beyond one packing; the base case, whose figures the studies draw, is seed 1.
"""
from __future__ import annotations

import dataclasses
import json
import math

import numpy as np
import pandas as pd

from .direct_shear import DirectShearTest, run_direct_shear
from ..bolts.interface import InterfaceParameters
from ..common.conventions import force_per_unit_thickness
from ..common.paper_data import DATA_DIR as PAPER_DIR
from ..common.atomic_write import write_csv, write_json, write_text
from ..common.provenance import REPO, note_input, provenance
from .pullout import PullOutTest, run_pullout

TESTS = ("pullout", "shear")
FIT_SEEDS = (1, 2, 3)
"""Packing seeds whose mean the back analysis fits and the lab studies report (-)."""
FITTED_DIR = REPO / "data" / "fitted"

PULLOUT_SETTINGS = dict(pull_velocity_m_per_s=0.5, bolt_density_scale=12.0)
SHEAR_SETTINGS = dict(shear_velocity_m_per_s=0.5, bolt_density_scale=1.0)

FITTED_PARAMETERS = {
    "pullout": ("interface_cohesion_Pa", "interface_shear_stiffness_N_per_m3"),
    "shear": ("interface_normal_stiffness_N_per_m3", "bond_shear_strength_Pa"),
}

# name -> (unit, which dataclass field it sets)
PARAMETERS = {
    "interface_friction_coefficient": ("-", ("interface", "friction_coefficient")),
    "interface_cohesion_Pa": ("Pa", ("interface", "cohesion_Pa")),
    "interface_normal_stiffness_N_per_m3": ("N/m^3", ("interface", "normal_stiffness_N_per_m3")),
    "interface_shear_stiffness_N_per_m3": ("N/m^3", ("interface", "shear_stiffness_N_per_m3")),
    "bond_normal_strength_Pa": ("Pa", ("body", "bond_normal_strength_Pa")),
    "bond_shear_strength_Pa": ("Pa", ("body", "bond_shear_strength_Pa")),
    "bond_normal_stiffness_N_per_m3": ("N/m^3", ("body", "bond_normal_stiffness_N_per_m3")),
    "bond_shear_stiffness_N_per_m3": ("N/m^3", ("body", "bond_shear_stiffness_N_per_m3")),
    "interface_dilation_angle_deg": ("deg", ("interface", "dilation_angle_deg")),
    "interface_dilation_slip_limit_m": ("m", ("interface", "dilation_slip_limit_m")),
    "confining_stress_Pa": ("Pa", ("test", "confining_stress_Pa")),
    "velocity_m_per_s": ("m/s", ("test", None)),
    "bolt_density_scale": ("-", ("test", "bolt_density_scale")),
    "mean_diameter_m": ("m", ("test", "mean_diameter_m")),
}


def lab_targets(test: str) -> tuple:
    """(peak load kN, displacement at peak mm) of the lab test (lab_targets.csv): a force on
    the 3D specimen, compared with the model's load per m of slab thickness (the paper's
    PFC2D convention)."""
    import csv
    note_input(PAPER_DIR / "lab_targets.csv")
    with (PAPER_DIR / "lab_targets.csv").open(newline="") as f:
        rows = {(r["test"], r["quantity"]): r["value"] for r in csv.DictReader(f)}
    return float(rows[(test, "peak_load")]), float(rows[(test, "displacement_at_peak")])


def _require_test(test: str):
    if test not in TESTS:
        raise ValueError(f"test must be one of {TESTS}, got {test!r}")


def starting_values(test: str) -> dict:
    """Where the back analysis starts (see the module docstring)."""
    _require_test(test)
    peak_kN, disp_mm = lab_targets(test)
    if test == "pullout":
        c = peak_kN * 1e3 / (2.0 * 0.200 * 1.0)
        return {"interface_cohesion_Pa": c,
                "interface_shear_stiffness_N_per_m3": c / (disp_mm * 1e-3)}
    return {"interface_normal_stiffness_N_per_m3":
            InterfaceParameters.paper_lab("shear").normal_stiffness_N_per_m3,
            "bond_shear_strength_Pa": peak_kN * 1e3 / (0.008 * 1.0)}


def table1_case(test: str):
    """Table 1 parameters with this package's study settings, before any fit."""
    _require_test(test)
    if test == "pullout":
        interface = dataclasses.replace(InterfaceParameters.paper_lab("pullout"),
                                        cohesion_breaks_on_slip=True)
        return PullOutTest(interface=interface, **PULLOUT_SETTINGS)
    return DirectShearTest(**SHEAR_SETTINGS)


def table1_dilation_pullout(dilation_angle_deg: float, dilation_slip_limit_m: float):
    """The pull-out by the paper's mechanism (issue 13 item 2): Table 1's interface as it
    is (mu 0.83, c = 0, Table 1's k_n and k_s), the bolt included (the rock across it cut,
    so the rock presses on its interface), and an interface that dilates by psi over a
    slip limit and then closes (a rib ridden over): the two values Table 1 leaves free.
    Cohesion, when a study sets one, is brittle (PFC's bonded smooth joint)."""
    case = table1_case("pullout")
    interface = dataclasses.replace(case.interface, cohesion_Pa=0.0,
                                    dilation_angle_deg=float(dilation_angle_deg),
                                    dilation_slip_limit_m=float(dilation_slip_limit_m))
    return case.replace(interface=interface, included=True)


MECHANISM_FIT = REPO / "results" / "pullout" / "table1_fit" / "fitted.json"


def mechanism_case(seed: int = 1):
    """``table1_dilation_pullout`` with the psi and s_d fitted by
    studies/lab/table1_pullout_fit.py (results/pullout/table1_fit/fitted.json), on a
    packing seed."""
    if not MECHANISM_FIT.exists():
        raise FileNotFoundError(f"{MECHANISM_FIT} is missing: run "
                                f"studies/lab/table1_pullout_fit.py first")
    note_input(MECHANISM_FIT)
    f = json.loads(MECHANISM_FIT.read_text())["fitted"]
    return with_packing_seed(table1_dilation_pullout(f["interface_dilation_angle_deg"],
                                                     f["interface_dilation_slip_limit_m"]), seed)


def fitted_path(test: str):
    return FITTED_DIR / f"{test}.json"


def load_fitted(test: str) -> dict:
    """The back-analysed values {name: value} (data/fitted/<test>.json)."""
    path = fitted_path(test)
    if not path.exists():
        raise FileNotFoundError(f"{path} is missing: run `make back-analysis` (or "
                                f"studies/lab/back_analysis.py {test}) first")
    note_input(path)
    return json.loads(path.read_text())["fitted"]


def base_case(test: str, fitted: dict | None = None):
    """The fitted base case of a test: Table 1 with the back-analysed values."""
    values = load_fitted(test) if fitted is None else fitted
    case = table1_case(test)
    for name, value in values.items():
        case = with_parameter(case, name, value)
    return case


def with_parameter(case, name: str, value: float):
    """A copy of the case with one named parameter (PARAMETERS) set to value (its unit)."""
    if name not in PARAMETERS:
        raise ValueError(f"unknown parameter {name!r}; known: {sorted(PARAMETERS)}")
    unit, (where, attr) = PARAMETERS[name]
    value = float(value)
    if not math.isfinite(value):
        raise ValueError(f"{name} must be finite ({unit}), got {value}")
    if where == "interface":
        return case.replace(interface=dataclasses.replace(case.interface, **{attr: value}))
    if where == "body":
        return case.replace(body=dataclasses.replace(case.body, **{attr: value}))
    if name == "velocity_m_per_s":
        attr = ("pull_velocity_m_per_s" if isinstance(case, PullOutTest)
                else "shear_velocity_m_per_s")
    if not hasattr(case, attr):
        raise ValueError(f"{name} does not apply to a {type(case).__name__}")
    return case.replace(**{attr: value})


def with_packing_seed(case, seed: int):
    """The case on packing seed ``seed`` (-): the pull-out block packed with it; the direct
    shear's lower and upper blocks with the seed-th pair (2 seed - 1, 2 seed), so that
    seed 1 is the base case's (1, 2) and no two seeds share a block."""
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 1:
        raise ValueError(f"packing seed must be an integer >= 1 (-), got {seed!r}")
    if isinstance(case, PullOutTest):
        return case.replace(seed=int(seed))
    if isinstance(case, DirectShearTest):
        return case.replace(seeds=(2 * int(seed) - 1, 2 * int(seed)))
    raise TypeError(f"not a lab case: {type(case).__name__}")


def run_other_seeds(case, runs_dir, name: str = "base") -> list:
    """Run the case on every FIT_SEEDS seed but its own (1), store each as
    ``<name>_s<seed>`` in runs_dir and return their summary rows: the seed spread the
    studies report beside the lab target."""
    rows = []
    for seed in FIT_SEEDS[1:]:
        changed = with_packing_seed(case, seed)
        result = run(changed)
        print(f"{name} seed {seed}:", result.summary(), flush=True)
        save_run(runs_dir, f"{name}_s{seed}", changed, result)
        rows.append(summary_row(f"{name}_s{seed}", result))
    return rows


def run(case):
    """Run a PullOutTest or DirectShearTest."""
    return run_pullout(case) if isinstance(case, PullOutTest) else run_direct_shear(case)


def load_curve(result) -> tuple:
    """(displacement mm, load kN per metre of thickness) of a result."""
    c = result.curve
    load = c["pull_N"] if "pull_N" in c else c["shear_N"]
    return (c["displacement_m"] * 1e3,
            force_per_unit_thickness(load, result.slab_thickness_m) / 1e3)


def measured(result) -> tuple:
    """(peak kN per m, displacement at peak mm): what the targets are compared with."""
    return result.peak_per_unit_thickness_N / 1e3, result.displacement_at_peak_m * 1e3


def summary_row(case_name: str, result) -> dict:
    peak, disp = measured(result)
    return {"case": case_name, "peak_kN_per_m": peak, "disp_at_peak_mm": disp,
            "failure_mode": result.failure_mode, "particles": result.particles,
            "steps": result.steps, "wall_s": result.wall_s}


def case_parameters(case) -> dict:
    d = dataclasses.asdict(case)
    return json.loads(json.dumps(d, default=str))


def write_cracks(path, cracks: dict):
    """A run's cracked bonds at the end (``result.cracks``: x_m, y_m, kind) as a CSV in mm."""
    write_csv(path, pd.DataFrame({"x_mm": cracks["x_m"] * 1e3, "y_mm": cracks["y_m"] * 1e3,
                                  "kind": cracks["kind"]}))


def read_cracks(path) -> dict:
    """The cracks written by ``write_cracks``, back in ``result.cracks``' form (m)."""
    cr = pd.read_csv(path)
    return {"x_m": cr.x_mm.to_numpy() / 1e3, "y_m": cr.y_mm.to_numpy() / 1e3,
            "kind": cr.kind.to_numpy(dtype=object)}


def save_run(directory, name: str, case, result, extra: dict | None = None, *,
             with_cracks: bool = False):
    """Store one run: <name>.json (summary, parameters, provenance) and <name>.csv (the
    load-displacement curve, at most ~400 rows), written then renamed; with_cracks: also
    <name>_cracks.csv, its cracked bonds at the end (``write_cracks``)."""
    directory.mkdir(parents=True, exist_ok=True)
    if with_cracks:
        write_cracks(directory / f"{name}_cracks.csv", result.cracks)
    disp, load = load_curve(result)
    stride = max(1, len(disp) // 400)
    keep = np.unique(np.r_[np.arange(0, len(disp), stride), np.argmax(load), len(disp) - 1])
    rows = ["displacement_mm,load_kN_per_m"] + [f"{disp[k]:.6g},{load[k]:.6g}" for k in keep]
    write_text(directory / f"{name}.csv", "\n".join(rows) + "\n")
    summary = result.summary()
    from ..rock.materials import load_material
    material = load_material(case.material).to_dict()  # what this run's concrete was
    write_json(directory / f"{name}.json",
                      {"name": name, "summary": summary, "material": material,
                       **(extra or {}),
                       **provenance(case_parameters(case), seed=getattr(case, "seed", None),
                                    wall_time_s=result.wall_s)})


def read_run(directory, name: str) -> tuple:
    """(summary dict, curve (disp mm, load kN/m)) of a stored run."""
    data = json.loads((directory / f"{name}.json").read_text())
    curve = np.loadtxt(directory / f"{name}.csv", delimiter=",", skiprows=1, ndmin=2)
    return data, (curve[:, 0], curve[:, 1])

