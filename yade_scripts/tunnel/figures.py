"""Figures of the tunnel study (results/tunnel/), drawn from the stored case files.

  * per case (``case_figures``): deformation pattern (displacement magnitude around the
    tunnel, tunnel outline and bolts), crack map (tensile and shear drawn differently),
    axial force and interface slip along every bolt, stress release curve;
  * per study (``study_figure``): inward displacement around the perimeter (polar, one
    curve per value, seed 1, like the paper's figure 11c) and the maximum against the
    parameter, every seed shown with the mean and its spread;
  * the ground reaction curve of the closed-form check (``grc_figure``).
"""
from __future__ import annotations

import math

import numpy as np

from ..common.atomic_write import save_figure


def _plt():
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    return plt


def _outline(ax, centre, radius, **kw):
    t = np.linspace(0, 2 * np.pi, 200)
    ax.plot(centre[0] + radius * np.cos(t), centre[1] + radius * np.sin(t), **kw)


def _centre(data):
    g = data["parameters"]["geometry"]
    ground = data["ground"]
    if data["parameters"].get("hydrostatic_stress_Pa") is not None:
        return (0.5 * g["domain_width_m"], 0.5 * g["domain_depth_m"]), 0.5 * g["tunnel_diameter_m"]
    r = 0.5 * g["tunnel_diameter_m"]
    return (0.5 * g["domain_width_m"], ground["surface_y_m"] - g["overburden_m"] - r), r


def case_figures(data: dict, raw, directory):
    """The per-case figures of one stored case into directory (PNG)."""
    plt = _plt()
    name = data["name"]
    centre, radius = _centre(data)
    s = data["summary"]
    fig, (a, b) = plt.subplots(1, 2, figsize=(12, 5.2))
    if raw is not None:
        x0, y0 = raw["field_x0_m"], raw["field_y0_m"]
        u = np.hypot(raw["field_ux_m"], raw["field_uy_m"])
        sc = a.scatter(x0 - centre[0], y0 - centre[1], c=u * 1e3, s=6, cmap="viridis")
        fig.colorbar(sc, ax=a, label="displacement magnitude (mm)")
        for kind, colour, marker in (("tensile", "tab:red", "."), ("shear", "tab:blue", "x")):
            sel = raw["crack_kind"] == kind
            b.plot(raw["crack_x_m"][sel] - centre[0], raw["crack_y_m"][sel] - centre[1],
                   marker, ms=3, color=colour, label=f"{kind} ({int(sel.sum())})")
    for ax in (a, b):
        _outline(ax, (0, 0), radius, color="k", lw=1)
        for bolt in data["bolts"]:
            t = math.radians(bolt["angle_deg"])
            r0, r1 = radius, radius + (bolt["s_m"][-1] if bolt["s_m"] else 0.0)
            ax.plot([r0 * math.cos(t), r1 * math.cos(t)], [r0 * math.sin(t), r1 * math.sin(t)],
                    color="k", lw=2)
        ax.set_aspect("equal")
        lim = 3.0 * radius
        ax.set(xlim=(-lim, lim), ylim=(-lim, lim), xlabel="x from the tunnel centre (m)",
               ylabel="y from the tunnel centre (m)")
    a.set_title(f"{name}: deformation (max inward {s['max_inward_m'] * 1e3:.0f} mm)")
    b.set_title(f"cracks after excavation: {s['cracks_tensile']} tensile, "
                f"{s['cracks_shear']} shear")
    b.legend(loc="upper right", fontsize=7)
    fig.tight_layout()
    save_figure(fig, directory / f"{name}_deformation_cracks.png")
    plt.close(fig)

    fig, axes = plt.subplots(1, 3, figsize=(14, 4))
    rel = data["release_curve"]
    axes[0].plot([r["crown_inward_m"] * 1e3 for r in rel], [r["lambda"] for r in rel], "-",
                 label="crown")
    axes[0].plot([r["mean_inward_m"] * 1e3 for r in rel], [r["lambda"] for r in rel], "--",
                 label="perimeter mean")
    axes[0].set(xlabel="inward displacement (mm)", ylabel="stress release lambda (-)",
                title="stress release curve")
    axes[0].legend(fontsize=7)
    for bolt in data["bolts"]:
        axes[1].plot(bolt["s_m"], np.asarray(bolt["tension_N"]) / 1e3,
                     label=f"{bolt['angle_deg']:.0f} deg")
        axes[2].plot(bolt["slip_s_m"], np.asarray(bolt["slip_m"]) * 1e3, ".",
                     label=f"{bolt['angle_deg']:.0f} deg")
    axes[1].set(xlabel="distance from the bolt's inner end (m)",
                ylabel="axial force in the slab's bolt (kN, tension +)",
                title="axial force along the bolts")
    axes[2].set(xlabel="distance from the bolt's inner end (m)",
                ylabel="interface slip, bolt over rock (mm)", title="interface slip")
    for ax in axes[1:]:
        if data["bolts"]:
            ax.legend(fontsize=6, ncol=2)
    fig.tight_layout()
    save_figure(fig, directory / f"{name}_release_bolts.png")
    plt.close(fig)


