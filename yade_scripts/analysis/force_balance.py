"""Force balance of a quasi-statically loaded test: the load where it is applied against
the supports' reactions, measured on the rising branch of the load curve (from
RISING_FROM of the peak up to the peak), where the test is meant to be quasi-static."""
from __future__ import annotations

import math

import numpy as np

RISING_FROM = 0.3
"""Start of the window, as a fraction of the peak load (-)."""


def rising_branch(load: np.ndarray) -> np.ndarray:
    """Indices of the records from the first at RISING_FROM x peak up to the peak."""
    k = int(np.argmax(load))
    idx = np.arange(k + 1)
    return idx[load[idx] >= RISING_FROM * load[k]]


def mean_gap(load: np.ndarray, reaction: np.ndarray, min_records: int = 1) -> float:
    """Mean over the window of |load - reaction|, over the peak (-): both read at once."""
    sel = rising_branch(load)
    peak = float(load.max())
    if len(sel) < min_records or peak <= 0:
        return math.nan
    return float(np.mean(np.abs(load[sel] - reaction[sel])) / peak)


def gap_of_means(load: np.ndarray, applied: np.ndarray, reaction: np.ndarray,
                 min_records: int = 1) -> float:
    """|mean applied - mean reaction| over the window of `load`, over its peak (-): for a
    force that vibrates about its quasi-static value (a ringing bolt, a driven box)."""
    sel = rising_branch(load)
    peak = float(load.max())
    if len(sel) < min_records or peak <= 0:
        return math.nan
    return float(abs(np.mean(applied[sel]) - np.mean(reaction[sel])) / peak)
