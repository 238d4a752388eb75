"""Specimen size: the read-out of UCS against specimen width (``studies/rock/specimen_size.py``)
and its figure."""
from __future__ import annotations

import math

import numpy as np

from ..common.atomic_write import save_figure


def size_summary(rows, widths):
    """Mean UCS, standard error and relative difference to the largest width, and the two
    chosen widths (module docstring)."""
    stats = {}
    for wp in widths:
        v = np.array([r["ucs_Pa"] for r in rows if r["width_particles"] == wp])
        stats[wp] = (float(v.mean()), float(v.std(ddof=1) / math.sqrt(len(v))))
    ref, ref_se = stats[max(widths)]
    rel = {wp: m / ref - 1 for wp, (m, _) in stats.items()}
    within_se = [wp for wp, (m, se) in stats.items() if abs(m - ref) <= math.hypot(se, ref_se)]
    return dict(reference_width=max(widths),
                chosen_width_particles=min(wp for wp in widths if abs(rel[wp]) <= 0.02),
                width_within_standard_error=min(within_se),
                mean_ucs_Pa={str(k): m for k, (m, _) in stats.items()},
                standard_error_ucs_Pa={str(k): se for k, (_, se) in stats.items()},
                rel_diff_to_largest={str(k): v for k, v in rel.items()})


def plot(rows, summary, path, seeds):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    widths = [int(k) for k in summary["mean_ucs_Pa"]]
    means = np.array(list(summary["mean_ucs_Pa"].values())) / 1e6
    se = np.array(list(summary["standard_error_ucs_Pa"].values())) / 1e6
    ref = means[-1]
    fig, ax = plt.subplots(figsize=(5, 3.5))
    ax.plot([r["width_particles"] for r in rows], [r["ucs_Pa"] / 1e6 for r in rows], "k.",
            alpha=0.5, label="one packing")
    ax.errorbar(widths, means, yerr=se, fmt="b-o", capsize=3,
                label=f"mean of {len(seeds)} seeds +- standard error")
    ax.axhspan(0.98 * ref, 1.02 * ref, color="0.9", label="+-2% of largest")
    ax.set_xlabel("specimen width (mean particle diameters)")
    ax.set_ylabel("UCS (MPa)")
    ax.set_title(summary["material"])
    ax.legend(fontsize=8)
    fig.tight_layout()
    save_figure(fig, path)
