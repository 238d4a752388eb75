"""The READMEs' numbers, generated from the result tables (never typed by hand).

README.md, results/calibration/README.md and results/tunnel/README.md hold blocks
    <!-- begin:NAME -->
    ...
    <!-- end:NAME -->
and this tool rewrites each block from its CSV (``BLOCKS``). Run it after a study:

    python3 tools/readme_numbers.py [--check]

--check exits 1 (and names the blocks) when the README is not what the tables say.
"""
import json
import math
import re
import sys
from pathlib import Path

import numpy as np
import pandas as pd

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO))

from yade_scripts.bolts.methods import BoltMethod  # noqa: E402

sys.path.insert(0, str(REPO / "tools"))
from snapshot_cases import case_row, committed_cases  # noqa: E402
from yade_scripts.tunnel.readings import bolt_model  # noqa: E402
from yade_scripts.tunnel.readings import release_at as _release_at  # noqa: E402
from stale import reason_for  # noqa: E402

METHOD_ORDER = {m.value: k for k, m in enumerate(BoltMethod)}
"""Rows of the methods tables in the registry's order, (a) to (e)."""


def _table(header: str, rows) -> str:
    """A markdown table: the header's cells (separated by |) and one line per row."""
    n = header.count("|") + 1
    return "\n".join([f"| {header} |", "|" + "---|" * n] + [f"| {r} |" for r in rows])


def _pct(x) -> str:
    return f"{100 * x:+.1f}%"


def _stress(x: float) -> str:
    for scale, unit in ((1e9, "GPa"), (1e6, "MPa"), (1e3, "kPa")):
        if abs(x) >= scale:
            return f"{x / scale:.4g} {unit}"
    return f"{x:.4g} Pa"


ENVELOPE_MATERIALS = ("tunnel_rock",)
"""Materials calibrated to a strength envelope (rock.calibration: every mean biaxial peak
within 10% of the target line); their c and phi are the line fitted to the peaks."""
ENVELOPE_FIT = ("cohesion", "friction_angle")


def calibration() -> str:
    m = pd.read_csv(REPO / "results/calibration/materials.csv")
    props = [("ucs", "UCS"), ("youngs_modulus", "E"), ("poissons_ratio", "nu"),
             ("cohesion", "c"), ("friction_angle", "phi"), ("tensile_strength", "tensile")]
    lines = ["| material | " + " | ".join(p[1] for p in props) + " |",
             "|---" * (len(props) + 1) + "|"]
    for name, sub in m.groupby("material", sort=False):
        cells = []
        for prop, _ in props:
            row = sub[sub.property == prop]
            if row.empty:
                cells.append("")
                continue
            r = row.iloc[0]
            value = float(r.achieved)
            text = (f"{value:.3g}" if prop == "poissons_ratio" else
                    f"{value:.1f} deg" if prop == "friction_angle" else _stress(value))
            err = pd.to_numeric(r.rel_error, errors="coerce")
            if prop in ENVELOPE_FIT and name in ENVELOPE_MATERIALS:
                text += f" (line fit, {_pct(err)})"
            elif not math.isnan(err):
                text += f" ({_pct(err)})"
            cells.append(text)
        lines.append(f"| {name} | " + " | ".join(cells) + " |")
    return "\n".join(lines) + ("\n\nMeans of seeds 1-3; the error is against the target "
                               "(concrete: UCS, E of ACI 318-19, nu 0.2; rock: E, nu and the "
                               "strength line c, phi of the design report, its UCS the "
                               "Mohr-Coulomb value of c and phi); no error: reported, not a "
                               "target. tunnel_rock's target is the line itself (the envelope "
                               "table below); its c and phi are the line fitted to the peaks "
                               "at 0.5-3 MPa, whose intercept seed scatter moves by 20-30%.")


def envelope() -> str:
    e = pd.read_csv(REPO / "results/calibration/tunnel_envelope.csv")
    lines = ["| sigma_3 (MPa) | target sigma_1 (MPa) | DEM, mean of seeds 1-3 (MPa) | std (MPa) | error |",
             "|---|---|---|---|---|"]
    for r in e.itertuples():
        lines.append(f"| {r.sigma3_Pa / 1e6:g} | {r.target_sigma1_Pa / 1e6:.3f} | "
                     f"{r.mean_sigma1_Pa / 1e6:.3f} | {r.std_sigma1_Pa / 1e6:.3f} | "
                     f"{_pct(r.rel_error)} |")
    return "\n".join(lines)


def grc() -> str:
    g = pd.read_csv(REPO / "results/tunnel/grc_check.csv")
    lines = ["| overburden (m) | p0 (MPa) | closed form u (m) | DEM u, mean +- std (m) | DEM / closed form | plastic radius, closed form (m) | cracked radius, DEM (m) |",
             "|---|---|---|---|---|---|---|"]
    for r in g.itertuples():
        lines.append(f"| {r.overburden:g} | {r.p0_Pa / 1e6:.2f} | {r.analytic_convergence_m:.3f} | "
                     f"{r.dem_mean_m:.3f} +- {r.dem_std_m:.3f} | {r.dem_over_analytic:.2f} | "
                     f"{r.analytic_plastic_radius_m:.1f} | {r.dem_cracked_radius_m:.1f} |")
    return "\n".join(lines)


GRC_LAMBDAS = (0.6, 0.8, 0.9, 1.0)
"""Release stages at which each GRC case is set against the closed form."""


def grc_seeds() -> str:
    """Each GRC case (results/tunnel/cases/grc_*.json): its mean wall convergence over the
    closed form's at the same support pressure, stage by stage; whether the last stage
    settled (``tunnel.settling``); the cracked radius and the cracked fraction of rings 2, 4
    and 6 (``measure.ring_profile``), read from the case files, with the revision that
    made them."""
    import json
    sys.path.insert(0, str(REPO))
    from yade_scripts.rock.materials import load_material
    from yade_scripts.tunnel import closed_form
    material = load_material("tunnel_rock")
    rows = []
    for path in (REPO / "results/tunnel/cases").glob("grc_*.json"):
        d = json.loads(path.read_text())
        p0 = d["parameters"]["hydrostatic_stress_Pa"]
        ground = closed_form.from_material(material, p0,
                                           0.5 * d["parameters"]["geometry"]["tunnel_diameter_m"])
        ratios = {}
        for pt in d["grc_points"]:
            for lam in GRC_LAMBDAS:
                if abs(pt["lambda"] - lam) < 1e-9:
                    ratios[lam] = pt["mean_inward_m"] / ground.convergence_m(pt["support_pressure_Pa"])
        rings = d["summary"].get("cracked_fraction_by_ring")
        rows.append((d["parameters"]["geometry"]["overburden_m"], d["seed"], ratios,
                     _final_state(d), d["summary"]["cracked_radius_m"],
                     ground.plastic_radius_m(0.0), rings, str(d["git_revision"])[:7]))
    head = " | ".join(f"DEM / closed form at lambda {lam:g}" for lam in GRC_LAMBDAS)
    lines = [f"| overburden (m) | seed | {head} | last stage | cracked radius, DEM (m) | "
             "plastic radius, closed form (m) | cracked fraction, rings 2 / 4 / 6 | revision |",
             "|---" * (8 + len(GRC_LAMBDAS)) + "|"]
    for ob, seed, ratios, final, cracked, plastic, rings, rev in sorted(rows, key=lambda r: r[:2]):
        cells = " | ".join(f"{ratios[lam]:.2f}" if lam in ratios else "-" for lam in GRC_LAMBDAS)
        ring_txt = (" / ".join(f"{rings[i]:.2f}" for i in (1, 3, 5)) if rings and len(rings) > 5
                    else "not recorded")
        lines.append(f"| {ob:g} | {seed} | {cells} | {final} | {cracked:.1f} | {plastic:.1f} | "
                     f"{ring_txt} | {rev} |")
    within = []
    for lam in GRC_LAMBDAS:   # the issue's goal: within 20% of the closed form
        got = [r[2][lam] for r in rows if lam in r[2]]
        ok = sum(abs(x - 1.0) <= 0.20 for x in got)
        within.append(f"lambda {lam:g}: {ok} of {len(got)} ({min(got):.2f}-{max(got):.2f})")
    return "\n".join(lines) + "\n\nWithin 20% of the closed form: " + "; ".join(within) + "."


def grc_brittle() -> str:
    """Each GRC overburden's plastic radius by the two closed forms: perfectly plastic
    (``tunnel.closed_form``) and brittle with no residual cohesion
    (``tunnel.brittle_ground``, residual friction = peak friction), at the last release
    stages, and the support the brittle ring needs to keep its plastic zone within the
    domain's half width."""
    import json
    sys.path.insert(0, str(REPO))
    from yade_scripts.rock.materials import load_material
    from yade_scripts.tunnel import closed_form
    from yade_scripts.tunnel.brittle_ground import BrittlePlasticGround
    material = load_material("tunnel_rock")
    seen = {}
    for path in sorted((REPO / "results/tunnel/cases").glob("grc_*.json")):
        d = json.loads(path.read_text())
        geo = d["parameters"]["geometry"]
        seen[geo["overburden_m"]] = (d["parameters"]["hydrostatic_stress_Pa"],
                                     0.5 * geo["tunnel_diameter_m"], 0.5 * geo["domain_width_m"])
    lines = ["| overburden (m) | p0 (MPa) | p_cr (MPa) | R_p perfectly plastic, no support (m) | "
             "R_p brittle at lambda 0.8 / 0.9 / 1 (m) | support keeping the brittle R_p within "
             "the domain's half width (% of p0) |", "|---|---|---|---|---|---|"]
    for ob, (p0, radius, half_width) in sorted(seen.items()):
        g = closed_form.from_material(material, p0, radius)
        b = BrittlePlasticGround(g, 0.0, g.friction_angle_deg)
        rp = " / ".join(f"{b.plastic_radius_m((1 - lam) * p0):.1f}" for lam in (0.8, 0.9, 1.0))
        lines.append(f"| {ob:g} | {p0 / 1e6:.2f} | {g.critical_pressure_Pa / 1e6:.3f} | "
                     f"{g.plastic_radius_m(0.0):.1f} | {rp} | "
                     f"{100 * b.support_for_plastic_radius_Pa(half_width) / p0:.2f}% |")
    return "\n".join(lines)


LAB_TESTS = (("pullout", "pull-out"), ("shear", "direct shear"))


def lab() -> str:
    """The fitted base case of each lab test (results/<test>/summary.csv), its fitted values
    beside Table 1 (results/lab/fitted_parameters.csv), its quasi-static checks, and the
    revision each base run came from."""
    import json
    fitted = pd.read_csv(REPO / "results/lab/fitted_parameters.csv")
    lines = ["| test | lab | fitted base case | seeds 1-3: mean +- sd (range) | fitted values (Table 1) "
             "| quasi-static checks | revision |",
             "|---|---|---|---|---|---|---|"]
    for test, label in LAB_TESTS:
        s = pd.read_csv(REPO / f"results/{test}/summary.csv").set_index("case")
        base = s.loc["base"]
        peak, disp = _lab_targets(test)
        f = fitted[fitted.test == test]
        values = ", ".join(f"{r.parameter} = {r.fitted:.3g} {r.unit} ({r.table1:.3g})"
                           for r in f.itertuples())
        q = pd.read_csv(REPO / f"results/{test}/quasi_static_checks.csv")
        checks = ", ".join(f"{r.check.replace('base_', '').replace('_', ' ')} {_pct(r.rel_change)}"
                           for r in q.itertuples())
        rev = json.loads((REPO / f"results/{test}/runs/base.json").read_text())
        rev = rev.get("provenance", rev).get("git_revision", "?")
        seeds = s.loc[[c for c in ("base", "base_s2", "base_s3") if c in s.index]]
        if len(seeds) > 1:
            sd = seeds.peak_kN_per_m.std(ddof=1)
            spread = (f"{seeds.peak_kN_per_m.mean():.1f} +- {sd:.1f} kN/m "
                      f"({seeds.peak_kN_per_m.min():.1f}-{seeds.peak_kN_per_m.max():.1f}) at "
                      f"{seeds.disp_at_peak_mm.mean():.2f} mm; "
                      f"{_pct(seeds.peak_kN_per_m.mean() / peak - 1)} of the lab")
        else:
            spread = "seeds 2-3 not run"
        lines.append(f"| {label}, {int(base.particles):,} particles | {peak:g} kN at {disp:g} mm | "
                     f"{base.peak_kN_per_m:.1f} kN/m at {base.disp_at_peak_mm:.2f} mm, "
                     f"{base.failure_mode} | {spread} | {values} | {checks} | {str(rev)[:12]} |")
    return "\n".join(lines)


def lab_sensitivity() -> str:
    """Each sensitivity run (results/<test>/sensitivity.csv) against its base case."""
    lines = ["| test | parameter | value | peak (kN/m) | peak vs base | displacement at peak (mm) | failure |",
             "|---|---|---|---|---|---|---|"]
    for test, label in LAB_TESTS:
        base = pd.read_csv(REPO / f"results/{test}/summary.csv").set_index("case").loc["base"]
        for r in pd.read_csv(REPO / f"results/{test}/sensitivity.csv").itertuples():
            lines.append(f"| {label} | {r.parameter} | {r.value:.4g} {r.unit} | {r.peak_kN_per_m:.1f} | "
                         f"{_pct(r.peak_kN_per_m / base.peak_kN_per_m - 1)} | {r.disp_at_peak_mm:.2f} | "
                         f"{r.failure_mode} |")
    return "\n".join(lines)


