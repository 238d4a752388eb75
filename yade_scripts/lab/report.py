"""Tables and figures of the laboratory validation studies (results/<test>/)."""
from __future__ import annotations

import math

import numpy as np
import pandas as pd

from . import cases as lab_study
from ..common.atomic_write import save_figure, write_csv
from ..common.provenance import REPO

SUMMARY_COLUMNS = ["case", "peak_kN_per_m", "disp_at_peak_mm", "failure_mode", "particles", "steps",
                   "wall_s"]


def results_dir(test: str):
    return REPO / "results" / test


def write_summary(test: str, rows: list):
    """Merge rows (by case) into results/<test>/summary.csv; base first."""
    path = results_dir(test) / "summary.csv"
    old = pd.read_csv(path) if path.exists() else pd.DataFrame(columns=SUMMARY_COLUMNS)
    new = pd.DataFrame(rows, columns=SUMMARY_COLUMNS)
    table = pd.concat([old[~old.case.isin(new.case)], new], ignore_index=True)
    order = table.case.map(lambda c: (c != "base", not str(c).startswith("base"), str(c)))
    table = table.iloc[sorted(range(len(table)), key=lambda i: order.iloc[i])]
    write_csv(path, table[SUMMARY_COLUMNS])
    return table


# How a figure names a lab parameter: (words, unit shown, factor from the SI value).
AXIS_LABELS = {
    "interface_friction_coefficient": ("interface friction coefficient", "-", 1.0),
    "interface_cohesion_Pa": ("interface cohesion", "MPa", 1e-6),
    "interface_normal_stiffness_N_per_m3": ("interface normal stiffness k_n", "GN/m$^3$", 1e-9),
    "interface_shear_stiffness_N_per_m3": ("interface shear stiffness k_s", "GN/m$^3$", 1e-9),
    "interface_dilation_angle_deg": ("interface dilation angle", "deg", 1.0),
    "interface_dilation_slip_limit_m": ("dilation slip limit", "mm", 1e3),
    "bond_normal_strength_Pa": ("bolt bond normal strength", "MPa", 1e-6),
    "bond_shear_strength_Pa": ("bolt bond shear strength", "MPa", 1e-6),
    "confining_stress_Pa": ("lateral stress on the block's sides", "MPa", 1e-6),
}


def parameter_axis(name: str) -> tuple:
    """(axis label with its unit, factor from the SI value) of a parameter of
    ``lab.cases.PARAMETERS``; a parameter without words here is shown by its name."""
    if name in AXIS_LABELS:
        words, unit, factor = AXIS_LABELS[name]
        return f"{words} ({unit})", factor
    return f"{name} ({lab_study.PARAMETERS[name][0]})", 1.0


def parameter_value_text(name: str, value: float) -> str:
    """A parameter's value in words and the figure's unit, e.g. 'interface cohesion 1 MPa'."""
    words, unit, factor = AXIS_LABELS.get(name, (name, lab_study.PARAMETERS[name][0], 1.0))
    return f"{words} {value * factor:.3g}" + ("" if unit == "-" else f" {unit}")


def lab_peak_label(target) -> str:
    """The lab's peak as what it is: a force on a 3D specimen (kN), which the paper's
    PFC2D convention compares with the model's load per metre of slab thickness."""
    return (f"lab peak, {target[0]:g} kN at {target[1]:g} mm\n"
            "(a 3D force, read per m of thickness\nas in the paper's PFC2D model)")


def plot_curves(ax, curves, target=None, title=""):
    """curves: [(label, disp mm, load kN/m)]; target: (peak kN, disp mm) of the lab."""
    for label, disp, load in curves:
        ax.plot(disp, load, lw=1.2, label=label)
    if target is not None:
        ax.plot([target[1]], [target[0]], "k*", ms=10, label=lab_peak_label(target))
    ax.set(xlabel="displacement (mm)", ylabel="load (kN per m of thickness)", title=title)
    ax.legend(fontsize=7)


def plot_block_crack_map(ax, cracks: dict, bolts=(), *, outline, supports=(), title=""):
    """``analysis.cracks.plot_crack_map`` with the block drawn: outline (width_m, height_m)
    from the origin, and supports [((x0, y0), (x1, y1), label)] (m), the held boundaries (a
    bearing plate, a fixed base) as thick segments, so a crack can be read against what
    holds the block. Here, not in analysis.cracks, whose hash every tunnel case records."""
    from ..analysis.cracks import plot_crack_map
    w, h = outline
    ax.plot([0, w * 1e3, w * 1e3, 0, 0], [0, 0, h * 1e3, h * 1e3, 0], "-", color="0.3", lw=0.8)
    colours = {}
    for (x0, y0), (x1, y1), label in supports:
        first = label not in colours
        colours.setdefault(label, ("tab:gray", "tab:brown", "tab:olive")[len(colours) % 3])
        ax.plot([x0 * 1e3, x1 * 1e3], [y0 * 1e3, y1 * 1e3], "-", color=colours[label], lw=5,
                alpha=0.6, solid_capstyle="butt", label=label if first else None)
    plot_crack_map(ax, cracks, bolts, title=title)


