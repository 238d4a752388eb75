"""The parametric tunnel study: table rows to cases, case names, stored results and the
summary table (results/tunnel/).

A row of a study table (studies/tunnel/*.table, read by yade-batch) names its study and
gives every parameter of the case; the case's name is made from its parameters, so a
case shared by several studies (the basic case is in all of them) runs once:
  study support n_bolts length_m overburden_m mu kn ks lambda_install seed bolt_mass_factor
  bolt_stiffness_cap release_time_s mean_diameter_m bolt_model
(mean_diameter_m 0: the calibrated material's particle size; bolt_model 'rigid' or
'bonded', ``parameters.BOLT_MODELS``; bolt_stiffness_cap acts on bonded bolts only;
lambda_install of an unsupported row is where its release pauses, so that it is the
reference of the bolted cases installed there.) A table may add the columns of
OPTIONAL_COLUMNS after these (timestep_safety: O.dt over the scene's stable limit, -).
Stored per case (results/tunnel/cases/<name>.json, small, committed): summary, stages,
ground record, perimeter displacement, release curve, bolts (axial force, slip), crack
counts and ring profile, provenance; heavy arrays (displacement field, crack positions)
in results/tunnel/raw/<name>.npz (not committed).
"""
from __future__ import annotations

import dataclasses
import json

import numpy as np

from ..common.atomic_write import save_npz, write_json
from ..common.provenance import REPO, provenance
from .parameters import (BOLT_MODELS, BOLT_STIFFNESS_CAP_N_PER_M, BoltPattern, StageControl,
                         TunnelCase, TunnelGeometry)

OUT = REPO / "results" / "tunnel"
CASES_DIR = OUT / "cases"
RAW_DIR = OUT / "raw"
COLUMNS = ["study", "support", "n_bolts", "length_m", "overburden_m", "mu", "kn", "ks",
           "lambda_install", "seed", "bolt_mass_factor", "bolt_stiffness_cap",
           "release_time_s", "mean_diameter_m", "bolt_model"]
DEFAULT_RELEASE_TIME_S = StageControl().release_time_per_unit_s
OPTIONAL_COLUMNS = {"timestep_safety": StageControl().timestep_safety}
"""Columns a table may add after COLUMNS, with the value a row without them has."""
SUMMARY_COLUMNS = ["study", "case", "support", "n_bolts", "length_m", "overburden_m", "mu",
                   "kn", "ks", "lambda_install", "seed", "max_inward_m", "mean_inward_m",
                   "crown_inward_m", "max_bolt_force_N", "cracks", "particles", "steps",
                   "wall_s"]
EXTRA_COLUMNS = ["sidewall_inward_m", "invert_inward_m", "cracks_tensile", "cracks_shear",
                 "cracked_radius_m", "fallen_particles", "crown_fallen_particles",
                 "bolt_model", "bolt_mass_factor", "bolt_stiffness_cap", "release_time_s",
                 "final_unbalanced_ratio", "final_bolt_unbalanced_ratio",
                 "final_wall_speed_m_per_s", "final_settled", "final_steps",
                 "max_wall_inward_m", "crown_wall_m", "sidewall_wall_m",
                 "bolt_density_scale", "dt_s",
                 "K0_mid_depth", "git_revision"]


def row_timestep_safety(row: dict) -> float:
    """A row's time step over the scene's stable limit (-): its optional column, or the
    default."""
    return float(row.get("timestep_safety", OPTIONAL_COLUMNS["timestep_safety"]))


def case_name(row: dict) -> str:
    """A file-name-safe name made of every parameter of the row but its study."""
    if row["support"] == "none":
        base = f"none_ob{row['overburden_m']:g}_lam{row['lambda_install']:g}"
    else:
        base = (f"bolts{int(row['n_bolts'])}_L{row['length_m']:g}_ob{row['overburden_m']:g}"
                f"_mu{row['mu']:g}_kn{row['kn']:g}_ks{row['ks']:g}_lam{row['lambda_install']:g}")
        model = row.get("bolt_model", BOLT_MODELS[0])
        if model != BOLT_MODELS[0]:
            base += f"_{model}"
        if float(row.get("bolt_mass_factor", 1.0)) != 1.0:
            base += f"_mass{float(row['bolt_mass_factor']):g}"
        if model == "bonded" and float(row.get("bolt_stiffness_cap", BOLT_STIFFNESS_CAP_N_PER_M)) \
                != BOLT_STIFFNESS_CAP_N_PER_M:
            base += f"_cap{float(row['bolt_stiffness_cap']):g}"
    if float(row.get("release_time_s", DEFAULT_RELEASE_TIME_S)) != DEFAULT_RELEASE_TIME_S:
        base += f"_rel{float(row['release_time_s']):g}"
    if float(row.get("mean_diameter_m", 0.0) or 0.0) > 0.0:
        base += f"_d{float(row['mean_diameter_m']):g}"
    safety = row_timestep_safety(row)
    if safety != OPTIONAL_COLUMNS["timestep_safety"]:
        base += f"_ts{safety:g}"
    return f"{base}_s{int(row['seed'])}".replace("+", "")


