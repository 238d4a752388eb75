"""Where the lab cases as run depart from the paper's Table 1, and the measured reason for
each (issue 13, item 5): results/lab/table1_deviation.csv.

Method. Each test's base case as every lab study runs it (lab.cases.base_case: Table 1 with
the study settings and the back-analysed values) is compared field by field with Table 1's
interface and bolt body (InterfaceParameters.paper_lab, BoltBodyParameters.paper_lab), and
the mass scaling with none. Every field that differs is a row: used, table1, ratio and why.
The reasons are read from stored results, so a changed result changes the sentence:
  * pull-out cohesion: Table 1's interface (c = 0) in the pull-out, from the Table 1
    mechanisms study (results/pullout/table1_mechanisms/summary.csv, psi 0, no confinement);
  * pull-out shear stiffness: the fitted case's displacement at peak against c / k_s, the
    brittle law's closed form, and that closed form at Table 1's k_s;
  * pull-out mass scaling: the quasi-static check at half the scaling
    (results/pullout/quasi_static_checks.csv);
  * direct shear bond shear strength and interface normal stiffness: the sensitivity runs
    at half and twice the fitted values (results/shear/sensitivity.csv), and the force a
    Table 1 bond carries before it breaks, and the direct shear with Table 1's strengths
    and the fitted one on bonds that break on force and moment
    (results/shear/table1_mechanisms/summary.csv, studies/lab/table1_shear.py).
  * the pull-out by the paper's mechanism (test "pullout_mechanism": Table 1's interface,
    the bolt included, a dilation that ends; studies/lab/table1_pullout_fit.py): its two
    fitted values against the fit's own result (results/pullout/table1_fit/fitted.json).
A field with no stored reason gets "no measured reason stored", so a new deviation cannot
pass unexplained.

Run: /usr/bin/python3 studies/lab/table1_deviation.py   (no YADE; reads stored results)
"""
import dataclasses
import json
import math
import os
import sys

sys.path.insert(0, os.getcwd())

import pandas as pd  # noqa: E402

from yade_scripts.bolts.body import BoltBodyParameters  # noqa: E402
from yade_scripts.bolts.interface import InterfaceParameters  # noqa: E402
from yade_scripts.common.atomic_write import write_csv  # noqa: E402
from yade_scripts.common.provenance import REPO  # noqa: E402
from yade_scripts.lab import cases as lab_cases  # noqa: E402

OUT = REPO / "results" / "lab" / "table1_deviation.csv"
COLUMNS = ["test", "parameter", "unit", "used", "table1", "ratio", "why"]
NO_REASON = "no measured reason stored"


def _unit(name: str) -> str:
    for suffix, unit in (("_N_per_m3", "N/m^3"), ("_N_per_m", "N/m"), ("_Pa", "Pa"),
                         ("_kg_per_m3", "kg/m^3"), ("_deg", "deg"), ("_m", "m")):
        if name.endswith(suffix):
            return unit
    return "-"


def deviations(case, table1_interface, table1_body) -> list:
    """(parameter, unit, used, table1) of every interface and body field that differs, and
    the mass scaling."""
    rows = []
    for group, used, paper in (("interface", case.interface, table1_interface),
                               ("body", case.body, table1_body)):
        for f in dataclasses.fields(paper):
            a, b = getattr(used, f.name), getattr(paper, f.name)
            if isinstance(a, float) and isinstance(b, float) and math.isclose(a, b, rel_tol=1e-12):
                continue
            if a != b:
                rows.append((f"{group}.{f.name}", _unit(f.name), a, b))
    scale = getattr(case, "bolt_density_scale", 1.0)
    if scale != 1.0:
        rows.append(("bolt_density_scale", "-", scale, 1.0))
    return rows


def _csv(relative):
    path = REPO / relative
    return pd.read_csv(path) if path.exists() else None


