"""The README's numbers, generated from the result tables (never typed by hand).

The README holds blocks
    <!-- begin:NAME -->
    ...
    <!-- end:NAME -->
and this tool rewrites each block from its CSV (``BLOCKS``). Run it after a study:

    python3 tools/readme_numbers.py [--check]

--check exits 1 (and names the blocks) when the README is not what the tables say.
"""
import math
import re
import sys
from pathlib import Path

import pandas as pd

REPO = Path(__file__).resolve().parents[1]
README = REPO / "README.md"


def _pct(x) -> str:
    return f"{100 * x:+.1f}%"


def calibration() -> str:
    m = pd.read_csv(REPO / "results/calibration/materials.csv")
    props = [("ucs", "UCS", 1e6, "MPa"), ("youngs_modulus", "E", 1e9, "GPa"),
             ("poissons_ratio", "nu", 1, ""), ("cohesion", "c", 1e3, "kPa"),
             ("friction_angle", "phi", 1, "deg"), ("tensile_strength", "tensile", 1e6, "MPa")]
    lines = ["| material | " + " | ".join(p[1] for p in props) + " |",
             "|---" * (len(props) + 1) + "|"]
    for name, sub in m.groupby("material", sort=False):
        cells = []
        for prop, _, scale, unit in props:
            row = sub[sub.property == prop]
            if row.empty:
                cells.append("")
                continue
            r = row.iloc[0]
            s = scale if not (name == "tunnel_rock" and unit in ("GPa", "MPa")) else (
                1e6 if unit == "GPa" else 1e3)
            u = unit if not (name == "tunnel_rock" and unit in ("GPa", "MPa")) else (
                "MPa" if unit == "GPa" else "kPa")
            text = f"{float(r.achieved) / s:.4g} {u}".strip()
            if str(r.rel_error) not in ("", "nan") and not math.isnan(float(r.rel_error)):
                text += f" ({_pct(float(r.rel_error))})"
            cells.append(text)
        lines.append(f"| {name} | " + " | ".join(cells) + " |")
    return "\n".join(lines)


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


def tunnel() -> str:
    s = pd.read_csv(REPO / "results/tunnel/summary.csv")
    lines = ["| study | case | seeds | max inward (mm) | mean inward (mm) | crown (mm) | sidewalls (mm) | max bolt force (kN, slab) | cracks | wall time (s) |",
             "|---|---|---|---|---|---|---|---|---|---|"]
    s["key"] = s.case.str.replace(r"_s\d+$", "", regex=True)
    for (study, key), sub in s.groupby(["study", "key"], sort=False):
        def mm(col):
            v = sub[col].astype(float) * 1e3
            return f"{v.mean():.0f}" + (f" +- {v.std(ddof=1):.0f}" if len(v) > 1 else "")
        lines.append(f"| {study} | {key} | {len(sub)} | {mm('max_inward_m')} | "
                     f"{mm('mean_inward_m')} | {mm('crown_inward_m')} | "
                     f"{mm('sidewall_inward_m') if 'sidewall_inward_m' in sub else ''} | "
                     f"{sub.max_bolt_force_N.astype(float).mean() / 1e3:.0f} | "
                     f"{sub.cracks.astype(float).mean():.0f} | {sub.wall_s.astype(float).mean():.0f} |")
    return "\n".join(lines)


BLOCKS = {"calibration": calibration, "envelope": envelope, "grc": grc, "tunnel": tunnel}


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
    text = README.read_text()
    new, changed = render(text)
    if "--check" in argv:
        if changed:
            print("README blocks out of date:", ", ".join(changed))
            return 1
        return 0
    README.write_text(new)
    print("rewrote:", ", ".join(changed) or "nothing")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