def case_from_row(row: dict, control: StageControl | None = None, **geometry) -> TunnelCase:
    """The TunnelCase of a table row (units: m, N/m^3, -); geometry: overrides of
    TunnelGeometry (e.g. a reduced domain)."""
    d = float(row.get("mean_diameter_m", 0.0) or 0.0)
    if d > 0.0:
        geometry = dict(geometry, mean_diameter_m=d)
    g = TunnelGeometry.paper(overburden_m=float(row["overburden_m"]), seed=int(row["seed"]),
                             **geometry)
    control = control or StageControl()
    release = float(row.get("release_time_s", DEFAULT_RELEASE_TIME_S))
    if release != control.release_time_per_unit_s:
        control = dataclasses.replace(control, release_time_per_unit_s=release)
    safety = row_timestep_safety(row)
    if safety != control.timestep_safety:
        control = dataclasses.replace(control, timestep_safety=safety)
    bolts, pause = None, None
    if row["support"] == "bolts":
        base = BoltPattern()
        interface = dataclasses.replace(base.interface,
                                        friction_coefficient=float(row["mu"]),
                                        normal_stiffness_N_per_m3=float(row["kn"]),
                                        shear_stiffness_N_per_m3=float(row["ks"]))
        bolts = BoltPattern(count=int(row["n_bolts"]), length_m=float(row["length_m"]),
                            lambda_install=float(row["lambda_install"]), interface=interface)
        bolts = dataclasses.replace(
            bolts, model=row.get("bolt_model", BOLT_MODELS[0]),
            bolt_density_factor=float(row.get("bolt_mass_factor", 1.0)),
            axial_stiffness_cap_N_per_m=float(row.get("bolt_stiffness_cap",
                                                      BOLT_STIFFNESS_CAP_N_PER_M)))
    elif row["support"] == "none":
        pause = float(row["lambda_install"])  # the reference of bolts installed there
    else:
        raise ValueError(f"support must be 'bolts' or 'none', got {row['support']!r}")
    return TunnelCase(geometry=g, bolts=bolts, control=control, name=case_name(row),
                      release_pause_lambda=pause)


def read_table(path) -> list:
    """Rows of a study table: {column: value} (yade-batch quotes strings)."""
    import ast
    lines = [ln.split() for ln in open(path).read().splitlines()
             if ln.strip() and not ln.lstrip().startswith("#")]
    header, body = lines[0], lines[1:]
    extra = header[len(COLUMNS):]
    if header[:len(COLUMNS)] != COLUMNS or any(c not in OPTIONAL_COLUMNS for c in extra):
        raise ValueError(f"{path}: columns must be {COLUMNS}, then any of "
                         f"{list(OPTIONAL_COLUMNS)}, got {header}")
    rows = []
    for r in body:
        if len(r) != len(header):
            raise ValueError(f"{path}: a row has {len(r)} values for {len(header)} columns: "
                             f"{' '.join(r)}")
        row = {k: ast.literal_eval(v) for k, v in zip(header, r)}
        rows.append({**{c: v for c, v in OPTIONAL_COLUMNS.items() if c not in row}, **row})
    return rows