def _parallel_bond_runs() -> str:
    """What the Table 1 shear runs (studies/lab/table1_shear.py) measured with the bolt's
    bonds breaking as parallel bonds, on force and moment; "" when they are not stored."""
    t = _csv("results/shear/table1_mechanisms/summary.csv")
    if t is None or not {"table1_moment", "fitted_moment"} <= set(t.case):
        return "; not run at Table 1's value with bonds that break on moment"
    a = t[t.case == "table1_moment"].iloc[0]
    f = t[t.case == "fitted_moment"].iloc[0]
    if isinstance(a.first_break_mode, str) and a.first_break_mode:
        table1 = (f"with Table 1's strengths and bonds that break on force and moment (PFC's "
                  f"parallel bond) the bolt breaks ({a.first_break_mode}) at "
                  f"{a.first_break_at_mm:.1f} mm, peak {a.peak_kN_per_m:.1f} kN/m")
    else:
        table1 = (f"with Table 1's strengths and bonds that break on force and moment (PFC's "
                  f"parallel bond) no bolt bond breaks by {a.end_displacement_mm:.0f} mm: "
                  f"peak {a.peak_kN_per_m:.1f} kN/m at {a.disp_at_peak_mm:.1f} mm, and the most "
                  f"loaded bond at the end is at {a.end_max_tau_over_strength:.2g} of tau_c and "
                  f"{a.end_max_sigma_over_strength:.2g} of sigma_c")
    fitted = (f"; the fitted strength on the same rule breaks the bolt in "
              f"{f.first_break_mode or 'no mode'} at {f.first_break_at_mm:.1f} mm "
              f"({f.peak_kN_per_m:.1f} kN/m; bending at {f.first_break_sigma_over_strength:.2g}"
              f" of sigma_c), so bending never governs at Table 1's sigma_c")
    return "; " + table1 + fitted


def reasons(test: str, case) -> dict:
    """parameter -> why, from the stored results (module docstring)."""
    why = {}
    if test == "pullout":
        peak_kN, disp_mm = lab_cases.lab_targets("pullout")
        mech = _csv("results/pullout/table1_mechanisms/summary.csv")
        if mech is not None:
            r = mech[(mech.dilation_angle_deg == 0) & (mech.confining_stress_Pa == 0)]
            if len(r):
                why["interface.cohesion_Pa"] = (
                    f"with Table 1's interface (c = 0, mu 0.83, no dilation) the pull-out "
                    f"carries {r.peak_kN_per_m.iloc[0]:.1f} kN/m (Table 1 mechanisms run, "
                    f"bolt included): an unconfined block puts no normal stress on the "
                    f"interface; c is fitted to the lab's {peak_kN:g} kN (per m of thickness)")
        itf = case.interface
        paper_ks = InterfaceParameters.paper_lab("pullout").shear_stiffness_N_per_m3
        fitted = lab_cases.load_fitted("pullout")
        runs = _csv("results/pullout/summary.csv")
        u = runs[runs.case == "base"].disp_at_peak_mm.iloc[0] if (
            runs is not None and "case" in runs and (runs.case == "base").any()) else None
        closed = 1e3 * itf.cohesion_Pa / itf.shear_stiffness_N_per_m3
        if "interface_shear_stiffness_N_per_m3" in fitted:
            why["interface.shear_stiffness_N_per_m3"] = (
                f"the brittle interface peaks when its contacts slip, at c / k_s = "
                f"{closed:.2f} mm" + (f" (the fitted base case: {u:.2f} mm)" if u else "")
                + f"; at Table 1's k_s that is {1e3 * itf.cohesion_Pa / paper_ks:.2f} mm "
                f"against the lab's {disp_mm:g} mm")
        if itf.cohesion_breaks_on_slip:
            why["interface.cohesion_breaks_on_slip"] = (
                "Table 1 has no cohesion to break; the fitted cohesion is brittle (lost at a "
                "contact's first slip), a modelling choice that goes with the fitted c")
        qs = _csv("results/pullout/quasi_static_checks.csv")
        if qs is not None and (qs.check == "base_half_mass_scaling").any():
            r = qs[qs.check == "base_half_mass_scaling"].iloc[0]
            why["bolt_density_scale"] = (
                f"mass scaling for the time step (the Table 1 bolt's own step is below the "
                f"concrete's, lab.cases); half the scaling moves the peak by "
                f"{100 * r.rel_change:+.2f}%")
    else:
        peak_kN, disp_mm = lab_cases.lab_targets("shear")
        sens = _csv("results/shear/sensitivity.csv")
        for name, field, what in (
                ("bond_shear_strength_Pa", "body.bond_shear_strength_Pa", "peak"),
                ("interface_normal_stiffness_N_per_m3", "interface.normal_stiffness_N_per_m3",
                 "displacement at peak")):
            if sens is None:
                continue
            s = sens[sens.parameter == name].sort_values("value")
            if len(s) < 2:
                continue
            used = getattr(case.body if field.startswith("body") else case.interface,
                           field.split(".")[1])
            pts = "; ".join(f"x{v / used:.2g}: {p:.1f} kN/m at {d:.1f} mm"
                            for v, p, d in zip(s.value, s.peak_kN_per_m, s.disp_at_peak_mm))
            text = (f"fitted to the lab's {peak_kN:g} kN (per m of thickness) at {disp_mm:g} mm; "
                    f"around the fit the {what} follows it ({pts})")
            if name == "bond_shear_strength_Pa":
                paper = BoltBodyParameters.paper_lab("shear").bond_shear_strength_Pa
                width = 2.0 * 0.5 * case.bolt_diameter_m
                text += (f"; a Table 1 bond carries {paper * width / 1e3:,.0f} kN per m of "
                         f"thickness in shear before it breaks (strength x 2R), "
                         f"{paper * width / 1e3 / peak_kN:,.0f} times the lab's peak")
                text += _parallel_bond_runs()
            why[field] = text
    return why