def _summary_with_wall():
    """summary.csv with the wall's convergence of each row (wall.csv) beside it (summary
    rows made since the wall reading carry it themselves)."""
    s = pd.read_csv(REPO / "results/tunnel/summary.csv")
    w = pd.read_csv(REPO / "results/tunnel/wall.csv")
    cols = [c for c in ("max_wall_inward_m", "crown_wall_m", "sidewall_wall_m", "detached")
            if c not in s.columns]
    return s.merge(w[["study", "case"] + cols], on=["study", "case"], how="left")


def _case(name: str) -> dict:
    import json
    return json.loads((REPO / "results/tunnel/cases" / f"{name}.json").read_text())


def _final_state(data: dict) -> str:
    """'settled' / 'moving, X mm/s' (``tunnel.settling``), or a pre-settling run's."""
    st = data["stages"]["support_and_release"]
    speed = st.get("final_wall_speed_m_per_s")
    if speed is None:
        return "pre-settling run"
    return "settled" if st["final_converged"] else f"moving, {1e3 * speed:.0f} mm/s"


def tunnel() -> str:
    """Every case (means over its seeds): the wall's convergence read over stretches of
    wall (wall.csv, tunnel.wall) and the particle values the runs measured (summary.csv)."""
    s = _summary_with_wall()
    lines = ["| study | case | seeds | settled | wall max (mm) | wall crown (mm) | wall sidewalls (mm) | largest particle (mm) | detached grains | fallen (bond rule) | max bolt force (kN, slab) | cracks | cracked radius (m) | wall time (min) |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    s["key"] = s.case.str.replace(r"_s\d+$", "", regex=True)
    # A study of which only the case it shares with every table has run is listed, not
    # tabled: its one row would repeat the basic case's.
    keys = s.groupby("study", sort=False)["key"].nunique()
    waiting = [study for study, n in keys.items() if n < 2]
    for (study, key), sub in s[~s.study.isin(waiting)].groupby(["study", "key"], sort=False):
        def mm(col):
            v = sub[col].astype(float) * 1e3
            return f"{v.mean():.0f}" + (f" +- {v.std(ddof=1):.0f}" if len(v) > 1 else "")
        settled = sum(_final_state(_case(c)) == "settled" for c in sub.case)
        lines.append(f"| {study} | {key} | {len(sub)} | {settled} of {len(sub)} | "
                     f"{mm('max_wall_inward_m')} | "
                     f"{mm('crown_wall_m')} | {mm('sidewall_wall_m')} | {mm('max_inward_m')} | "
                     f"{sub.detached.astype(float).mean():.0f} | "
                     f"{sub.fallen_particles.astype(float).mean():.0f} | "
                     f"{sub.max_bolt_force_N.astype(float).mean() / 1e3:.0f} | "
                     f"{sub.cracks.astype(float).mean():.0f} | "
                     f"{sub.cracked_radius_m.astype(float).mean():.0f} | "
                     f"{sub.wall_s.astype(float).mean() / 60:.1f} |")
    if waiting:
        lines.append(f"\nStudies with no case of their own run yet: {', '.join(waiting)}.")
    return "\n".join(lines)


def tunnel_key() -> str:
    """The support study's two cases (unsupported, basic bolts), seed by seed."""
    s = _summary_with_wall()
    s = s[s.study == "support"]
    lines = ["| case | seed | wall max (mm) | crown (mm) | sidewalls (mm) | largest bolt force (kN, slab) | cracks | final state | steps | ground | wall time (min) | revision |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in s.sort_values(["support", "seed"], ascending=[False, True]).itertuples():
        bolts = r.support == "bolts"
        d = _case(r.case)
        reached = _final_state(d)
        lines.append(f"| {f'7 bolts, 8 m, {bolt_model(d)}' if bolts else 'unsupported'} | {r.seed} | "
                     f"{1e3 * r.max_wall_inward_m:.0f} | {1e3 * r.crown_wall_m:.0f} | "
                     f"{1e3 * r.sidewall_wall_m:.0f} | "
                     f"{r.max_bolt_force_N / 1e3:.0f} | {r.cracks:.0f} | {reached} | "
                     f"{r.steps:.0f} | {'shared' if d['stages']['ground'].get('shared') else 'own'} | "
                     f"{r.wall_s / 60:.1f} | {str(d.get('git_revision'))[:7]} |")
    lines.append("\nnan: every grain of that 30 deg sector counts as detached from the wall "
                 "(wall.detached, a crown that caved in).")
    lines.append("\nnan (old runs): no wall particle is left in that 30 deg sector (all fell into the "
                 "opening). Wall times: each case's own, two cases at a time on the 2 cores; a case "
                 "whose ground was shared (forked from one build, studies/tunnel/shared_ground.py) "
                 "counts the time after the ground, one that built its own ground counts the build too.")
    return "\n".join(lines)


def tunnel_release() -> str:
    """Crown and perimeter-mean inward displacement at points of the release (the release
    curve of each case, before its final cycling: every case passes these points on the
    same path and rate, whatever its final state did)."""
    cases = sorted((REPO / "results/tunnel/cases").glob("*.json"))
    lams = (0.6, 0.9, 1.0)
    lines = ["| case | " + " | ".join(f"crown at lambda {x:g} (mm)" for x in lams) + " | " +
             " | ".join(f"mean at {x:g} (mm)" for x in lams) + " | final cycling (steps) | final state | fallen perimeter particles |",
             "|---" * (2 * len(lams) + 4) + "|"]
    for path in cases:
        d = _case(path.stem)
        if d["name"].startswith("grc_"):
            continue
        at = [_release_at(d, x) for x in lams]
        st = d["stages"]["support_and_release"]
        lines.append(f"| {d['name']} | " + " | ".join(f"{1e3 * r['crown_inward_m']:.0f}" for r in at)
                     + " | " + " | ".join(f"{1e3 * r['mean_inward_m']:.0f}" for r in at)
                     + f" | {st['final_equilibrium_steps']} | {_final_state(d)} | "
                     + f"{d['summary']['fallen_particles']} |")
    return "\n".join(lines) + ("\n\nCases run before the settling criterion (commit "
                               "34e2418) show 'pre-settling run'; their crown is the mean "
                               "of its sector, since then the median.")


EFFECT_STUDIES = (("length", "length_m", "m"), ("number", "n_bolts", "bolts"),
                  ("overburden", "overburden_m", "m"), ("friction", "mu", ""),
                  ("normal_stiffness", "kn", "N/m^3"), ("shear_stiffness", "ks", "N/m^3"),
                  ("lambda_install", "lambda_install", ""))


def tunnel_effects() -> str:
    """Each parametric study's cases at seed 1: along the release (crown and mean at
    lambda 0.9 and 1, against the unsupported case of the same overburden and seed) and
    the final state (the wall's maximum, settled or not, fallen perimeter particles)."""
    s = pd.read_csv(REPO / "results/tunnel/summary.csv")
    s = s[s.seed == 1]
    none = {r.overburden_m: _case(r.case) for r in
            s[s.support == "none"].drop_duplicates("case").itertuples()
            if "_cyc" not in r.case and "_rel" not in r.case}
    lines = ["| study | value | crown at 0.9 (mm) | vs unsupported | mean at 0.9 (mm) | vs unsupported | crown at 1 (mm) | vs unsupported | final wall max (mm) | final state | fallen | largest bolt force (kN, slab) |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for study, column, unit in EFFECT_STUDIES:
        sub = s[(s.study == study) & (s.support == "bolts")].sort_values(column)
        if sub[column].nunique() < 2:
            continue
        for r in sub.itertuples():
            d = _case(r.case)
            ref = none.get(r.overburden_m)

            def vs(lam, key):
                if ref is None:
                    return "-"
                return _pct(_release_at(d, lam)[key] / _release_at(ref, lam)[key] - 1.0)
            wall = getattr(r, "max_wall_inward_m", float("nan"))
            lines.append(f"| {study} | {getattr(r, column):g} {unit} | "
                         f"{1e3 * _release_at(d, 0.9)['crown_inward_m']:.0f} | {vs(0.9, 'crown_inward_m')} | "
                         f"{1e3 * _release_at(d, 0.9)['mean_inward_m']:.0f} | {vs(0.9, 'mean_inward_m')} | "
                         f"{1e3 * _release_at(d, 1.0)['crown_inward_m']:.0f} | {vs(1.0, 'crown_inward_m')} | "
                         f"{1e3 * wall:.0f} | {_final_state(d)} | {r.fallen_particles} | "
                         f"{r.max_bolt_force_N / 1e3:.0f} |")
    return "\n".join(lines)


def _ground_kind(data: dict) -> str:
    """'built' or 'reloaded': studies/tunnel/trend_report.ground_kind, the one place of
    the rule (a study script, so loaded from its file)."""
    import importlib.util
    global _TREND_REPORT
    if _TREND_REPORT is None:
        spec = importlib.util.spec_from_file_location(
            "trend_report", REPO / "studies" / "tunnel" / "trend_report.py")
        _TREND_REPORT = importlib.util.module_from_spec(spec)
        spec.loader.exec_module(_TREND_REPORT)
    return _TREND_REPORT.ground_kind(data)


_TREND_REPORT = None


LAMBDAS = (0.6, 0.9, 1.0)


def _resolution_runs(trends: "pd.DataFrame", floor: bool = True) -> "pd.DataFrame":
    """What one case resolves: the rows of release_trends.csv that trend_report.py marks as
    the noise floor's (``floor_run``: the basic case of seed 1 and its bolt mass x0.99 and
    x1.01 on a built ground, runs that differ by nothing the crown should feel) and that
    have a reference. floor=False: its ``mass_scaling_run`` rows instead (every bolt-mass
    run of seed 1 on a built ground, x1/4 to x4: the mass scaling's range)."""
    t = trends[trends["floor_run" if floor else "mass_scaling_run"].astype(bool)]
    return t.dropna(subset=[f"crown_change_at_{x:g}" for x in LAMBDAS])


def tunnel_trends() -> str:
    """Each parametric study along the release with the rigid bolt (release_trends.csv,
    studies/tunnel/trend_report.py): the crown's change against the same ground's
    unsupported case at lambda 0.6, 0.9 and 1, seed by seed, and the final state; the
    bolt-mass runs' range first (what one case resolves)."""
    t = pd.read_csv(REPO / "results/tunnel/release_trends.csv")
    t = t[t.bolt_model == "rigid"]
    lams = LAMBDAS
    noise = _resolution_runs(t)
    if len(noise) > 1:
        def span(runs):
            return " / ".join(f"{100 * runs[f'crown_change_at_{x:g}'].min():+.1f} to "
                              f"{100 * runs[f'crown_change_at_{x:g}'].max():+.1f}%"
                              for x in lams)
        mass = _resolution_runs(t, floor=False)
        resolution = ("Resolution: the basic case of seed 1 and its bolt mass "
                      + ", ".join(f"x{v:g}" for v in sorted(noise.value) if v != 1.0)
                      + f" at lambda 0.6 / 0.9 / 1 span {span(noise)} against the "
                      "unsupported case"
                      + (f"; with the mass scaling's range (x{mass.value.min():g} to "
                         f"x{mass.value.max():g}) {span(mass)}." if len(mass) > len(noise)
                         else "."))
    else:
        resolution = ("Resolution: not measured on a built ground yet (the bolt-mass variants "
                      "of the basic case, what one case resolves, ran on reloaded grounds, and "
                      "their reloaded reference is no longer stored).")
    lines = [resolution, "",
             "| study | value | seed | ground | crown at 0.6 | at 0.9 | at 1 (vs unsupported) | final state | wall max (m) | revision |",
             "|---|---|---|---|---|---|---|---|---|---|"]
    rows = t[t.study != "bolt_mass"].sort_values(["study", "value", "seed"])
    shared = rows.case.value_counts()
    shared = set(shared[shared > 1].index)  # the basic case, in every study's table
    rows = rows.assign(study=[("basic (every study)" if c in shared else s)
                              for s, c in zip(rows.study, rows.case)]).drop_duplicates("case")
    rows = rows.assign(first=rows.study != "basic (every study)").sort_values(
        ["first", "study", "value", "seed"])
    for r in rows.to_dict("records"):
        changes = [_pct(r[f"crown_change_at_{x:g}"]) if pd.notna(r[f"crown_change_at_{x:g}"])
                   else "no reference" for x in lams]
        value = "-" if r["study"].startswith("basic") else f"{r['value']:g}"
        lines.append(f"| {r['study']} | {value} | {r['seed']} | {r.get('ground', '-')} | "
                     + " | ".join(changes)
                     + f" | {'settled' if r['final_settled'] else 'moving'} | "
                     f"{r['wall_max_m']:.2f} | {r['git_revision']} |")
    if rows[[f"crown_change_at_{x:g}" for x in lams]].isna().any(axis=None):
        lines.append("\nno reference: the unsupported case of the same kind of ground (built "
                     "or reloaded), release and pause (readings.reference_key) is not stored.")
    return "\n".join(lines)


def effects_against_basic(trends: "pd.DataFrame", basic_name, is_stale) -> tuple:
    """(band, rows) of tunnel_built_effects. ``trends``: release_trends.csv's rows;
    ``basic_name(seed)``: the basic case's name; ``is_stale(case)``: tools/stale.py's word.
    band: {lambda: points} the range of the bolt-mass runs of seed 1 (None when fewer than
    two). rows: per study and value, its seeds and, per lambda, the seed-by-seed
    differences from the basic case (points), their stale marks, mean, and the count beyond
    the band with the mean's sign. A seed whose basic case is not stored is left out."""
    t = trends[(trends.bolt_model == "rigid") & (trends.ground == "built")].dropna(
        subset=[f"crown_change_at_{x:g}" for x in LAMBDAS])
    noise = _resolution_runs(t)
    if len(noise) < 2:
        return None, []
    band = {x: 100 * float(np.ptp(noise[f"crown_change_at_{x:g}"])) for x in LAMBDAS}
    basic = {int(r["seed"]): r for _, r in t.drop_duplicates("case").iterrows()
             if r["case"] == basic_name(int(r["seed"]))}
    variants = t[(t.study != "bolt_mass") & ~t.case.isin([basic_name(s) for s in basic])
                 & t.seed.isin(list(basic))]
    rows = []
    for (name, value), g in variants.sort_values(["study", "value", "seed"]).groupby(
            ["study", "value"], sort=False):
        seeds = [int(s) for s in g.seed]
        marks = [is_stale(c) or is_stale(basic_name(s)) for c, s in zip(g.case, seeds)]
        per_lambda = {}
        for x in LAMBDAS:
            col = f"crown_change_at_{x:g}"
            diffs = [100 * (r[col] - basic[s][col]) for s, (_, r) in zip(seeds, g.iterrows())]
            mean = float(np.mean(diffs))
            beyond = sum(abs(d) > band[x] and np.sign(d) == np.sign(mean) for d in diffs)
            per_lambda[x] = dict(diffs=diffs, mean=mean, beyond=int(beyond))
        rows.append(dict(study=name, value=value, seeds=seeds, stale=marks, **{
            f"at_{x:g}": per_lambda[x] for x in LAMBDAS}))
    return band, rows


def tunnel_built_effects() -> str:
    """Each parametric value on built grounds against the basic case of the same seed
    (release_trends.csv, effects_against_basic): the crown's change against the
    unsupported case minus the basic case's, in points, seed by seed, at lambda 0.6, 0.9
    and 1; their mean; and in how many seeds the difference is beyond what one case
    resolves, with the mean's sign. A case or basic case that tools/stale.py calls stale
    is marked *: it ran code that has changed since."""
    from yade_scripts.tunnel import study
    reference = next(r for r in study.read_table(REPO / "studies/tunnel/support.table")
                     if r["support"] == "bolts")
    band, rows = effects_against_basic(
        pd.read_csv(REPO / "results/tunnel/release_trends.csv"),
        lambda seed: study.case_name(dict(reference, seed=seed)),
        lambda case: reason_for(REPO / "results/tunnel/cases" / f"{case}.json") is not None)
    if band is None:
        return "(what one case resolves is not measured on built grounds yet)"
    out = []
    for r in rows:
        cells = []
        for x in LAMBDAS:
            e = r[f"at_{x:g}"]
            cells.append(" / ".join(f"{d:+.1f}{'*' if m else ''}"
                                    for d, m in zip(e["diffs"], r["stale"]))
                         + f" (mean {e['mean']:+.1f}; {e['beyond']} of {len(e['diffs'])})")
        out.append(f"{r['study']} | {r['value']:g} | {', '.join(map(str, r['seeds']))} | "
                   + " | ".join(cells))
    return ("What one case resolves (the range of the basic case of seed 1 and its bolt mass "
            "x0.99 and x1.01): " + " / ".join(f"{band[x]:.1f}" for x in LAMBDAS)
            + " points at lambda 0.6 / 0.9 / 1.\n\n"
            + _table("study | value | seeds | lambda 0.6: minus the basic case, points, seed by "
                     "seed (mean; how many beyond the band with its sign) | 0.9 | 1", out))


def tunnel_seeds() -> str:
    """Every bolted case run at more than one seed, seed by seed: the crown at lambda 0.9
    against the unsupported case of the same overburden and seed, and the crown's wall
    at the final state (wall.csv); then the seed spread (std / mean) of the basic and
    unsupported cases at lambda 0.9."""
    s = _summary_with_wall().drop_duplicates("case")
    s = s[~s.case.str.contains("_cyc|_rel|_mass|_cap|_d1_")]
    none = {(r.overburden_m, r.seed): _case(r.case)
            for r in s[s.support == "none"].itertuples()}
    bolts = s[s.support == "bolts"].assign(key=lambda t: t.case.str.replace(r"_s\d+$", "",
                                                                            regex=True))
    seeds = (1, 2, 3)
    rows = []
    for key, g in bolts.groupby("key"):
        if g.seed.nunique() < 2:
            continue
        cells = []
        for seed in seeds:
            r = g[g.seed == seed]
            if r.empty:
                cells.append("-")
                continue
            r = r.iloc[0]
            crown = _release_at(_case(r.case), 0.9)["crown_inward_m"]
            ref = none.get((r.overburden_m, seed))
            vs = ("no unsupported case" if ref is None else
                  _pct(crown / _release_at(ref, 0.9)["crown_inward_m"] - 1.0))
            cells.append(f"{1e3 * crown:.0f} mm ({vs}); {r.crown_wall_m:.1f} m")
        rows.append(f"{key} | " + " | ".join(cells))
    table = _table("bolted case | " + " | ".join(
        f"seed {k}: crown at 0.9 (vs unsupported); final crown wall" for k in seeds), rows)
    spread = []
    for name, prefix in (("basic bolts", "bolts7_L8_ob86_mu0.83_kn2e08_ks9e07_lam0.3"),
                         ("unsupported", "none_ob86_lam0.3")):
        runs = [_case(f"{prefix}_s{k}") for k in seeds]
        for key in ("crown_inward_m", "mean_inward_m"):
            v = np.array([_release_at(d, 0.9)[key] for d in runs])
            spread.append(f"{name}, 86 m | {key.split('_')[0]} | "
                          f"{' / '.join(f'{1e3 * x:.0f}' for x in v)} | "
                          f"{v.std(ddof=1) / v.mean():.2f}")
    return table + "\n\n" + _table("case | at lambda 0.9 | seeds 1 / 2 / 3 (mm) | std / mean",
                                     spread)


def tunnel_means() -> str:
    """The bolt's mass and stiffness, the release rate and the time step against the
    study's own case of the same support, seed and bolt model: along the release (crown at
    lambda 0.6, 0.9 and 1; the wall mean at 1) and at the final state (the wall's
    maximum). The rigid bolt's and the
    unsupported case's reference is the support table's case of that seed; the bonded
    chain's, the bolt_stiffness table's default cap at mass factor 1 (seed 1)."""
    from yade_scripts.tunnel.parameters import BOLT_STIFFNESS_CAP_N_PER_M
    from yade_scripts.tunnel.study import OPTIONAL_COLUMNS, case_wall
    s = _summary_with_wall()
    lams = (0.6, 0.9, 1.0)
    checks = []
    # summary.csv has no column for the step's safety factor: each case's row holds it.
    s = s.assign(timestep_safety=[float(_case(c)["row"].get(
        "timestep_safety", OPTIONAL_COLUMNS["timestep_safety"])) for c in s.case])
    for study, column, unit in (("bolt_mass", "bolt_mass_factor", "x"),
                                ("bolt_stiffness", "bolt_stiffness_cap", "N/m per m"),
                                ("release_rate", "release_time_s", "s per unit lambda"),
                                ("timestep", "timestep_safety", "of the stable step")):
        rows = s[s.study == study].sort_values(["support", "seed", column, "bolt_mass_factor"],
                                               ascending=[False, True, True, True])
        for r in rows.itertuples():
            # A cap run at another mass factor says so (the stiffness alone, at one mass).
            extra = (f" at bolt mass factor {r.bolt_mass_factor:.3g}"
                     if study != "bolt_mass" and r.bolt_mass_factor != 1.0 else "")
            who = ("unsupported, " if r.support == "none" else "") + f"seed {r.seed}"
            checks.append((study, f"{getattr(r, column):g} {unit}{extra}", who, _case(r.case), r))
    refs = {}
    for r in s[s.study == "support"].itertuples():
        d = _case(r.case)
        refs[(r.support, r.seed, bolt_model(d) or "-")] = d
    for study, _, _, d, r in checks:
        if (study == "bolt_stiffness" and (bolt_model(d) or '-') == "bonded"
                and r.bolt_stiffness_cap == BOLT_STIFFNESS_CAP_N_PER_M and r.bolt_mass_factor == 1.0):
            refs.setdefault(("bolts", r.seed, "bonded"), d)
    lines = ["| check | value | case | bolt model | crown at lambda 0.6 / 0.9 / 1 (mm) | change | "
             "mean at lambda 1 (mm) | change | final wall max (mm) | final state | "
             "largest bolt force (kN, slab) | revision |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for study, value, who, d, r in checks:
        ref = refs.get((r.support, r.seed, bolt_model(d) or "-"))
        if ref is not None and _ground_kind(ref) != _ground_kind(d):
            ref = None  # a built ground against a reloaded one
        crowns = [_release_at(d, x)["crown_inward_m"] for x in lams]
        mean, wall = _release_at(d, 1.0)["mean_inward_m"], case_wall(d)["max_wall_inward_m"]
        if ref is None:
            crown_change = mean_change = "-"
        else:
            crown_change = " / ".join(f"{100 * (c / _release_at(ref, x)['crown_inward_m'] - 1):+.1f}"
                                      for c, x in zip(crowns, lams)) + "%"
            mean_change = _pct(mean / _release_at(ref, 1.0)["mean_inward_m"] - 1)
        lines.append(f"| {study} | {value} | {who} | {(bolt_model(d) or '-')} | "
                     + " / ".join(f"{1e3 * c:.0f}" for c in crowns) + f" | {crown_change} | "
                     f"{1e3 * mean:.0f} | {mean_change} | {1e3 * wall:.0f} | "
                     f"{_final_state(d)} | {d['summary']['max_bolt_force_N'] / 1e3:.0f} | "
                     f"{str(d.get('git_revision'))[:7]} |")
    return "\n".join(lines) + ("\n\nchange: against the study's own case of the same support, "
                               "seed and bolt model (rigid and unsupported: the support "
                               "table's, released at 12 s per unit lambda with mass factor 1; "
                               "bonded: the bolt_stiffness table's default cap at mass factor "
                               "1); - where that case is not stored, or is on the other "
                               "kind of ground (built in the case's process or reloaded).")


def tunnel_cost() -> str:
    """Wall time per case (each case once, whatever the studies that share it), split into
    its ground (stage 1) and the rest. A case either built its own ground, reloaded a saved
    one (before 2026-12-24), or was forked from a ground built once for several cases
    (studies/tunnel/shared_ground.py: its own wall time is after the ground, the build is
    shared)."""
    s = pd.read_csv(REPO / "results/tunnel/summary.csv").drop_duplicates("case")
    per = []
    for name in s.case:
        st = _case(name)["stages"]
        g, total = st["ground"], st["total"]
        kind = "shared" if g.get("shared") else ("loaded" if g.get("loaded") else "own")
        ground_s = g["wall_s"] if kind == "own" else 0.0      # the wall time this case built
        per.append({"kind": kind, "wall_s": total["wall_s"], "ground_s": ground_s,
                    "after_s": total["wall_s"] - ground_s,
                    # a loaded ground's steps are not in the total; a built one's are
                    "steps_after": total["steps"] - (0 if kind == "loaded" else g["steps"]),
                    "build": (round(g["shared_build_wall_s"], 3), g["shared_by_cases"])
                    if kind == "shared" else None})
    t = pd.DataFrame(per)
    ms = 1e3 * t.after_s / t.steps_after
    rows = [("cases", f"{len(t)}"),
            ("wall time per case, median (min)", f"{t.wall_s.median() / 60:.1f}"),
            ("wall time per case, range (min)", f"{t.wall_s.min() / 60:.1f} - {t.wall_s.max() / 60:.1f}"),
            ("steps per case after the ground, median", f"{t.steps_after.median():.0f}"),
            ("ms per step after the ground, median (range)",
             f"{ms.median():.1f} ({ms.min():.1f} - {ms.max():.1f})"),
            ("sum of the cases' wall times (h)", f"{t.wall_s.sum() / 3600:.2f}")]
    for kind, what in (("own", "built their own ground"), ("loaded", "reloaded a saved ground"),
                       ("shared", "forked from a shared ground")):
        k = t[t.kind == kind]
        if len(k):
            rows.append((f"cases that {what}: count, median wall time after the ground (min)"
                         + (", median ground (min)" if kind == "own" else ""),
                         f"{len(k)}, {k.after_s.median() / 60:.1f}"
                         + (f", {k.ground_s.median() / 60:.1f}" if kind == "own" else "")))
    builds = sorted({b for b in t.build if b is not None})
    if builds:
        rows.append(("shared grounds: wall time of each build (min), cases it was built for (an interrupted run forks fewer)",
                     "; ".join(f"{w / 60:.1f}, {n}" for w, n in builds)))
        rows.append(("shared build per forked case, range (min)",
                     f"{min(w / n for w, n in builds) / 60:.2f} - "
                     f"{max(w / n for w, n in builds) / 60:.2f}"))
    return "\n".join(["| | |", "|---|---|"] + [f"| {a} | {b} |" for a, b in rows])


def tunnel_shared_runs() -> str:
    """Each run of studies/tunnel/shared_ground.py, read back from the cases it stored (no
    log needed): a case's date_utc is when it was saved, its wall_time_s is its own (after
    the ground) and stages.ground.shared_build_wall_s its ground's build. A run starts
    when its first ground's build starts and ends with its last case; cases of one
    revision belong to one run unless a case starts after every earlier one had ended.
    Only stored cases count: a reproduction written to scratch (--check-into) and a case
    that failed are not in the span's case count, though they took part of its time; nor
    is the time before the first build, when the grouping generates the packings that the
    machine's cache lacks (about 4 minutes a seed on a fresh machine, 2026-12-24)."""
    import datetime as dt
    per = []
    for path in (REPO / "results/tunnel/cases").glob("*.json"):
        d = _case(path.stem)
        g = d.get("stages", {}).get("ground", {})
        if not g.get("shared"):
            continue
        end = dt.datetime.strptime(d["date_utc"], "%Y-%m-%dT%H:%M:%SZ").replace(tzinfo=dt.timezone.utc).timestamp()
        per.append({"revision": d["git_revision"][:7], "end": end, "wall": d["wall_time_s"],
                    "start": end - d["wall_time_s"],
                    "ground": (d["seed"], round(g["shared_build_wall_s"], 3)),
                    "build": g["shared_build_wall_s"]})
    if not per:
        return "(no case forked from a shared ground yet)"
    runs = []
    for c in sorted(per, key=lambda c: (c["revision"], c["start"])):
        r = runs[-1] if runs else None
        if r is None or r[0]["revision"] != c["revision"] or \
                c["start"] - c["build"] > max(x["end"] for x in r):
            runs.append([c])
        else:
            r.append(c)
    lines = ["| revision | run started (UTC) | stored cases | grounds (seed: build s) | case wall (s), median (range) | span (min) | cores busy on average | wall per stored case (min) |",
             "|---|---|---|---|---|---|---|---|"]
    for r in sorted(runs, key=lambda r: min(c["start"] - c["build"] for c in r)):
        start = min(c["start"] - c["build"] for c in r)
        span = max(c["end"] for c in r) - start
        grounds = sorted({c["ground"] for c in r})
        walls = pd.Series([c["wall"] for c in r])
        busy = (walls.sum() + sum(b for _, b in grounds)) / span
        lines.append(f"| {r[0]['revision']} | {dt.datetime.fromtimestamp(start, dt.timezone.utc):%Y-%m-%d %H:%M} | "
                     f"{len(r)} | {', '.join(f'{s}: {b:.0f}' for s, b in grounds)} | "
                     f"{walls.median():.0f} ({walls.min():.0f} - {walls.max():.0f}) | "
                     f"{span / 60:.0f} | {busy:.2f} | {span / 60 / len(r):.1f} |")
    return "\n".join(lines)


def tunnel_final_budget() -> str:
    """The final stage's simulated time per budget rule, support and interface kn, over the
    cases forked from shared grounds: dt (s), the release's steps (set in seconds:
    release_time_s / dt) and the final stage's time (s). Until bc543d6 the budget was
    20,000 steps, so its time was 20,000 x dt, and dt falls with the bolts and the
    interface's normal stiffness; since then it is 25 s of simulated time (a case that
    records final_budget_steps)."""
    groups = {}
    for path in (REPO / "results/tunnel/cases").glob("*.json"):
        d = _case(path.stem)
        if not d.get("stages", {}).get("ground", {}).get("shared"):
            continue
        stage = d["stages"]["support_and_release"]
        final = stage["final_equilibrium_steps"]
        dt_s = d["stages"]["total"]["dt_s"]
        support = d["row"]["support"]
        kn = float(d["row"]["kn"]) if support == "bolts" else None
        rule = "in time" if "final_budget_steps" in stage else "20,000 steps"
        groups.setdefault((rule, support, kn), []).append(
            (dt_s, stage["steps"] - final, stage.get("final_time_s", final * dt_s)))
    rows = []
    for (rule, support, kn), v in sorted(groups.items(),
                                         key=lambda g: (g[0][0], g[0][1], g[0][2] or 0)):
        dt_s, release, budget = (np.array(c) for c in zip(*v))
        rows.append(f"{rule} | {support} | {'-' if kn is None else f'{kn:g}'} | {len(v)} | "
                    f"{dt_s.min():.3g} - {dt_s.max():.3g} | {np.median(release):.0f} | "
                    f"{budget.min():.1f} - {budget.max():.1f}")
    return _table("budget | support | interface kn (N/m^3) | cases | dt (s) | release steps, "
                  "median | final stage (s; up to the budget, less where a case settled)", rows)


def tunnel_grounds() -> str:
    """Each seed's geostatic ground: particles and K0 (summary.csv), and how long stage 1
    ran in the stored cases at the study's step (their ground records: the steps of the
    ramp and settling, times the step; every distinct value, so a ground that stopped at
    another count would show)."""
    import json
    from yade_scripts.tunnel.parameters import StageControl
    study_safety = StageControl().timestep_safety
    settled = {}
    for path in sorted((REPO / "results/tunnel/cases").glob("*.json")):
        d = json.loads(path.read_text())
        g = d.get("ground") or {}
        if (g.get("hydrostatic_stress_Pa") is not None or not g.get("steps") or not g.get("dt_s")
                or float(d["row"].get("timestep_safety", study_safety)) != study_safety):
            continue
        settled.setdefault(int(d["row"]["seed"]), set()).add(
            (int(g["steps"]), round(g["steps"] * g["dt_s"], 1)))
    s = pd.read_csv(REPO / "results/tunnel/summary.csv").drop_duplicates("seed")
    lines = ["| seed | rock particles after the excavation | K0 = sigma_h / sigma_v at mid-depth "
             "| stage 1 at the study's step: steps (s), every stored case |", "|---|---|---|---|"]
    for r in s.sort_values("seed").itertuples():
        runs = ", ".join(f"{n} ({t:.1f})" for n, t in sorted(settled.get(int(r.seed), ())))
        lines.append(f"| {r.seed} | {r.particles} | {r.K0_mid_depth:.3f} | {runs or '-'} |")
    return "\n".join(lines)


def tunnel_bolts() -> str:
    """Every bolted case's bolts at the final state (cases/<case>.json): the largest
    tension and compression along any bolt (N, the slab's 2D bolt), how many bolts carry
    compression somewhere, the largest interface slip (m)."""
    import numpy as np
    lines = ["| case | final state | largest tension (MN) | largest compression (MN) | bolts with compression | largest slip (m) |",
             "|---|---|---|---|---|---|"]
    for path in sorted((REPO / "results/tunnel/cases").glob("bolts*.json")):
        d = _case(path.stem)
        if not d["bolts"]:
            continue
        tension = [np.asarray(b["tension_N"], float) for b in d["bolts"]]
        slip = [np.abs(np.asarray(b["slip_m"], float)) for b in d["bolts"] if len(b["slip_m"])]
        lines.append(f"| {d['name']} | {_final_state(d)} | {max(t.max() for t in tension) / 1e6:.2f} | "
                     f"{min(t.min() for t in tension) / 1e6:.2f} | "
                     f"{sum(t.min() < 0 for t in tension)} of {len(tension)} | "
                     f"{max(x.max() for x in slip):.2f} |")
    return "\n".join(lines)


BASIC_BOLTS = {"n_bolts": 7, "length_m": 8.0, "mu": 0.83, "kn": 2e8, "ks": 9e7,
               "lambda_install": 0.3, "bolt_mass_factor": 1.0}


def tunnel_outcome() -> str:
    """Unsupported against the basic bolt system (7 x 8 m, Table 2 interface, installed
    at lambda 0.3, default time-step means) over every cover and seed run with the
    settling criterion: ranges of the final state's wall readings."""
    s = _summary_with_wall().drop_duplicates("case")
    s = s[s.case.map(lambda c: "final_wall_speed_m_per_s" in
                     _case(c)["stages"]["support_and_release"])]
    basic = s[(s.support == "bolts") & (s.bolt_stiffness_cap == s.bolt_stiffness_cap.median())]
    for k, v in BASIC_BOLTS.items():
        basic = basic[basic[k].astype(float) == v]
    groups = {"unsupported": s[s.support == "none"], "basic bolts (7 x 8 m)": basic}
    lines = ["| support | cases (cover m, seed) | settled | wall max (m) | crown (m) | crown sectors with no wall | cracked radius (m) | perimeter particles cut loose (of 33) |",
             "|---|---|---|---|---|---|---|---|"]
    for label, g in groups.items():
        crown = g.crown_wall_m.astype(float)
        cases = ", ".join(f"{r.overburden_m:g}/{r.seed}" for r in
                          g.sort_values(["overburden_m", "seed"]).itertuples())

        def rng(v, f="{:.1f}"):
            v = v.astype(float).dropna()
            return (f.format(v.min()) + " - " + f.format(v.max())) if len(v) else "-"
        lines.append(f"| {label} | {cases} | {int(g.final_settled.astype(bool).sum())} of {len(g)} | "
                     f"{rng(g.max_wall_inward_m)} | {rng(crown)} | {int(crown.isna().sum())} | "
                     f"{rng(g.cracked_radius_m, '{:.0f}')} | {rng(g.fallen_particles, '{:.0f}')} |")
    return "\n".join(lines)


def tunnel_kirsch() -> str:
    """The elastic (Kirsch) tangential stress at the crown and the sidewalls of the
    unsupported opening for each seed's measured K0, at the tunnel centre's depth, against
    the calibrated rock's strengths: why the wall fails where it does."""
    s = pd.read_csv(REPO / "results/tunnel/summary.csv")
    m = pd.read_csv(REPO / "results/calibration/materials.csv")
    rock = m[m.material == "tunnel_rock"].set_index("property").achieved.astype(float)
    ucs, tensile = rock["ucs"], rock["tensile_strength"]
    lines = ["| seed | K0 | overburden (m) | sigma_v at the centre (MPa) | crown: (3 K0 - 1) sigma_v (MPa) | sidewalls: (3 - K0) sigma_v (MPa) | sidewall / UCS |",
             "|---|---|---|---|---|---|---|"]
    for r in s.drop_duplicates(["seed", "overburden_m"]).sort_values(["overburden_m", "seed"]).itertuples():
        p = _case(r.case)["parameters"]
        depth = r.overburden_m + 0.5 * p["geometry"]["tunnel_diameter_m"]
        sv = p["bulk_density_kg_m3"] * p["gravity_m_per_s2"] * depth
        lines.append(f"| {r.seed} | {r.K0_mid_depth:.3f} | {r.overburden_m:g} | {sv / 1e6:.2f} | "
                     f"{(3 * r.K0_mid_depth - 1) * sv / 1e6:+.2f} | {(3 - r.K0_mid_depth) * sv / 1e6:.2f} | "
                     f"{(3 - r.K0_mid_depth) * sv / ucs:.0f} |")
    return "\n".join(lines) + (f"\n\nThe rock's UCS is {ucs / 1e6:.3f} MPa and its tensile strength "
                               f"{tensile / 1e6:.3f} MPa (results/calibration/materials.csv); "
                               "negative: tension. K0 is measured at mid-depth.")


def ablation() -> str:
    """Each PIM correction alone off: its largest measured effect either way
    (results/interface/ablation.csv; effect = error off - error on, measurable as the
    study defines it)."""
    a = pd.read_csv(REPO / "results/interface/ablation.csv")
    a = a[(a.corrections_off != "none")]
    lines = ["| correction off | measurable effects | largest error it removes | largest error it adds |",
             "|---|---|---|---|"]
    for name, sub in a.groupby("corrections_off", sort=False):
        m = sub[sub.measurable.astype(str) == "True"]

        def pick(frame, largest):
            if frame.empty:
                return "-"
            r = frame.loc[frame.error_removed.idxmax() if largest else frame.error_removed.idxmin()]
            return (f"{abs(r.error_removed):.3f} ({r.case}: {r.metric}, "
                    f"{r.error_all_on:.3g} -> {r.error_this_off:.3g})")
        lines.append(f"| {name} | {len(m)} | {pick(m[m.error_removed > 0], True)} | "
                     f"{pick(m[m.error_removed < 0], False)} |")
    return "\n".join(lines)


def rate_checks() -> str:
    r = pd.read_csv(REPO / "results/calibration/rate_checks.csv")
    r = r[r.packings.notna()]
    lines = ["| material | test | confining (MPa) | seeds | change of the mean peak at half the rate | largest single seed | below 2% |",
             "|---|---|---|---|---|---|---|"]
    for x in r.itertuples():
        lines.append(f"| {x.material} | {x.kind} | {float(x.confining_stress_Pa) / 1e6:g} | "
                     f"{int(x.packings)} | {100 * float(x.rel_change):.2f}% | "
                     f"{100 * float(x.max_single_packing_change):.2f}% | {x.below_2_percent} |")
    return "\n".join(lines)


def seed_spread() -> str:
    s = pd.read_csv(REPO / "results/calibration/seed_spread.csv")
    s = s[s.seed == "std_over_mean"]
    lines = ["| material | property | std / mean over seeds 1-3 |", "|---|---|---|"]
    for x in s.itertuples():
        lines.append(f"| {x.material} | {x.property} | {100 * float(x.value):.1f}% |")
    return "\n".join(lines)


def _range(values, fmt="{:.3f}") -> str:
    """'x' for one value, 'lo-hi' for several (over the seeds of a row)."""
    lo, hi = fmt.format(float(min(values))), fmt.format(float(max(values)))
    return lo if lo == hi else f"{lo}-{hi}"


def shear_lag() -> str:
    """Progressive slip against the grouted-bolt closed form (results/interface/
    shear_lag.csv): each set of corrections and size, the range over its seeds."""
    t = pd.read_csv(REPO / "results/interface/shear_lag.csv")
    cols = ("head_stiffness_over_analytic", "peak_over_analytic",
            "axial_force_rms_error_over_peak")
    lines = ["| corrections | mean diameter (m) | seeds | head stiffness / closed form | "
             "peak / closed form | axial force RMS error / peak | all within 5% |",
             "|---|---|---|---|---|---|---|"]
    for (corr, d), g in t.groupby(["corrections", "mean_diameter_m"], sort=False):
        ok = ((g[cols[0]] - 1).abs().max() <= 0.05 and (g[cols[1]] - 1).abs().max() <= 0.05
              and g[cols[2]].max() <= 0.05)
        lines.append(f"| {corr} | {d:g} | {len(g)} | {_range(g[cols[0]])} | "
                     f"{_range(g[cols[1]])} | {_range(g[cols[2]])} | {'yes' if ok else 'no'} |")
    return "\n".join(lines)


def interface_boundary() -> str:
    """The interface direct shear read from the boundary (results/interface/boundary.csv):
    each set of corrections and size at 0 deg, the range over its seeds; then the largest
    change over the bolt directions of one packing (boundary_angles.csv).

    The last column divides k_s / input by footprint_over_width (boundary_diagnostics.csv,
    the bolt length the block's particles touch as laid, over W): the stiffness per metre of
    bolt the specimen touches. It tells a law that is too soft from a coarse specimen whose
    particles do not reach the ends of W."""
    t = pd.read_csv(REPO / "results/interface/boundary.csv")
    diag = pd.read_csv(REPO / "results/interface/boundary_diagnostics.csv")
    key = ["corrections", "mean_diameter_m", "seed", "angle_deg"]
    t = t.merge(diag[key + ["footprint_over_width"]], on=key, how="left", validate="1:1")
    t["ks_over_input_per_footprint"] = t.ks_over_input / t.footprint_over_width
    cols = ("peak_over_expected", "after_2d_over_expected", "ks_over_input")
    lines = ["| corrections | mean diameter (m) | particles | seeds | peak / (mu sigma_n + c) | "
             "after 2 d / (mu sigma_n + c) | k_s / input | all within 3% | "
             "footprint / W | k_s / input over footprint / W |",
             "|---|---|---|---|---|---|---|---|---|---|"]
    first = t[t.angle_deg == t.angle_deg.min()]
    for (corr, d), g in first.groupby(["corrections", "mean_diameter_m"], sort=False):
        ok = all((g[c] - 1).abs().max() <= 0.03 for c in cols)
        lines.append(f"| {corr} | {d:g} | {int(g.particles.mean())} | {len(g)} | "
                     f"{_range(g[cols[0]])} | {_range(g[cols[1]])} | {_range(g[cols[2]])} | "
                     f"{'yes' if ok else 'no'} | {_range(g.footprint_over_width)} | "
                     f"{_range(g.ks_over_input_per_footprint)} |")
    revisions = sorted({r["git_revision"] for r in json.loads(
        (REPO / "results/interface/boundary_provenance.json").read_text())["runs"]})
    clean = len(revisions) == 1 and not revisions[0].endswith("-dirty")
    short = [r[:7] + ("-dirty" if r.endswith("-dirty") else "") for r in revisions]
    lines += ["", f"Runs from {', '.join(short)} ({len(t)} tests; "
              f"{'one clean revision' if clean else 'not one clean revision'})."]
    path = REPO / "results/interface/boundary_angles.csv"
    a = pd.read_csv(path) if path.exists() and path.stat().st_size > 1 else pd.DataFrame()
    if len(a):
        lines += ["", "| corrections | mean diameter (m) | angles (deg) | largest change of "
                  "peak | of after 2 d | of k_s (relative to the first angle) |",
                  "|---|---|---|---|---|---|"]
        for x in a.itertuples():
            lines.append(f"| {x.corrections} | {x.mean_diameter_m:g} | {x.angles_deg} | "
                         f"{100 * x.peak_over_expected_max_rel_to_first_angle:.2f}% | "
                         f"{100 * x.after_2d_over_expected_max_rel_to_first_angle:.2f}% | "
                         f"{100 * x.ks_over_input_max_rel_to_first_angle:.2f}% |")
    return "\n".join(lines)


def table1_mechanisms() -> str:
    """Pull-out with Table 1's interface (c = 0) and the normal-stress mechanisms
    (results/pullout/table1_mechanisms/summary.csv): each run's peak, its displacement and
    the load at the lab's displacement (from the run's curve)."""
    d = REPO / "results/pullout/table1_mechanisms"
    t = pd.read_csv(d / "summary.csv")
    peak_lab, disp_lab = _lab_targets("pullout")
    lines = [f"| psi (deg) | bolt | lateral stress (MPa) | peak (kN/m) | at (mm) | load at "
             f"{disp_lab:g} mm (kN/m) | failure | cracks (off the interface) | revision |",
             "|---|---|---|---|---|---|---|---|---|"]
    for x in t.sort_values(["confining_stress_Pa", "dilation_angle_deg"]).itertuples():
        curve = pd.read_csv(d / f"{x.case}.csv")
        at_lab = float(np.interp(disp_lab, curve.displacement_mm, curve.load_kN_per_m))
        lines.append(f"| {x.dilation_angle_deg:g} | {'included' if x.included else 'laid over'} | "
                     f"{x.confining_stress_Pa / 1e6:g} | {x.peak_kN_per_m:.1f} | "
                     f"{x.disp_at_peak_mm:.2f} | {at_lab:.1f} | {x.failure_mode} | "
                     f"{x.cracks} ({x.off_interface_cracks}) | {x.revision} |")
    return "\n".join(lines) + f"\n\nLab: {peak_lab:g} kN/m at {disp_lab:g} mm."


def table1_pullout_fit() -> str:
    """The pull-out by the paper's mechanism (results/pullout/table1_fit/fitted.json):
    psi and the slip limit fitted on the mean of seeds 1-3, each seed against the lab,
    and the load after the peak (the curve's shape, not fitted)."""
    d = REPO / "results/pullout/table1_fit"
    fit = json.loads((d / "fitted.json").read_text())
    f, peak_lab, disp_lab = fit["fitted"], *_lab_targets("pullout")
    rows = []
    for seed, v in sorted(fit["achieved_by_seed"].items()):
        curve = pd.read_csv(d / "runs" / f"{fit['best_run']}_s{seed}.csv")
        run = json.loads((d / "runs" / f"{fit['best_run']}_s{seed}.json").read_text())
        s = run["summary"]
        end = curve.iloc[-1]
        rows.append(f"{seed} | {v['peak_kN_per_m']:.1f} ({_pct(v['peak_kN_per_m'] / peak_lab - 1)})"
                    f" | {v['disp_at_peak_mm']:.2f} ({_pct(v['disp_at_peak_mm'] / disp_lab - 1)})"
                    f" | {end.load_kN_per_m:.1f} at {end.displacement_mm:.1f} | "
                    f"{s['failure_mode']} | {s['cracks']} ({s.get('off_interface_cracks')}) | "
                    f"{run['git_revision'][:7]}")
    a = fit["achieved"]
    rows.append(f"mean | {a['peak_kN_per_m']:.1f} ({_pct(fit['rel_errors']['peak_kN'])}) | "
                f"{a['disp_at_peak_mm']:.2f} ({_pct(fit['rel_errors']['disp_at_peak_mm'])}) | | | |")
    old = json.loads((REPO / "data/fitted/pullout.json").read_text())["seed_spread"]
    head = (f"psi = {f['interface_dilation_angle_deg']:.3g} deg over s_d = "
            f"{1e3 * f['interface_dilation_slip_limit_m']:.3g} mm, fitted in {fit['runs']} runs "
            f"of 3 seeds ({'accepted' if fit['accepted'] else 'not accepted'}: peak within 10%, "
            f"displacement within 25%; seed spread of the peak "
            f"{fit['seed_spread']['peak_kN_per_m_std']:.1f} kN/m; the cohesion fit's seeds, "
            f"data/fitted/pullout.json: {old['peak_kN_per_m_min']:.1f} to "
            f"{old['peak_kN_per_m_max']:.1f} kN/m). Lab: {peak_lab:g} kN/m at "
            f"{disp_lab:g} mm.\n\n")
    return head + _table("seed | peak (kN/m, vs lab) | at (mm, vs lab) | end of run (kN/m at mm) "
                         "| failure | cracks (off the interface) | revision", rows)


def table1_pullout_trends() -> str:
    """The figure 7 trends with the mechanism (results/pullout/table1_fit/sensitivity.csv):
    peak against each parameter, seed 1, psi and s_d kept."""
    t = pd.read_csv(REPO / "results/pullout/table1_fit/sensitivity.csv")
    rows = []
    for name, g in t.groupby("parameter", sort=False):
        g = g.sort_values("value")
        base = g[g.base].peak_kN_per_m.iloc[0]
        cells = "; ".join(f"{_stress(v) if name.endswith('_Pa') else f'{v:.3g}'}"
                          f"{' (fitted case)' if b else ''}: {p:.1f}"
                          for v, p, b in zip(g.value, g.peak_kN_per_m, g.base))
        span = g.peak_kN_per_m.max() / g.peak_kN_per_m.min() - 1
        at = " / ".join(f"{x:.2f}" for x in g.disp_at_peak_mm)
        rows.append(f"{name} | {cells} | {_pct(span)} | {at} | "
                    f"{', '.join(sorted(set(g.failure_mode)))} | "
                    f"{int(g.off_interface_cracks.max())} | {base:.1f}")
    lateral = t[t.parameter == "confining_stress_Pa"]
    slope = np.polyfit(lateral.value / 1e6, lateral.peak_kN_per_m, 1)[0] if len(lateral) > 1 \
        else float("nan")
    return (_table("parameter | peak (kN/m) at each value | max / min - 1 | at (mm), in the "
                   "same order | failure modes | most cracks off the interface | fitted case "
                   "(kN/m)", rows)
            + f"\n\nLateral stress: {slope:.1f} kN/m per MPa (least squares over its runs).")


def _lab_targets(test: str) -> tuple:
    """(peak kN/m, displacement mm) of a lab test, by the package's own reader."""
    sys.path.insert(0, str(REPO))
    from yade_scripts.lab.cases import lab_targets
    return lab_targets(test)


def methods_fits() -> str:
    """Each bolt method's back analysis in the pull-out (data/fitted/methods/, the PIM's
    data/fitted/pullout.json): the start (the PIM's fit over the method's installed area),
    the fitted values, what they achieved and in how many runs."""
    import json
    lines = ["| method | fitted | start -> fitted | achieved (kN/m at mm) | runs | accepted |",
             "|---|---|---|---|---|---|"]
    pim = json.loads((REPO / "data/fitted/pullout.json").read_text())
    files = [("pim", pim)] + [(p.stem.replace("pullout_", ""), json.loads(p.read_text()))
                              for p in sorted((REPO / "data/fitted/methods").glob("pullout_*.json"))]
    for method, f in files:
        start = f.get("parameters", {}).get("start", {})
        moves = "; ".join(f"{n.replace('interface_', '')}: "
                          + (f"{start[n]:.3g} -> " if n in start else "") + f"{v:.3g}"
                          for n, v in f["fitted"].items())
        a = f["achieved"]
        lines.append(f"| {method} | {', '.join(f['fitted'])} | {moves} | "
                     f"{a['peak_kN_per_m']:.1f} at {a['disp_at_peak_mm']:.2f}"
                     + (f" (mean of seeds {', '.join(str(k) for k in f['seeds'])})"
                        if len(f.get("seeds", ())) > 1 else " (seed 1)")
                     + f" | {f['runs']} | "
                     f"{'yes' if f['accepted'] else 'no'} |")
    return "\n".join(lines)


def methods_pareto() -> str:
    """The methods at each resolution (results/methods/pareto.csv): errors against the lab
    (mean over the seeds run, their range), particles, wall time, ms per step."""
    t = pd.read_csv(REPO / "results/methods/pareto.csv")
    lines = ["| method | d / mean diameter | seeds | particles | peak error | displacement error | "
             "pre-peak stiffness error | wall time (min) | ms per step | failure |",
             "|---|---|---|---|---|---|---|---|---|---|"]
    t = t.assign(o=t.method.map(METHOD_ORDER)).sort_values(["o", "refinement", "seed"])
    for (m, r), g in t.groupby(["method", "refinement"], sort=False):
        def rng(c):
            v = 100 * g[c]
            return (f"{v.mean():+.1f}%" if len(g) == 1
                    else f"{v.mean():+.1f}% ({v.min():+.1f} to {v.max():+.1f})")
        lines.append(f"| {m} | {r:g} | {','.join(str(s) for s in g.seed)} | "
                     f"{int(g.particles.mean()):,} | {rng('peak_error')} | {rng('disp_error')} | "
                     f"{rng('stiffness_error')} | {g.wall_s.mean() / 60:.1f} | "
                     f"{g.ms_per_step.mean():.2f} | {'/'.join(sorted(set(g.failure_mode)))} |")
    return "\n".join(lines)


def table1_deviation() -> str:
    """Where the lab cases depart from Table 1 (results/lab/table1_deviation.csv)."""
    t = pd.read_csv(REPO / "results/lab/table1_deviation.csv")

    def value(a, unit):
        try:
            return f"{float(a):.3g} {unit}".replace(" -", "")
        except ValueError:  # a flag (True / False)
            return str(a)
    return _table("test | parameter | used | Table 1 | ratio | why (measured)", (
        f"{x.test} | {x.parameter} | {value(x.used, x.unit)} | {value(x.table1, x.unit)} | "
        f"{'-' if pd.isna(x.ratio) else f'{x.ratio:.3g}'} | {x.why}" for x in t.itertuples()))


def methods_tunnel() -> str:
    """The basic tunnel case by method (results/methods/tunnel.csv)."""
    t = pd.read_csv(REPO / "results/methods/tunnel.csv")
    return _table(
        "method | final wall max (m), at angle | crown wall (m) | crown at lambda 0.9 (mm) | "
        "vs unsupported | settled | steps | wall time (min) | revision", (
            f"{x['method']} | {x['max_wall_inward_m']:.2f} at {x['angle_of_max_deg']:.0f} deg | "
            f"{x['crown_wall_m']:.2f} | {1e3 * x['crown_inward_at_lambda_0.9_m']:.0f} | "
            f"{100 * x['crown_0.9_vs_unsupported']:+.1f}% | "
            f"{'yes' if x['final_settled'] else 'no'} | {int(x['steps']):,} | "
            f"{x['wall_s'] / 60:.1f} | {str(x['git_revision'])[:7]}" for _, x in t.iterrows()))


def methods_stability() -> str:
    """The stability map (results/methods/stability.csv), one row per probe and method."""
    t = pd.read_csv(REPO / "results/methods/stability.csv")
    probes = {p: k for k, p in enumerate(("timestep", "sliding", "interface_stiffness",
                                          "density"))}
    t = t.assign(o=t.method.map(METHOD_ORDER), q=t.probe.map(probes)).sort_values(
        ["q", "o", "value"])
    return _table("probe | method | value | outcome | measured", (
        f"{x.probe} | {x.method} | {x.value:g} | {x.outcome} | {x.note}" for x in t.itertuples()))


def methods_scene_size() -> str:
    """The pull-out on reduced blocks (results/methods/scene_size_summary.csv), one row per
    block: means over the seeds +- standard error, changes against the full block."""
    t = pd.read_csv(REPO / "results/methods/scene_size_summary.csv")
    return _table(
        "block (mm) | seeds | particles (of full) | peak (kN/m) | vs full | displacement at "
        "peak (mm) | vs full | pre-peak stiffness vs full | failure | wall time (of full) | "
        "within 3%", (
            f"{1e3 * x.width_m:.0f} x {1e3 * x.height_m:.0f} | {x.seeds} | "
            f"{x.particles:,.0f} ({x.particles_over_full:.2f}) | "
            f"{x.peak_kN_per_m:.1f} +- {x.peak_kN_per_m_se:.1f} | {_pct(x.peak_change)} | "
            f"{x.disp_at_peak_mm:.2f} +- {x.disp_at_peak_mm_se:.2f} | "
            f"{_pct(x.disp_at_peak_change)} | {_pct(x.prepeak_stiffness_change)} | "
            f"{x.failure_modes} | {x.wall_over_full:.2f} | {'yes' if x.holds else 'no'}"
            for x in t.itertuples()))


def table1_shear() -> str:
    """Direct shear with Table 1's bolt bonds (results/shear/table1_mechanisms/summary.csv)."""
    t = pd.read_csv(REPO / "results/shear/table1_mechanisms/summary.csv")

    def first_break(x):
        if not isinstance(x.first_break_mode, str) or not x.first_break_mode:
            return "none"
        return (f"{x.first_break_mode} at {x.first_break_at_mm:.1f} mm, "
                f"{x.first_break_height_over_plane_mm:+.1f} mm from the plane")

    def end_use(x):
        if pd.isna(x.end_max_sigma_over_strength):
            return "-"
        return (f"{x.end_max_sigma_over_strength:.2g} / {x.end_max_tau_over_strength:.2g}")
    return _table(
        "case | peak (kN/m) | at (mm) | load at 15 mm (kN/m) | end (mm) | work to end (J/m) | "
        "failure | first bolt break | intact bonds at the end: sigma / sigma_c, tau / tau_c "
        "| cracks (near the bolt at the plane) | revision", (
            f"{x.case} | {x.peak_kN_per_m:.1f} | {x.disp_at_peak_mm:.1f} | "
            f"{x.load_at_15mm_kN_per_m:.1f} | {x.end_displacement_mm:.1f} | "
            f"{x.work_to_end_J_per_m:.0f} | {x.failure_mode} | {first_break(x)} | "
            f"{end_use(x)} | {x.cracks} ({x.cracks_near_bolt_at_plane}) | {x.revision[:7]}"
            for x in t.itertuples()))


def _ms_per_step(x) -> str:
    """'median (min-max)' in ms of a benchmark row."""
    return (f"{1e3 * x.median_seconds_per_step:.2f} ({1e3 * x.min_seconds_per_step:.2f}"
            f"-{1e3 * x.max_seconds_per_step:.2f})")


def bench() -> str:
    """The coupling benchmark (results/bench/coupling.csv, scaling.csv)."""
    t = pd.read_csv(REPO / "results/bench/coupling.csv")
    lines = ["| variant | particles | bolts | repeats | ms per step: median (min-max) | "
             "real / total interactions | interface contacts | over no bolts |",
             "|---|---|---|---|---|---|---|---|"]
    for x in t.itertuples():
        lines.append(f"| {x.variant} | {x.particles:,} | {x.bolts} | {x.repeats} | "
                     f"{_ms_per_step(x)} | {x.real_interactions:,} / "
                     f"{x.total_interactions:,} | {x.interface_contacts} | {x.over_no_bolts:.3f} |")
    path = REPO / "results/bench/scaling.csv"
    if path.exists():
        s = pd.read_csv(path).sort_values(["particles", "bolts"])
        lines += ["", "| variant | layout | particles | bolts | repeats | ms per step: median "
                  "(min-max) | interface contacts | engine share (Python + law) | over no bolts |",
                  "|---|---|---|---|---|---|---|---|---|"]
        for x in s.itertuples():
            share = ("-" if not x.bolts or x.variant != "pim"
                     else f"{100 * (x.python_share + x.law_share):.1f}%")
            layout = x.layout if isinstance(x.layout, str) else ""
            lines.append(f"| {x.variant} | {layout} | {x.particles:,} | {x.bolts} | {x.repeats} | "
                         f"{_ms_per_step(x)} | {x.interface_contacts} | "
                         f"{share} | {x.over_no_bolts:.3f} |")
    return "\n".join(lines)


def tension_ratio() -> str:
    """UCS / direct tensile strength of each contact-parameter variant of the concrete
    (results/calibration/tension_ratio_summary.csv, means over seeds 1-3)."""
    t = pd.read_csv(REPO / "results/calibration/tension_ratio_summary.csv")
    return _table("variant | UCS (MPa) | T (MPa) | nu | UCS / T, mean +- sd (range) | in 8-12", (
        f"{x.variant} | {x.ucs_Pa / 1e6:.1f} | {x.tensile_strength_Pa / 1e6:.2f} | "
        f"{x.poissons_ratio:.2f} | {x.ratio_mean:.2f} +- {x.ratio_std:.2f} "
        f"({x.ratio_min:.2f} - {x.ratio_max:.2f}) | {x.in_band}" for x in t.itertuples()))


def _pct2(x) -> str:
    return f"{100 * x:+.2f}%"


def lab_ablation() -> str:
    """Each PIM correction off in the fitted lab tests (results/lab/correction_ablation.csv)."""
    t = pd.read_csv(REPO / "results/lab/correction_ablation.csv")
    return _table(
        "test | correction off | peak (kN/m) | at (mm) | peak change | displacement change | "
        "time-step noise (peak, displacement) | measurable | revision", (
            f"{x.test} | {x.corrections_off} | {x.peak_kN_per_m:.2f} | "
            f"{x.disp_at_peak_mm:.2f} | {_pct2(x.peak_change)} | {_pct2(x.disp_change)} | "
            f"{_pct2(x.noise_peak_change)}, {_pct2(x.noise_disp_change)} | "
            f"{x.measurable} | {x.revision}" for x in t.itertuples()))


def specimen_size() -> str:
    """Mean UCS against specimen width, seeds 1-5 (results/calibration/specimen_size*.json),
    against the largest width's mean, with each file's revision and the widths it chose."""
    rows, chosen = [], []
    for name in ("specimen_size", "specimen_size_tunnel_rock"):
        path = REPO / "results" / "calibration" / f"{name}.json"
        if not path.exists():
            continue
        d = json.loads(path.read_text())
        p = d["parameters"]
        rev = d["git_revision"][:12] + ("-dirty" if d["git_revision"].endswith("-dirty") else "")
        rows += [f"{p['material']} | {w} | {_stress(ucs)} | "
                 f"{_stress(p['standard_error_ucs_Pa'][w])} | "
                 f"{_pct2(p['rel_diff_to_largest'][w])} | {rev}"
                 for w, ucs in p["mean_ucs_Pa"].items()]
        chosen.append(f"{p['material']}: within 2% of the largest width from "
                      f"{p['chosen_width_particles']} diameters, within one standard error "
                      f"from {p['width_within_standard_error']}")
    return (_table("material | width (mean diameters) | mean UCS | standard error | "
                   "against the largest width | revision", rows)
            + "\n\n" + "; ".join(chosen) + ".")


def ductility_probe() -> str:
    """Brittle and ductile tunnel rock: biaxial peak and residual, and the 86 m closed-form
    case (results/tunnel/ductility_probe.csv)."""
    t = pd.read_csv(REPO / "results" / "tunnel" / "ductility_probe.csv")
    b = t[t.part == "biaxial"]
    rows = [f"{r.material} | {r.sigma3_MPa:g} | {r.peak_sigma1_MPa:.3f} | "
            f"{r.residual_over_peak:.2f} | {r.end_strain_over_peak_strain:.1f}"
            for r in b.itertuples()]
    out = _table("rock | sigma_3 (MPa) | peak sigma_1 (MPa) | residual / peak | end strain / "
                 "strain at peak", rows)
    g = t[t.part == "grc_86m"]
    if len(g):
        lams = sorted(g["lambda"].unique())
        rows = []
        for name, grp in g.groupby("material", sort=False):
            by = grp.set_index("lambda")
            first = grp.iloc[-1]
            state = ("settled" if bool(first.final_converged) else
                     f"moving, {1e3 * first.final_wall_speed_m_per_s:.0f} mm/s")
            rows.append(f"{name} | " + " | ".join(
                f"{by.loc[x, 'dem_over_closed_form']:.2f}" if x in by.index else "-"
                for x in lams) + f" | {state} | {first.cracked_radius_m:.1f} | "
                f"{first.git_revision[:7]}")
        out += "\n\n" + _table("rock | " + " | ".join(f"DEM / closed form at lambda {x:g}"
                                                     for x in lams)
                                + " | final state | cracked radius (m) | revision", rows)
    return out


def timestep_probe() -> str:
    """The reduced tunnel at four time steps (results/tunnel/timestep_probe.csv): crown and
    wall mean along the release against the smallest step, the final state, the cost."""
    t = pd.read_csv(REPO / "results" / "tunnel" / "timestep_probe.csv")
    rows = []
    for _, r in t.iterrows():
        head = f"{r['support']} | {r['timestep_safety']:g}"
        if str(r["final_state"]).startswith("failed"):
            rows.append(f"{head} | " + " | ".join(["-"] * 5)
                        + f" | {r['final_state']} | - | - | {r['git_revision'][:7]}")
            continue
        cells = [f"{1e3 * r[f'crown_at_{lam}_m']:.1f} ({_pct(r[f'crown_at_{lam}_vs_reference'])})"
                 for lam in ("0.6", "0.9", "1")]
        rows.append(f"{head} | {1e3 * r['dt_s']:.3f} | " + " | ".join(cells)
                    + f" | {1e3 * r['mean_at_1_m']:.1f} | {r['final_state']} | "
                    f"{int(r['steps'])} | {r['wall_s']:.0f} | {r['git_revision'][:7]}")
    return _table("support | safety | dt (ms) | crown at lambda 0.6 (mm, vs safety 0.25) | "
                  "at 0.9 | at 1 | mean at 1 (mm) | final state | steps | wall time (s) | "
                  "revision", rows)


def tunnel_built_ground() -> str:
    """The support pair of each seed on the built ground (cases whose ground record holds
    its key: GROUND_VERSION 2) beside the same case's last committed version on a
    reloaded ground (git history): crown along the release, the bolts' effect, the final
    wall maximum."""
    import json
    import subprocess
    from yade_scripts.tunnel.readings import release_against
    from yade_scripts.tunnel.study import case_wall, load_result

    def reloaded(name):
        path = f"results/tunnel/cases/{name}.json"
        revs = subprocess.run(["git", "log", "--format=%H", "--", path], cwd=REPO,
                              capture_output=True, text=True, check=True).stdout.split()
        for rev in revs:
            d = json.loads(subprocess.run(["git", "show", f"{rev}:{path}"], cwd=REPO,
                                          capture_output=True, text=True, check=True).stdout)
            if _ground_kind(d) == "reloaded":
                return d
        return None
    rows = []
    for seed in (1, 2, 3):
        names = (f"bolts7_L8_ob86_mu0.83_kn2e08_ks9e07_lam0.3_s{seed}", f"none_ob86_lam0.3_s{seed}")
        built = [load_result(n) for n in names]
        if any(d is None or _ground_kind(d) != "built" for d in built):
            continue
        for tag, (b, u) in (("reloaded", [reloaded(n) for n in names]), ("built", built)):
            if b is None or u is None:
                continue
            a = release_against(b, u, (0.6, 0.9, 1.0))
            effect = " / ".join(_pct(a[f"crown_inward_change_at_{x:g}"]) for x in (0.6, 0.9, 1.0))
            for support, d in (("bolts", b), ("none", u)):
                crown = " | ".join(f"{_release_at(d, x)['crown_inward_m']:.3f}"
                                   for x in (0.3, 0.6, 0.9, 1.0))
                rows.append(f"{seed} | {tag} | {support} | {crown} | "
                            f"{effect if support == 'bolts' else ''} | "
                            f"{case_wall(d)['max_wall_inward_m']:.2f} | {d['git_revision'][:7]}")
    return _table("seed | ground | support | crown at lambda 0.3 (m) | 0.6 | 0.9 | 1 | "
                  "bolts vs none at 0.6 / 0.9 / 1 | final wall max (m) | revision", rows)


def _built_cases() -> list:
    """(table row with its table's name, case) of every stored case of the tunnel tables
    (the closed-form check's left out) that ran on a built ground (its ground record holds
    its key: GROUND_VERSION 2). A case named by several tables comes with each row."""
    from yade_scripts.tunnel import readings, study
    rows = []
    tables = sorted((REPO / "studies" / "tunnel").glob("*.table"),
                    key=lambda t: (t.stem != "support", t.stem))   # the basic case: support
    for t in tables:
        if t.name == "grc_check.table":
            continue
        rows += [dict(r, table=t.stem) for r in study.read_table(t)]
    return [(r, d) for r, d in readings.stored_cases(rows) if _ground_kind(d) == "built"]


def final_states_by_support(cases, settled, wall_max_m) -> dict:
    """support -> ([(case name, wall max m) settled], [... still moving]) over (table row,
    case) pairs, each case once however many tables name it."""
    seen, groups = set(), {"none": ([], []), "bolts": ([], [])}
    for r, d in cases:
        if d["name"] in seen:
            continue
        seen.add(d["name"])
        groups[r["support"]][0 if settled(d) else 1].append((d["name"], wall_max_m(d)))
    return groups


def tunnel_final_states() -> str:
    """How many cases on built grounds come to rest within the final budget
    (tunnel.settling), unsupported and bolted apart, with the settled ones named and the
    wall maxima of both kinds: whether a final state can carry a finding."""
    from yade_scripts.tunnel import study
    groups = final_states_by_support(_built_cases(), lambda d: _final_state(d) == "settled",
                                     lambda d: study.case_wall(d)["max_wall_inward_m"])

    def rng(items):
        return f"{min(w for _, w in items):.2f} - {max(w for _, w in items):.2f}" if items else "-"
    out = []
    for support, label in (("none", "unsupported"), ("bolts", "bolted")):
        settled, moving = groups[support]
        fresh = sum(reason_for(REPO / "results" / "tunnel" / "cases" / f"{n}.json") is None
                    for n, _ in settled + moving)
        names = ", ".join(f"{n} ({w:.2f} m)" for n, w in sorted(settled)) or "none"
        out.append(f"{label} | {len(settled) + len(moving)} ({fresh} up to date) | "
                   f"{len(settled)} | {rng(settled)} | {rng(moving)} | {names}")
    return _table("support | cases on built grounds | settled within the budget | wall max, "
                  "settled (m) | wall max, still moving (m) | the settled cases", out)


def _built_bolted_cases() -> list:
    """(table row, case, has a pair?, readings against its unsupported pair) of every bolted
    case of the tunnel tables that ran on a built ground (its ground record holds its key:
    GROUND_VERSION 2); the pair is readings.reference_key's, also on a built ground."""
    from yade_scripts.tunnel import readings
    cases = _built_cases()
    refs = {readings.reference_key(r): d for r, d in cases if r["support"] == "none"}
    out = []
    for r, d in sorted(cases, key=lambda c: (c[0]["table"] != "support", c[0]["table"],
                                             int(c[0]["seed"]), c[1]["name"])):
        if r["support"] == "none":
            continue
        ref = refs.get(readings.reference_key(r))
        out.append((r, d, ref is not None, readings.release_against(d, ref, (0.6, 0.9, 1.0))))
    return out


def tunnel_built_cases() -> str:
    """Every bolted case of the tunnel tables that ran on a built ground, against the
    unsupported case it pairs with (_built_bolted_cases): crown along the release and the
    change, the final wall maximum, cracks, and whether the case is up to date."""
    from yade_scripts.tunnel import study
    out = []
    for r, d, paired, a in _built_bolted_cases():
        crown = " | ".join(f"{a[f'crown_inward_at_{x:g}_m']:.3f}" for x in (0.6, 0.9, 1.0))
        change = (" / ".join(_pct(a[f"crown_inward_change_at_{x:g}"]) for x in (0.6, 0.9, 1.0))
                  if paired else "no reference yet")
        status = reason_for(REPO / "results" / "tunnel" / "cases" / f"{d['name']}.json")
        out.append(f"{r['table']} | {d['name']} | {bolt_model(d)} | {r['seed']} | {crown} | "
                   f"{change} | {study.case_wall(d)['max_wall_inward_m']:.2f} | "
                   f"{d['summary']['cracks']} | {d['git_revision'][:7]} | "
                   f"{'up to date' if status is None else 'stale'}")
    return _table("table | case | bolt model | seed | crown at lambda 0.6 (m) | 0.9 | 1 | "
                  "vs unsupported at 0.6 / 0.9 / 1 | final wall max (m) | cracks | revision | "
                  "status", out)


def tunnel_bolt_model_choice() -> str:
    """The basic case (7 bolts, 8 m, 86 m) with the rigid and the bonded bolt on built
    grounds: the crown change against the unsupported case, mean and sample standard
    deviation over the seeds both models ran, at lambda 0.6, 0.9 and 1; and the
    difference of the means against the larger of the two spreads."""
    import numpy as np
    from yade_scripts.tunnel import study
    # The basic case is the support table's bolted row; a case is it when every column but
    # the table's name, the seed and the bolt model matches (so the bolt_stiffness table's
    # other caps and masses stay out).
    same = ("study", "seed", "bolt_model", "table")
    reference = next(r for r in study.read_table(REPO / "studies/tunnel/support.table")
                     if r["support"] == "bolts")

    def is_basic(r):
        return all(str(r.get(k)) == str(v) for k, v in reference.items() if k not in same)

    basic = {}
    for r, d, paired, a in _built_bolted_cases():
        if not paired or not is_basic(r):
            continue
        basic.setdefault(bolt_model(d), {})[int(r["seed"])] = [
            a[f"crown_inward_change_at_{x:g}"] for x in (0.6, 0.9, 1.0)]
    if not {"rigid", "bonded"} <= set(basic):
        return "(the basic case has not run with both bolt models on built grounds)"
    seeds = sorted(set(basic["rigid"]) & set(basic["bonded"]))
    stats = {m: (np.mean([basic[m][s] for s in seeds], axis=0),
                 np.std([basic[m][s] for s in seeds], axis=0, ddof=1)) for m in basic}
    rows = []
    for k, lam in enumerate((0.6, 0.9, 1.0)):
        (mr, sr), (mb, sb) = stats["rigid"], stats["bonded"]
        diff = 100 * (mb[k] - mr[k])
        rows.append(f"{lam:g} | {100 * mr[k]:+.1f} +- {100 * sr[k]:.1f}% | "
                    f"{100 * mb[k]:+.1f} +- {100 * sb[k]:.1f}% | {diff:+.1f} | "
                    f"{diff / (100 * max(sr[k], sb[k])):+.2f}")
    return (_table("lambda | rigid: crown vs unsupported (mean +- sd) | bonded | bonded - "
                   "rigid (points) | over the larger sd", rows)
            + f"\n\nSeeds {', '.join(map(str, seeds))}; the rows of the table above.")


def tunnel_reduced_probes() -> str:
    """The reduced tunnel's bolt variants against none, seeds 1-3
    (results/tunnel/bolt_action_probe.csv)."""
    t = pd.read_csv(REPO / "results" / "tunnel" / "bolt_action_probe.csv")
    rows = []
    for _, r in t.iterrows():
        failed = r.get("failed")
        if isinstance(failed, str) and failed:
            rows.append(f"{int(r['seed'])} | {r['variant']} | {failed} | | | | | | | "
                        f"{str(r['git_revision'])[:7]}")
            continue
        cells = [f"{1e3 * r[f'crown_at_{lam}_m']:.1f}"
                 + ("" if r["variant"] == "none" else f" ({_pct(r[f'crown_change_at_{lam}'])})")
                 for lam in ("0.6", "0.9", "1")]
        mean = f"{1e3 * r['mean_at_0.6_m']:.1f}" + (
            "" if r["variant"] == "none" else f" ({_pct(r['mean_change_at_0.6'])})")
        rows.append(f"{int(r['seed'])} | {r['variant']} | " + " | ".join(cells)
                    + f" | {mean} | {int(r['cracks'])} | {r['max_bolt_force_N'] / 1e3:.0f} | "
                    + (f"{r['interface_work_J'] / 1e3:.1f}"
                       if r["variant"] != "none" and pd.notna(r.get("interface_work_J"))
                       else "") + f" | {str(r['git_revision'])[:7]}")
    return _table("seed | bolts | crown at lambda 0.6 (mm, vs none) | 0.9 | 1 | perimeter mean "
                  "at 0.6 (mm) | cracks | largest bolt force (kN, slab) | interface work on the "
                  "bodies (kJ, slab) | revision", rows)


def step_ground_probe() -> str:
    """The basic case (seed 1) at each time step on each ground
    (results/tunnel/step_ground_probe.csv): crown and perimeter mean along the release
    against the study's case (step and ground at 0.5), and how long each ground settled
    (its geostatic steps times its time step, from the case's own record)."""
    import json
    t = pd.read_csv(REPO / "results" / "tunnel" / "step_ground_probe.csv")

    def record(case: str) -> dict:
        for d in ("step_ground_probe", "cases"):
            f = REPO / "results" / "tunnel" / d / f"{case}.json"
            if f.exists():
                return json.loads(f.read_text())
        return {}
    records = {c: record(c) for c in t.case}
    kinds = {c: _ground_kind(rec) if rec else "?" for c, rec in records.items()}
    reference = kinds.get(t[(t.step_safety == 0.5) & (t.ground_safety == 0.5)].case.iloc[0])
    rows = []
    for _, r in t.sort_values(["ground_safety", "step_safety"], ascending=False).iterrows():
        comparable = kinds[r["case"]] == reference
        cells = [f"{1e3 * r[f'crown_inward_at_{lam}_m']:.0f} "
                 + (f"({_pct(r[f'crown_inward_change_at_{lam}'])})" if comparable else "(-)")
                 for lam in ("0.1", "0.6", "0.9", "1")]
        means = [_pct(r[f"mean_inward_change_at_{lam}"]) if comparable else "-"
                 for lam in ("0.6", "1")]
        g = records[r["case"]].get("ground") or {}
        settled = (f"{g['steps'] * g['dt_s']:.1f} ({g['unbalanced_ratio']:.1e})"
                   if g.get("steps") and g.get("dt_s") else "-")
        rows.append(f"{r['step_safety']:g} | {r['ground_safety']:g} | {kinds[r['case']]} | "
                    f"{settled} | {1e3 * r['dt_s']:.3f} | " + " | ".join(cells)
                    + f" | {' / '.join(means)} | {r['wall_s']:.0f} | {r['git_revision']} |")
    note = (f"\n\n(-): a {'reloaded' if reference == 'built' else 'built'} ground against the "
            f"{reference} reference: not comparable." if len(set(kinds.values())) > 1 else "")
    return _table("step (of the stable step) | ground built at | ground | ground settled: "
                  "steps x its dt (s) (unbalanced-force ratio) | dt (ms) | crown at lambda 0.1 "
                  "(mm, vs 0.5 / 0.5) | at 0.6 | at 0.9 | at 1 | perimeter mean at 0.6 / 1 | "
                  "wall time (s) | revision", [x.rstrip(" |") for x in rows]) + note


def settle_time_probe() -> str:
    """The basic case and its unsupported pair (seed 1) at 0.25 of the stable step with
    every step-counted criterion scaled to the study step's simulated time, beside the
    study's case (0.5) and the 0.25 case whose criteria count steps
    (results/tunnel/settle_time_probe.csv, studies/tunnel/settle_time_probe.py)."""
    t = pd.read_csv(REPO / "results" / "tunnel" / "settle_time_probe.csv")
    rows = []
    for _, r in t.iterrows():
        cells = [f"{1e3 * r[f'crown_inward_at_{lam}_m']:.0f} "
                 f"({_pct(r[f'crown_inward_change_at_{lam}'])})"
                 for lam in ("0.1", "0.3", "0.6", "0.9", "1")]
        rows.append(f"{'unsupported' if r['support'] == 'none' else 'bolted'} | "
                    f"{r['step_safety']:g} | {r['criteria']} | "
                    f"{r['ground_settled_s']:.1f} ({r['ground_unbalanced_ratio']:.1e}, "
                    f"{r['ground_sigma_v_mid_over_rho_g_h']:.3f}) | " + " | ".join(cells)
                    + f" | {_pct(r['mean_inward_change_at_0.6'])} / "
                    f"{_pct(r['mean_inward_change_at_1'])} | {r['wall_s']:.0f} | "
                    f"{r['git_revision']}")
    return _table("case | step (of the stable step) | criteria | ground settled (s; "
                  "unbalanced-force ratio, sigma_v / rho g h at mid-depth) | crown at lambda "
                  "0.1 (mm, vs the study's step) | at 0.3 | at 0.6 | at 0.9 | at 1 | perimeter "
                  "mean at 0.6 / 1 | wall time (s) | revision", rows)


def tunnel_rerun() -> str:
    """Each tunnel case rerun since the snapshot (results/tunnel/before_rerun.csv, made by
    tools/snapshot_cases.py before the rerun) against its predecessor: the same row of
    the same table, the code of the rerun (the rigid bolt; tools/stale.py: up to date)."""
    return _rerun_against("before_rerun.csv")


def tunnel_loose_grain_rerun() -> str:
    """Each tunnel case rerun after the loose-grain fix (d18c88e) against the case stored
    before it, and the grains the rerun released before lambda = 1 (the fix changes a case
    only from the first of them). Frozen: both sides are snapshots of committed cases
    (tools/snapshot_cases.py --at REV), before_loose_grain_fix.csv at bb9239d (the last
    commit before the fix's results) and before_time_budget.csv at 4ec2a64 (the last
    before the final budget in time, bc543d6, staled them)."""
    table = _rerun_against("before_loose_grain_fix.csv", after="before_time_budget.csv",
                           cracks=True)
    before = pd.read_csv(REPO / "results" / "tunnel" / "before_loose_grain_fix.csv")
    after = pd.read_csv(REPO / "results" / "tunnel" / "before_time_budget.csv")
    old_rev = dict(zip(before.case, before.git_revision))
    early = []
    for _, r in after.sort_values("case").iterrows():
        if pd.isna(r["grains_released"]) or old_rev.get(r["case"]) == r["git_revision"]:
            continue
        lams = [] if pd.isna(r["grains_released_before_1"]) else \
            str(r["grains_released_before_1"]).split(";")
        early.append(f"{r['case']}: {int(r['grains_released'])} released, {len(lams)} before "
                     f"lambda 1" + (f" (at {', '.join(lams)})" if lams else ""))
    return table + "\n\nGrains released by the reruns (lambda printed to 3 digits; " \
                   "1 - 2e-16 reads 1):\n\n" + "\n".join(f"- {e}" for e in early)


def tunnel_time_budget_rerun() -> str:
    """Each tunnel case rerun with the final budget in simulated time (25 s; bc543d6)
    against the case stored before it (results/tunnel/before_time_budget.csv:
    tools/snapshot_cases.py --at 4ec2a64), with each side's final stage in simulated
    seconds. The release curve before lambda = 1 is the same code on both sides; the
    end of the release (lambda 1 exactly since bc543d6) and the final stage are not."""
    table = _rerun_against("before_time_budget.csv", cracks=True, final_time=True)
    if table.startswith("(no case"):
        return table
    lines = [f"- {case}: {how}" for case, how in _release_curves_against(BEFORE_TIME_BUDGET)]
    return (table + "\n\nRelease curve (every record: lambda, crown, mean, step) against the "
            f"case at {BEFORE_TIME_BUDGET}:\n\n" + "\n".join(lines))


BEFORE_TIME_BUDGET = "4ec2a64"
"""The last commit before the final budget in time staled the tunnel cases: the revision
of results/tunnel/before_time_budget.csv (tools/snapshot_cases.py --at)."""


def _release_curves_against(revision: str) -> list:
    """[(case, 'identical' or where it first differs)] for each up-to-date case that is
    not the one committed at revision, its release curve against that one's."""
    import json
    committed = {d["name"]: d for d in committed_cases(revision)}
    out = []
    for f in sorted((REPO / "results" / "tunnel" / "cases").glob("*.json")):
        old = committed.get(f.stem)
        if old is None or reason_for(f):
            continue
        new = json.loads(f.read_text())
        if old.get("git_revision") == new.get("git_revision"):
            continue
        a, b = old["release_curve"], new["release_curve"]
        first = next((k for k, (x, y) in enumerate(zip(a, b)) if x != y), None)
        if first is None and len(a) == len(b):
            out.append((f.stem, f"identical ({len(a)} records)"))
        elif first is None:
            out.append((f.stem, f"{len(a)} / {len(b)} records, the shared ones identical"))
        else:
            x, y = a[first], b[first]
            ground = (" (the predecessor's ground was reloaded)"
                      if "loaded_from" in (old.get("ground") or {}) else "")
            out.append((f.stem, f"the first {first} of {len(a)} records identical; from "
                                f"lambda {x['lambda']:.17g} / {y['lambda']:.17g}, crown "
                                f"{1e3 * x['crown_inward_m']:.3f} / "
                                f"{1e3 * y['crown_inward_m']:.3f} mm{ground}"))
    return out


def _rerun_against(snapshot: str, after: str | None = None, cracks: bool = False,
                   final_time: bool = False) -> str:
    """The cases whose revision differs from their row in the snapshot
    (results/tunnel/<snapshot>), each against it: the up-to-date stored cases, or, given
    after, the rows of that later snapshot."""
    import json
    before = pd.read_csv(REPO / "results" / "tunnel" / snapshot).set_index("case")
    if after is None:
        news = [case_row(json.loads(f.read_text()))
                for f in sorted((REPO / "results" / "tunnel" / "cases").glob("*.json"))
                if f.stem in before.index and not reason_for(f)]
    else:
        news = [r for _, r in pd.read_csv(REPO / "results" / "tunnel" / after)
                .sort_values("case").iterrows() if r["case"] in before.index]
    rows = []
    for new in news:
        old = before.loc[new["case"]]
        if old["git_revision"] == new["git_revision"]:
            continue

        def state(r):
            return ("settled" if r["settled"] else
                    f"moving, {1e3 * r['final_wall_speed_m_per_s']:.0f} mm/s")

        def pair(key, scale=1e3, fmt=".0f"):
            return f"{scale * old[key]:{fmt}} / {scale * new[key]:{fmt}}"
        def model(r):
            m = r["bolt_model"]  # the snapshot's CSV reads "" as NaN
            return m if isinstance(m, str) and m else "-"
        rows.append(f"{new['case']} | {model(old)} / {model(new)} | "
                    f"{pair('crown_at_0.6_m')} | {pair('crown_at_0.9_m')} | "
                    f"{pair('crown_at_1_m')} | "
                    + (f"{pair('final_stage_s', 1.0, '.1f')} | " if final_time else "")
                    + f"{pair('max_wall_inward_m', 1.0, '.2f')} | "
                    f"{state(old)} / {state(new)} | {pair('max_bolt_force_N', 1e-3)} | "
                    + (f"{pair('cracks', 1.0)} | " if cracks else "")
                    + f"{str(old['git_revision'])[:7]} / {str(new['git_revision'])[:7]}")
    if not rows:
        return "(no case rerun yet)"
    return _table("case | bolt model, before / rerun | crown at lambda 0.6 (mm) | at 0.9 | at 1 | "
                  + ("final stage (s) | " if final_time else "")
                  + "final wall max (m) | final state | largest bolt force (kN, slab) | "
                  + ("cracks | " if cracks else "") + "revision", rows)


def result_status() -> str:
    """Which stored results the code as it is would remake the same (tools/stale.py's rule),
    per results folder: every committed result file with provenance."""
    import subprocess
    from collections import Counter, defaultdict
    files = subprocess.run(["git", "ls-files", "results/*.json", "data/fitted/methods/*.json"],
                           cwd=REPO, capture_output=True, text=True).stdout.split()
    groups = defaultdict(lambda: [0, Counter()])
    for f in files:
        parts = Path(f).parts
        key = "/".join(parts[:3] if len(parts) > 3 else parts[:-1])
        reason = reason_for(REPO / f)
        groups[key][0] += 1
        if reason:
            reason = reason.split(": ", 1)[-1] if reason.startswith("run ") else reason
            if reason.startswith("input "):
                reason = reason[len("input "):].replace(" changed", "")
            elif "uncommitted tree" in reason:
                reason = "made from an uncommitted tree"
            groups[key][1][reason] += 1
    rows = []
    for key in sorted(groups):
        n, why = groups[key]
        stale = sum(why.values())
        top = "; ".join(f"{r} ({c})" for r, c in why.most_common(2))
        rows.append(f"`{key}` | {n} | {n - stale} | {stale} | {top}")
    total = sum(g[0] for g in groups.values())
    up = total - sum(sum(g[1].values()) for g in groups.values())
    return (_table("results | files | up to date | stale | why stale (the first input that "
                   "changed, with its count; two commonest)", rows)
            + f"\n\n{up} of {total} result files up to date.")


def lab_tension_probe() -> str:
    """Each lab case on its calibrated concrete and on the variant with the tensile strength
    about halved (results/lab/tension_probe/summary.csv, studies/lab/tension_probe.py)."""
    t = pd.read_csv(REPO / "results" / "lab" / "tension_probe" / "summary.csv")
    rows = []
    for _, r in t.iterrows():
        if str(r["failure_mode"]).startswith("runaway"):
            rows.append(f"{r['case']} | {r['concrete']} | - | - | - | {r['failure_mode']} | - | "
                        f"- | {r['revision'][:7]}")
            continue
        change = r.get("peak_vs_calibrated")
        off = r["off_interface_cracks"]
        rows.append(f"{r['case']} | {r['concrete']} | {r['peak_kN_per_m']:.1f} | "
                    f"{'-' if pd.isna(change) else _pct(change)} | {r['disp_at_peak_mm']:.2f} | "
                    f"{r['failure_mode']} | {int(r['cracks'])} ({int(r['tensile_cracks'])}) | "
                    f"{'-' if pd.isna(off) else int(off)} | {r['revision'][:7]}")
    return _table("case | concrete | peak (kN/m) | vs calibrated | at (mm) | failure | cracks "
                  "(tensile) | off the interface | revision", rows)


def shear_trends_moment() -> str:
    """The shear's sensitivity on the parallel-bond rule beside the force rule's runs at the
    same values (results/shear/table1_mechanisms/sensitivity.csv, results/shear/
    sensitivity.csv; studies/lab/table1_shear_trends.py)."""
    t = pd.read_csv(REPO / "results" / "shear" / "table1_mechanisms" / "sensitivity.csv")
    force = pd.read_csv(REPO / "results" / "shear" / "sensitivity.csv")
    rows = []
    for _, r in t[~t.base].iterrows():
        f = force[(force.parameter == r["parameter"])
                  & np.isclose(force.value, r["value"], rtol=1e-9)]
        fp = f"{f.peak_kN_per_m.iloc[0]:.1f}" if len(f) else "-"
        rows.append(f"{r['parameter']} | {r['value']:.4g} | {r['peak_kN_per_m']:.1f} | {fp} | "
                    f"{r['disp_at_peak_mm']:.2f} | {r['failure_mode']} | "
                    f"{r['first_break_mode'] if isinstance(r['first_break_mode'], str) else '-'} | "
                    f"{int(r['cracks'])} | {r['revision'][:7]}")
    b = t[t.base].iloc[0]
    rows.append(f"fitted case (every parameter as fitted) | - | {b['peak_kN_per_m']:.1f} | - | "
                f"{b['disp_at_peak_mm']:.2f} | {b['failure_mode']} | {b['first_break_mode']} | "
                f"{int(b['cracks'])} | {b['revision'][:7]}")
    return _table("parameter | value | peak, parallel bond (kN/m) | peak, force rule (kN/m) | "
                  "at (mm) | failure | first bolt bond broken by | cracks | revision", rows)


BLOCKS = {"calibration": calibration, "envelope": envelope, "grc": grc, "tunnel": tunnel,
          "tunnel_means": tunnel_means, "tunnel_cost": tunnel_cost,
          "tunnel_shared_runs": tunnel_shared_runs, "tunnel_final_budget": tunnel_final_budget,
          "tunnel_grounds": tunnel_grounds, "tunnel_key": tunnel_key,
          "tunnel_release": tunnel_release, "tunnel_effects": tunnel_effects,
          "tunnel_trends": tunnel_trends, "tunnel_built_effects": tunnel_built_effects,
          "tunnel_kirsch": tunnel_kirsch, "tunnel_seeds": tunnel_seeds, "grc_seeds": grc_seeds, "grc_brittle": grc_brittle,
          "lab": lab, "lab_sensitivity": lab_sensitivity,
          "table1_mechanisms": table1_mechanisms,
          "methods_fits": methods_fits, "methods_pareto": methods_pareto, "bench": bench,
          "methods_stability": methods_stability, "methods_tunnel": methods_tunnel,
          "methods_scene_size": methods_scene_size, "table1_shear": table1_shear,
          "table1_deviation": table1_deviation,
          "tunnel_outcome": tunnel_outcome, "tunnel_bolts": tunnel_bolts,
          "ablation": ablation, "shear_lag": shear_lag,
          "interface_boundary": interface_boundary, "rate_checks": rate_checks, "seed_spread": seed_spread,
          "tension_ratio": tension_ratio, "lab_ablation": lab_ablation,
          "lab_tension_probe": lab_tension_probe, "shear_trends_moment": shear_trends_moment,
          "specimen_size": specimen_size,
          "ductility_probe": ductility_probe, "timestep_probe": timestep_probe,
          "step_ground_probe": step_ground_probe, "settle_time_probe": settle_time_probe,
          "tunnel_built_ground": tunnel_built_ground,
          "tunnel_built_cases": tunnel_built_cases,
          "tunnel_final_states": tunnel_final_states,
          "tunnel_bolt_model_choice": tunnel_bolt_model_choice,
          "table1_pullout_fit": table1_pullout_fit,
          "table1_pullout_trends": table1_pullout_trends, "tunnel_reduced_probes": tunnel_reduced_probes,
          "result_status": result_status,
          "tunnel_rerun": tunnel_rerun, "tunnel_loose_grain_rerun": tunnel_loose_grain_rerun,
          "tunnel_time_budget_rerun": tunnel_time_budget_rerun}
DOCUMENTS = ("README.md", "results/calibration/README.md", "results/tunnel/README.md")


def render(text: str) -> tuple:
    changed = []
    for name, make in BLOCKS.items():
        pattern = re.compile(rf"(<!-- begin:{name} -->\n)(.*?)(<!-- end:{name} -->)", re.S)
        if not pattern.search(text):
            continue
        try:
            body = make()
        except FileNotFoundError:
            body = f"(no table yet: run the study that writes it)"
        new = pattern.sub(lambda m: m.group(1) + body + "\n" + m.group(3), text)
        if new != text:
            changed.append(name)
        text = new
    return text, changed


def main(argv) -> int:
    stale = []
    for doc in DOCUMENTS:
        path = REPO / doc
        if not path.exists():
            continue
        text = path.read_text()
        new, changed = render(text)
        if "--check" in argv:
            stale += [f"{doc}:{c}" for c in changed]
            continue
        path.write_text(new)
        print(f"{doc}: rewrote", ", ".join(changed) or "nothing")
    if stale:
        print("blocks out of date:", ", ".join(stale))
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