def plot_pullout_crack_map(ax, case, cracks: dict, title=""):
    """The pull-out block's crack map: the block with its bearing plate and fixed base,
    and the bolt from its embedded end to its head (case: a PullOutTest)."""
    from .pullout import held_boundaries
    x, w, h = 0.5 * case.width_m, case.width_m, case.height_m
    plot_block_crack_map(ax, cracks, bolts=[((x, h - case.embedment_m), (x, h + case.head_length_m))],
                         outline=(w, h), supports=held_boundaries(case), title=title)
    ax.set(xlim=(-10, w * 1e3 + 10), ylim=(-10, (h + case.head_length_m) * 1e3 + 10))


def index_after_failure(load, drop=0.5) -> int:
    """Index of the first record after the peak where the load has fallen below ``drop``
    times the peak (the end of the curve that an engineer reads: past it the bolt has
    failed and the load rings), or the last index if it never does."""
    load = np.asarray(load, float)
    k = int(np.argmax(load))
    below = np.nonzero(load[k:] < drop * load[k])[0]
    return k + int(below[0]) if below.size else len(load) - 1


def rate_checks(test: str, base, checks: dict) -> pd.DataFrame:
    """Rows: check name, peak, peak of the base, relative change, below 3%?"""
    rows = []
    for name, result in checks.items():
        p0, _ = lab_study.measured(base)
        p1, _ = lab_study.measured(result)
        rows.append({"check": name, "peak_kN_per_m": p1, "base_peak_kN_per_m": p0,
                     "rel_change": p1 / p0 - 1.0, "below_3_percent": abs(p1 / p0 - 1) < 0.03})
    table = pd.DataFrame(rows)
    write_csv(results_dir(test) / "quasi_static_checks.csv", table)
    return table


def sensitivity_dir(test: str):
    return results_dir(test) / "sensitivity"


def collect_sensitivity(test: str):
    """sensitivity.csv, one figure panel per parameter (with the base curve) and the
    summary rows of every stored sensitivity run."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    directory = sensitivity_dir(test)
    runs = sorted(directory.glob("*.json"))
    if not runs:
        return []
    rows, curves = [], {}
    for path in runs:
        data, curve = lab_study.read_run(directory, path.stem)
        s = data["summary"]
        rows.append({"parameter": data["parameter"], "value": data["value"],
                     "unit": lab_study.PARAMETERS[data["parameter"]][0],
                     "peak_kN_per_m": s["peak_kN_per_m"], "disp_at_peak_mm": s["disp_at_peak_mm"],
                     "failure_mode": s["failure_mode"], "particles": s["particles"],
                     "steps": s["steps"], "wall_s": s["wall_s"], "case": path.stem})
        curves.setdefault(data["parameter"], []).append((data["value"], curve))
    table = pd.DataFrame(rows).sort_values(["parameter", "value"])
    write_csv(results_dir(test) / "sensitivity.csv", table)
    base_json = results_dir(test) / "runs" / "base.json"
    base = lab_study.read_run(results_dir(test) / "runs", "base") if base_json.exists() else None
    names = sorted(curves)
    cols = min(3, len(names))
    fig, axes = plt.subplots(math.ceil(len(names) / cols), cols,
                             figsize=(4.2 * cols, 3.4 * math.ceil(len(names) / cols)),
                             squeeze=False)
    for ax, name in zip(axes.flat, names):
        items = sorted(curves[name], key=lambda v: v[0])
        series = [(f"{v:.3g}", c[0], c[1]) for v, c in items]
        if base is not None:
            base_value = base[0]["parameters_by_name"].get(name) \
                if "parameters_by_name" in base[0] else None
            label = "base" + (f" ({base_value:.3g})" if base_value is not None else "")
            series.append((label, base[1][0], base[1][1]))
        plot_curves(ax, series, target=lab_study.lab_targets(test),
                    title=f"{name} ({lab_study.PARAMETERS[name][0]})")
    for ax in list(axes.flat)[len(names):]:
        ax.axis("off")
    fig.tight_layout()
    save_figure(fig, results_dir(test) / "sensitivity.png")
    plt.close(fig)
    return [{k: r[k] for k in SUMMARY_COLUMNS} for r in rows]


def base_parameter_values(case) -> dict:
    """{parameter name: value} of a case, for every PARAMETERS entry that applies."""
    out = {}
    for name, (_, (where, attr)) in lab_study.PARAMETERS.items():
        source = {"interface": getattr(case, "interface", None),
                  "body": getattr(case, "body", None), "test": case}[where]
        if name == "velocity_m_per_s":
            attr = "pull_velocity_m_per_s" if hasattr(case, "pull_velocity_m_per_s") \
                else "shear_velocity_m_per_s"
        value = getattr(source, attr, None) if attr else None
        if isinstance(value, (int, float)) and not isinstance(value, bool):
            out[name] = float(value)
    return out

