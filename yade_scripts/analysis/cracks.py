"""Cracks of a bonded (CPM) specimen: which bonds failed, where, and how.

A bond is a CPM contact that was cohesive when the specimen was bonded. Its state is read
every few hundred steps (``CrackRecorder.snapshot``); a bond that YADE has removed is
broken, and keeps the kind of its last reading.

Classification (stated once, used by every study):
  * tensile crack: damage omega >= TENSILE_DAMAGE (CPM damage is driven by the normal
    strain: the bond lost at least half its stiffness opening), or the bond was removed;
  * shear crack: not tensile, but the bond's plastic shear strain |epsTPl| reached
    SHEAR_PLASTIC_STRAIN_OVER_ONSET times its tensile crack-onset strain (it yielded on
    the shear surface and slid).
"""
from __future__ import annotations

import numpy as np

TENSILE_DAMAGE = 0.5
"""Damage (-) from which a bond counts as a tensile crack."""
SHEAR_PLASTIC_STRAIN_OVER_ONSET = 10.0
"""Plastic shear strain of a shear crack, in units of the bond's crack-onset strain (-)."""


class CrackRecorder:
    """Watches the bonds of the rock bodies `ids` (created at the bonding step)."""

    def __init__(self, ids):
        from yade import O
        from yade import wrapper as w
        wanted = set(int(i) for i in ids)
        self._bonds = {}
        for i in O.interactions:
            if not i.isReal or not isinstance(i.phys, w.CpmPhys) or not i.phys.isCohesive:
                continue
            if i.id1 in wanted and i.id2 in wanted:
                a, b = O.bodies[i.id1].state.pos, O.bodies[i.id2].state.pos
                self._bonds[(i.id1, i.id2)] = [0.5 * (a[0] + b[0]), 0.5 * (a[1] + b[1]),
                                               0.0, 0.0, i.phys.epsCrackOnset, False]
        if not self._bonds:
            raise ValueError("CrackRecorder: the bodies have no cohesive CPM bonds; "
                             "create it after rock.bond()")
        self._baseline = set()

    @property
    def bond_count(self) -> int:
        return len(self._bonds)

    def mark_baseline(self):
        """Remember the bonds cracked now: ``cracks(since_baseline=True)`` leaves them out
        (e.g. what a ground's own weight did before the excavation)."""
        self._baseline = set(self._cracked())

    def forget(self, ids):
        """Stop watching the bonds of bodies that were removed on purpose (excavated):
        their bonds are gone, not cracked."""
        gone = set(int(i) for i in ids)
        self._bonds = {k: v for k, v in self._bonds.items()
                       if k[0] not in gone and k[1] not in gone}
        self._baseline = {k for k in self._baseline if k in self._bonds}

    def bond_midpoints(self) -> np.ndarray:
        """(n, 2) midpoints of every watched bond at creation (m)."""
        return np.array([rec[:2] for rec in self._bonds.values()]).reshape(-1, 2)

    def _kind(self, rec):
        x, y, omega, eps_t, onset, broken = rec
        if broken or omega >= TENSILE_DAMAGE:
            return "tensile"
        if eps_t >= SHEAR_PLASTIC_STRAIN_OVER_ONSET * onset:
            return "shear"
        return None

    def _cracked(self):
        return {key: kind for key, rec in self._bonds.items()
                if (kind := self._kind(rec)) is not None}

    def snapshot(self):
        """Read damage and plastic shear strain of every bond; mark removed bonds broken."""
        from yade import O
        for key, rec in self._bonds.items():
            if rec[5]:
                continue
            i = O.interactions[key[0], key[1]]
            if i is None or not i.isReal:
                rec[5] = True
                continue
            p = i.phys
            rec[2] = p.omega
            e = p.epsTPl
            rec[3] = (e[0] * e[0] + e[1] * e[1] + e[2] * e[2]) ** 0.5

    def cracks(self, since_baseline: bool = False) -> dict:
        """Cracked bonds: {'x_m', 'y_m' (midpoints), 'kind' ('tensile'/'shear')} arrays;
        since_baseline: only those that cracked after ``mark_baseline``."""
        xs, ys, kinds = [], [], []
        for key, kind in self._cracked().items():
            if since_baseline and key in self._baseline:
                continue
            rec = self._bonds[key]
            xs.append(rec[0])
            ys.append(rec[1])
            kinds.append(kind)
        return {"x_m": np.array(xs), "y_m": np.array(ys), "kind": np.array(kinds, dtype=object)}


def plot_crack_map(ax, cracks: dict, bolts=(), *, title=""):
    """Crack map on a matplotlib axis: tensile cracks red, shear cracks blue, bolts black."""
    for kind, colour in (("tensile", "tab:red"), ("shear", "tab:blue")):
        sel = cracks["kind"] == kind
        ax.plot(cracks["x_m"][sel] * 1e3, cracks["y_m"][sel] * 1e3, ".", ms=3, color=colour,
                label=f"{kind} ({int(sel.sum())})")
    for (x0, y0), (x1, y1) in bolts:
        ax.plot([x0 * 1e3, x1 * 1e3], [y0 * 1e3, y1 * 1e3], "k-", lw=2)
    ax.set_aspect("equal")
    ax.set(xlabel="x (mm)", ylabel="y (mm)", title=title)
    ax.legend(loc="lower right", fontsize=7)