def _jsonable(x):
    if isinstance(x, dict):
        return {k: _jsonable(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [_jsonable(v) for v in x]
    if isinstance(x, np.ndarray):
        return x.tolist()
    if isinstance(x, (np.floating, np.integer)):
        return x.item()
    return x


def save_result(result, row: dict, *, directory=None, raw_directory=None):
    """results/tunnel/cases/<name>.json and raw/<name>.npz (write, then rename)."""
    from .measure import ring_profile
    directory = directory or CASES_DIR
    raw_directory = raw_directory or RAW_DIR
    case = result.case
    cracks = result.cracks
    data = {"name": case.name, "row": row, "summary": result.summary,
            "stages": result.stages,
            "ground": {k: v for k, v in result.ground.items() if k != "history"},
            "perimeter": result.perimeter, "release_curve": result.release_curve,
            "bolts": result.bolts, "grc_points": result.grc_points,
            "crack_counts": {"tensile": int(np.sum(cracks["kind"] == "tensile")),
                             "shear": int(np.sum(cracks["kind"] == "shear"))},
            **provenance(_jsonable(dataclasses.asdict(case)), seed=case.geometry.seed,
                         wall_time_s=result.stages["total"]["wall_s"])}
    data["packing_hash"] = result.ground.get("packing_hash")
    save_npz(raw_directory / f"{case.name}.npz", **{f"field_{k}": v for k, v in result.field.items()},
             crack_x_m=cracks["x_m"], crack_y_m=cracks["y_m"],
             crack_kind=np.asarray(cracks["kind"], dtype=str))
    write_json(directory / f"{case.name}.json", _jsonable(data))
    return data


def load_result(name: str, directory=None) -> dict | None:
    path = (directory or CASES_DIR) / f"{name}.json"
    return json.loads(path.read_text()) if path.exists() else None


def summary_row(study: str, data: dict) -> dict:
    s = data["summary"]
    row = {"study": study, "case": data["name"], **{k: s.get(k) for k in SUMMARY_COLUMNS
                                                    if k in s}}
    row["steps"] = data["stages"]["total"]["steps"]
    row["wall_s"] = data["stages"]["total"]["wall_s"]
    row["bolt_mass_factor"] = data["row"].get("bolt_mass_factor", 1.0)
    row["bolt_stiffness_cap"] = data["row"].get("bolt_stiffness_cap")
    row["release_time_s"] = data["row"].get("release_time_s", DEFAULT_RELEASE_TIME_S)
    row["final_unbalanced_ratio"] = data["stages"]["support_and_release"].get(
        "final_unbalanced_ratio")
    row["final_bolt_unbalanced_ratio"] = data["stages"]["support_and_release"].get(
        "final_bolt_unbalanced_ratio")
    # Cases run before ``settling`` (34e2418) have no wall speed: NaN, never "settled".
    final = data["stages"]["support_and_release"]
    row["final_wall_speed_m_per_s"] = final.get("final_wall_speed_m_per_s", float("nan"))
    row["final_steps"] = final.get("final_equilibrium_steps")
    w = case_wall(data)
    row["final_settled"] = w["settled"]  # one rule: case_wall's
    for k in ("max_wall_inward_m", "crown_wall_m", "sidewall_wall_m"):
        row[k] = w[k]
    for k in EXTRA_COLUMNS:
        if k in s:
            row[k] = s[k]
    row["K0_mid_depth"] = data["ground"].get("K0_mid_depth")
    row["git_revision"] = data.get("git_revision")
    return row


def case_mean_diameter_m(data: dict) -> float:
    """A stored case's particle size (m): its geometry's, or (None) its material's."""
    from ..rock.materials import load_material
    p = data["parameters"]
    return float(p["geometry"]["mean_diameter_m"] or
                 load_material(p["material"]).mean_diameter_m)


def case_wall(data: dict) -> dict:
    """A stored case's wall convergence over stretches of wall (``wall``), and whether
    its final state settled (``settling``; False for runs made before it)."""
    from . import wall
    per = data["perimeter"]
    out = wall.geometric_wall(np.asarray(per["angle_deg"]), np.asarray(per["inward_m"]),
                              case_mean_diameter_m(data))
    final = data["stages"]["support_and_release"]
    out["settled"] = bool(final.get("final_converged")) and "final_wall_speed_m_per_s" in final
    return out


def perimeter_rows(data: dict) -> list:
    """The inward displacement of each perimeter particle of one case, by angle (deg from
    +x, counter-clockwise; the crown is 90): rows of results/tunnel/perimeter.csv."""
    per = data["perimeter"]
    return [{"case": data["name"], "seed": data["summary"]["seed"], "angle_deg": a,
             "inward_m": u, "fallen": bool(f)}
            for a, u, f in zip(per["angle_deg"], per["inward_m"], per["fallen"])]