def study_figure(study: str, parameter: str, unit: str, series: dict, path):
    """series: {label: [(value, [stored case of each seed])]}. Left: inward displacement
    around the perimeter (seed 1 of each value), polar; right: the wall's maximum
    convergence (``wall``: sector medians, detached grains left out) against the value,
    every seed (filled: settled, hollow: still moving, ``settling``) and the mean +-
    std."""
    from . import wall
    from .study import case_mean_diameter_m, case_wall
    plt = _plt()
    fig = plt.figure(figsize=(12, 5))
    a = fig.add_subplot(1, 2, 1, projection="polar")
    b = fig.add_subplot(1, 2, 2)
    numeric = all(isinstance(v, (int, float)) for cases in series.values() for v, _ in cases)
    labels = sorted({v for cases in series.values() for v, _ in cases}, key=str) \
        if not numeric else None
    for label, cases in series.items():
        xs, means, stds = [], [], []
        for value, seeds in sorted(cases, key=lambda c: c[0] if numeric else str(c[0])):
            per = seeds[0]["perimeter"]
            # The wall only: grains detached from it (``wall``) are debris in the opening.
            keep = ~wall.geometric_detached(per["angle_deg"], per["inward_m"],
                                            case_mean_diameter_m(seeds[0]))
            t = np.radians(np.asarray(per["angle_deg"])[keep])
            u = np.asarray(per["inward_m"])[keep] * 1e3
            o = np.argsort(t)
            a.plot(np.r_[t[o], t[o][:1]], np.r_[u[o], u[o][:1]], lw=1.1,
                   label=f"{label + ' ' if label else ''}{value}")
            walls = [case_wall(d) for d in seeds]
            m = [w["max_wall_inward_m"] * 1e3 for w in walls]
            x = value if numeric else labels.index(value)
            xs.append(x)
            means.append(float(np.mean(m)))
            stds.append(float(np.std(m, ddof=1)) if len(m) > 1 else 0.0)
            for mm, w in zip(m, walls):
                # Filled: the section settled; hollow: still moving after the budget.
                b.plot([x], [mm], "ko", ms=4, alpha=0.6,
                       mfc="k" if w["settled"] else "none")
        b.errorbar(xs, means, yerr=stds, fmt="o-", capsize=4,
                   label=(label + ": " if label else "") + "mean of the seeds (+- std)")
    if not numeric:
        b.set_xticks(range(len(labels)))
        b.set_xticklabels([str(x) for x in labels])
    a.set_title(f"{study}: wall's inward displacement (mm), seed 1", fontsize=9)
    a.legend(fontsize=6, loc="lower left", bbox_to_anchor=(-0.2, -0.2), title=parameter)
    b.set(xlabel=f"{parameter} ({unit})" if unit else parameter,
          ylabel="wall's maximum convergence (mm)",
          title=f"{study} (dots: seeds; hollow: not settled)")
    b.legend(fontsize=7)
    fig.tight_layout()
    save_figure(fig, path)
    plt.close(fig)


def grc_figure(curves: dict, points: dict, path):
    """curves: {overburden: (p Pa, u m)} analytic; points: {overburden: [(p, mean u, std)]}."""
    plt = _plt()
    fig, ax = plt.subplots(figsize=(6.5, 5))
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for k, (ob, (p, u)) in enumerate(sorted(curves.items())):
        c = colours[k % len(colours)]
        ax.plot(u * 1e3, p / 1e6, "-", color=c, label=f"closed form, {ob:g} m overburden")
        pts = points.get(ob, [])
        if pts:
            pp, uu, ss = map(np.array, zip(*pts))
            ax.errorbar(uu * 1e3, pp / 1e6, xerr=ss * 1e3, fmt="o", color=c, capsize=3,
                        label=f"DEM, mean of seeds ({ob:g} m)")
    ax.set(xlabel="wall convergence, inward (mm)", ylabel="support pressure p_i (MPa)",
           title="ground reaction curve: DEM against Salencon / Duncan Fama")
    ax.legend(fontsize=7)
    fig.tight_layout()
    save_figure(fig, path)
    plt.close(fig)
