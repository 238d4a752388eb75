"""Figures of the calibration (results/calibration/<name>_*.png)."""
from __future__ import annotations

import math

import numpy as np

from ..common.atomic_write import save_figure
from . import labtests
from .calibration import OUT_DIR, Evaluation

def plot(case, tests, props, ev: Evaluation):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(5.5, 4))
    for t in tests:
        lab = (t.loading.kind if not t.loading.confining_stress_Pa
               else f"biaxial {t.loading.confining_stress_Pa / 1e6:.3g} MPa")
        ax.plot(t.strain_axial * 1e3, t.stress_axial_Pa / 1e6, label=lab)
    ax.set_xlabel("axial strain (1e-3; tension positive in the tension test)")
    ax.set_ylabel("axial stress (MPa)")
    ax.set_title(f"{case.name}: {tests[0].particles} particles")
    ax.legend(fontsize=8)
    fig.tight_layout()
    save_figure(fig, OUT_DIR / f"{case.name}_stress_strain.png")
    plt.close(fig)
    c, phi = props["cohesion"], props["friction_angle"]
    fig, ax = plt.subplots(figsize=(5.5, 4))
    mc_seeds = [s for s in case.mohr_coulomb_seeds if len(ev.by_seed.get(s, ())) > 1]
    for seed in mc_seeds:
        comp = [t for t in ev.by_seed[seed] if t.loading.kind == "compression"]
        ax.plot([t.loading.confining_stress_Pa / 1e6 for t in comp],
                [t.peak_stress_Pa / 1e6 for t in comp], "k.", alpha=0.5,
                label="DEM peak, one seed" if seed == mc_seeds[0] else None)
    s3, s1 = np.array(ev.mean_peaks).T
    ax.plot(s3 / 1e6, s1 / 1e6, "ko", label=f"DEM peak, mean of {len(mc_seeds)} seed(s)")
    xs = np.linspace(0, s3.max() * 1.1, 20)
    k = (1 + math.sin(math.radians(phi))) / (1 - math.sin(math.radians(phi)))
    ax.plot(xs / 1e6, (labtests.ucs_from_mohr_coulomb(c, phi) + k * xs) / 1e6, "b-",
            label=f"fit: c = {c / 1e3:.4g} kPa, phi = {phi:.1f} deg")
    if "cohesion" in case.targets:
        ct, pt = case.targets["cohesion"], case.targets["friction_angle"]
        kt = (1 + math.sin(math.radians(pt))) / (1 - math.sin(math.radians(pt)))
        ax.plot(xs / 1e6, (labtests.ucs_from_mohr_coulomb(ct, pt) + kt * xs) / 1e6, "r--",
                label=f"target: c = {ct / 1e3:.4g} kPa, phi = {pt:.1f} deg")
    ax.set_xlabel("confining stress sigma_3 (MPa)")
    ax.set_ylabel("peak axial stress sigma_1 (MPa)")
    ax.set_title(f"{case.name}: Mohr-Coulomb fit")
    ax.legend(fontsize=8)
    fig.tight_layout()
    save_figure(fig, OUT_DIR / f"{case.name}_mohr_coulomb.png")
    plt.close(fig)


def _merge_rows(path, rows, names):
    """Rows of materials not recalibrated this run are kept from the previous file."""
    if not path.exists():
        return rows
    with open(path) as f:
        old = [r for r in csv.DictReader(f) if r.get("material") not in names]
    return old + rows