def mechanism_reasons() -> dict:
    """Why the mechanism pull-out departs from Table 1, from its fit and the psi scan."""
    d = json.loads(lab_cases.MECHANISM_FIT.read_text())
    a, by = d["achieved"], d["achieved_by_seed"]
    seeds = "; ".join(f"seed {k}: {v['peak_kN_per_m']:.1f} kN/m at {v['disp_at_peak_mm']:.2f} mm"
                      for k, v in sorted(by.items()))
    fit = (f"psi and s_d fitted together to the lab's {d['targets']['peak_kN_per_m']:g} kN (per "
           f"m of thickness) at {d['targets']['disp_at_peak_mm']:g} mm on the mean of seeds "
           f"{', '.join(sorted(by))}: {a['peak_kN_per_m']:.1f} kN/m at "
           f"{a['disp_at_peak_mm']:.2f} mm ({seeds}); Table 1 gives no dilation")
    why = {"interface.dilation_angle_deg": fit, "interface.dilation_slip_limit_m": fit}
    mech = _csv("results/pullout/table1_mechanisms/summary.csv")
    if mech is not None:
        r = mech[(mech.dilation_angle_deg == 0) & (mech.confining_stress_Pa == 0)]
        if len(r):
            why["interface.dilation_angle_deg"] += (
                f"; without it the included bolt carries {r.peak_kN_per_m.iloc[0]:.1f} kN/m "
                f"(c = 0 and no lateral stress: nothing presses on the interface)")
    why["interface.cohesion_breaks_on_slip"] = (
        "no effect at Table 1's c = 0; where the cohesion trend sets a cohesion it is brittle, "
        "as PFC's bonded smooth joint")
    why["included"] = ("the bar fills its hole (bolts/inclusion.py: the rock-rock bonds and "
                       "contacts across the bolt are cut, no particle is removed), so the "
                       "rock's stress reaches the interface; Table 1 has no such parameter")
    return why


def table() -> pd.DataFrame:
    rows = []
    runs = [(test, lab_cases.base_case(test), test) for test in lab_cases.TESTS]
    if lab_cases.MECHANISM_FIT.exists():
        runs.append(("pullout_mechanism", lab_cases.mechanism_case(), "pullout"))
    for test, case, table1 in runs:
        why = reasons(table1, lab_cases.base_case(table1) if table1 != test else case)
        if test == "pullout_mechanism":   # its mass scaling is the pull-out's, and its reason
            why.update(mechanism_reasons())
        found = deviations(case, InterfaceParameters.paper_lab(table1),
                           BoltBodyParameters.paper_lab(table1))
        if getattr(case, "included", False):
            found.append(("included", "-", True, False))
        for name, unit, used, paper in found:
            ratio = (used / paper if isinstance(used, float) and paper
                     else (math.inf if isinstance(used, float) else math.nan))
            rows.append({"test": test, "parameter": name, "unit": unit, "used": used,
                         "table1": paper, "ratio": ratio, "why": why.get(name, NO_REASON)})
    return pd.DataFrame(rows, columns=COLUMNS)


if __name__ == "__main__":
    t = table()
    write_csv(OUT, t)
    print(t.to_string(index=False))
