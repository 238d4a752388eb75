"""Dense 2D packings of a rectangle: the geometry of a bonded rock or concrete specimen.

A specimen is a single layer of disks (YADE spheres with centres at z = 0, see
``conventions``). Its geometry is fixed by ``SpecimenSpec``: width and height of the
rectangle, mean particle diameter, size ratio and seed; the compaction parameters have
defaults. The same spec always gives the same packing (the generator draws only from
``numpy.random.default_rng(seed)``), and packings are cached on disk, keyed by a hash of
every input and of the generator version.

Compaction procedure (geometric, pure numpy/scipy; after Potyondy & Cundall 2004, whose
PFC procedure is: place at reduced radius, expand radii to the target porosity, let the
assembly rearrange, remove floaters)
  1. Radii: ``N`` radii drawn uniformly in ``[r_min, r_max]`` with
     ``r_max / r_min = size_ratio`` and ``(r_min + r_max) / 2 = mean_diameter_m / 2``;
     ``N`` is chosen so that the disks' total area is ``target_area_fraction`` of the
     rectangle.
  2. Placement: centres uniformly at random inside the rectangle, each disk inside it.
  3. Rearrangement at the target density: the harmonic overlap energy of the disks
     (unit contact stiffness, frictionless rigid walls at the sides of the rectangle) is
     minimised by FIRE (Bitzek et al. 2006), i.e. the overdamped motion of frictionless
     disks in a rigid box under the repulsion of their overlaps: what a YADE isotropic
     compression of frictionless disks between frictionless walls ends in, without the
     dynamics, so 11,000 disks take seconds instead of a long YADE run. At rest (every
     net force below 1% of the mean overlap force), if the mean overlap exceeds
     ``overlap_tolerance`` times the mean radius the packing is jammed with a locked-in
     isotropic stress; all radii are then reduced by half the mean overlap and the
     relaxation resumes (PFC's isotropic-stress installation, with a target stress that
     of ``overlap_tolerance``). The remaining small overlaps carry no force in the
     bonded specimen: CPM takes each bond's reference distance at the bonding step.
  4. Floaters: disks with fewer than 2 neighbours within the bonding gap
     (``bond_gap_ratio`` times the sum of radii) would be held by at most one bond and
     are removed (rattlers of a dense packing; see the note on wedged floaters in
     ``yade-facts.md``).

Limits: the packing is isotropic and random, not crystalline (the size ratio must be
large enough to prevent crystallisation: the default 1.66 of PFC practice is). The area
fraction reached is the target less what the radius reductions of step 3 take (none
below jamming; about 0.84 is reached with walls at size ratio 1.66). If the packing has
not come to rest after ``max_iterations``, ``generate_packing`` raises
``PackingNotConverged`` rather than return a packing that depends on where it stopped.
Reproducibility: the same spec gives the same bits on any x86-64 machine (``_relax``).
"""
from __future__ import annotations

import dataclasses
import hashlib
import json
import math
import os
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..common.atomic_write import save_npz
from ..common.provenance import note_packing
from ..common.validation import require_at_least, require_positive, require_finite

MIN_PARTICLES_ACROSS = 5
"""Fewest mean particle diameters across the smallest side of a specimen: below this a
"specimen" is a chain of a few particles, not a material."""

GENERATOR_VERSION = 3
"""Bumped whenever the algorithm changes, so cached packings of an older one are not reused.
3: machine-independent arithmetic; the relaxation runs until at rest (an error if not)."""

REST_FORCE_RATIO = 1e-2
"""At rest: every disk's net force below this fraction of the mean overlap force (-)."""


@dataclass(frozen=True)
class SpecimenSpec:
    """Inputs of a rectangular packing, validated on construction.

    width_m, height_m (m): sides of the rectangle [0, width] x [0, height].
    mean_diameter_m (m): mean particle diameter (2 * mean radius).
    size_ratio (-): r_max / r_min, >= 1 (uniform distribution of radii).
    seed (-): integer seed of numpy's default generator.
    target_area_fraction (-): disk area over rectangle area before floater removal.
    overlap_tolerance (-): largest mean overlap (over overlapping pairs) left at rest, as
        a fraction of the mean radius; more means the target is far above jamming.
    bond_gap_ratio (-): gap, as a fraction of the sum of radii, within which two disks
        count as neighbours (and are bonded by ``rock.add_bonded_rock``).
    max_iterations (-): cap of the relaxation loop; a packing not at rest by then is an
        error (``generate_packing``), never returned.
    """
    width_m: float
    height_m: float
    mean_diameter_m: float
    size_ratio: float
    seed: int
    target_area_fraction: float = 0.84
    overlap_tolerance: float = 0.02
    bond_gap_ratio: float = 0.02
    max_iterations: int = 200_000

    def __post_init__(self):
        w = require_positive("width_m", self.width_m, "m")
        h = require_positive("height_m", self.height_m, "m")
        d = require_positive("mean_diameter_m", self.mean_diameter_m, "m")
        require_at_least("size_ratio", self.size_ratio, 1.0, "(-, r_max/r_min)")
        if isinstance(self.seed, bool) or not isinstance(self.seed, (int, np.integer)) \
                or self.seed < 0:
            raise ValueError(f"seed must be a non-negative integer (-), got {self.seed!r}")
        phi = require_finite("target_area_fraction", self.target_area_fraction, "(-)")
        if not 0.3 <= phi <= 0.9:
            raise ValueError("target_area_fraction must be in [0.3, 0.9] (-), "
                             f"got {self.target_area_fraction!r}")
        require_positive("overlap_tolerance", self.overlap_tolerance, "(-, of mean radius)")
        require_positive("bond_gap_ratio", self.bond_gap_ratio, "(-, of sum of radii)")
        require_at_least("max_iterations", self.max_iterations, 1, "(-)")
        across = min(w, h) / d
        if across < MIN_PARTICLES_ACROSS:
            raise ValueError(
                f"min(width_m, height_m) / mean_diameter_m must be >= {MIN_PARTICLES_ACROSS} "
                f"particles across, got {across:.3g} (width_m={w} m, height_m={h} m, "
                f"mean_diameter_m={d} m)")

    @property
    def r_min_m(self) -> float:
        return self.mean_diameter_m / (1.0 + self.size_ratio)

    @property
    def r_max_m(self) -> float:
        return self.size_ratio * self.r_min_m

    def expected_count(self) -> int:
        """Number of disks drawn, from the target area fraction and E[r^2] of the radii."""
        a, b = self.r_min_m, self.r_max_m
        mean_r2 = (a * a + a * b + b * b) / 3.0
        return max(2, int(round(self.target_area_fraction * self.width_m * self.height_m
                                / (math.pi * mean_r2))))

    def key(self) -> str:
        """Hash of every input and of the generator version: the cache key."""
        payload = dict(dataclasses.asdict(self), generator_version=GENERATOR_VERSION)
        text = json.dumps(payload, sort_keys=True, default=float)
        return hashlib.sha256(text.encode()).hexdigest()[:20]


@dataclass(frozen=True)
class Packing:
    """A generated packing: disk centres (m, shape (N, 2)) and radii (m, shape (N,))."""
    spec: SpecimenSpec
    centres_m: np.ndarray
    radii_m: np.ndarray
    iterations: int
    mean_overlap_ratio: float
    max_overlap_ratio: float
    floaters_removed: int

    @property
    def count(self) -> int:
        return int(self.radii_m.size)

    @property
    def area_fraction(self) -> float:
        return float(np.pi * np.sum(self.radii_m ** 2) / (self.spec.width_m * self.spec.height_m))

    @property
    def mean_diameter_m(self) -> float:
        """Mean diameter of the particles kept (the slab thickness, see ``conventions``)."""
        return float(2.0 * self.radii_m.mean())

    def content_hash(self) -> str:
        """sha256 (first 16 hex digits) of the radii and centres: which packing a result
        was computed on (provenance)."""
        h = hashlib.sha256()
        h.update(np.ascontiguousarray(self.radii_m, dtype="<f8").tobytes())
        h.update(np.ascontiguousarray(self.centres_m, dtype="<f8").tobytes())
        return h.hexdigest()[:16]

    def neighbour_pairs(self, gap_ratio: float | None = None) -> np.ndarray:
        """Index pairs (M, 2) of disks whose gap is at most gap_ratio * (r_i + r_j)."""
        g = self.spec.bond_gap_ratio if gap_ratio is None else gap_ratio
        return _pairs_within(self.centres_m, self.radii_m, g)

    def coordination(self) -> np.ndarray:
        """Neighbours within the bonding gap of each disk."""
        pairs = self.neighbour_pairs()
        return np.bincount(pairs.ravel(), minlength=self.count)


def _pairs_within(c, r, gap_ratio):
    from scipy.spatial import cKDTree
    tree = cKDTree(c)
    pairs = tree.query_pairs(2.0 * r.max() * (1.0 + gap_ratio), output_type="ndarray")
    if pairs.size == 0:
        return pairs.reshape(0, 2)
    i, j = pairs[:, 0], pairs[:, 1]
    d = np.linalg.norm(c[i] - c[j], axis=1)
    return pairs[d <= (r[i] + r[j]) * (1.0 + gap_ratio)]


def _relax(spec: SpecimenSpec, rng: np.random.Generator):
    """Steps 1-3 of the module docstring.

    Returns centres, radii, iterations, mean overlap ratio (over overlapping pairs, of
    the mean radius), largest overlap ratio, the radius reduction factor applied and
    whether the packing came to rest (every net force below REST_FORCE_RATIO of the mean
    overlap force) within ``max_iterations``.

    Arithmetic: only element-wise numpy operations (IEEE-exact on every x86-64 CPU),
    sequential sums (``np.bincount``) and numpy's pairwise reductions; no BLAS
    (``np.linalg.norm``, ``@``) and no ``einsum``, whose results depend on the CPU's SIMD
    kernels and thread count. The same seed therefore gives the same bits on any
    x86-64 machine with this numpy and scipy (tests/yade_scripts/rock/test_specimen.py
    checks it with numpy's SIMD dispatch switched off).
    """
    from scipy.spatial import cKDTree
    n = spec.expected_count()
    r = rng.uniform(spec.r_min_m, spec.r_max_m, n)
    w, h = spec.width_m, spec.height_m
    c = np.column_stack([rng.uniform(0, w, n), rng.uniform(0, h, n)])
    rm = r.mean()
    mass = (r / rm) ** 2
    # FIRE (Bitzek et al. 2006, PRL 97:170201) on the overlap energy, unit stiffness, in
    # units of the mean radius; its standard constants.
    dt0 = 0.1
    dt, dt_max, alpha, n_pos = dt0, 10 * dt0, 0.1, 0
    v = np.zeros_like(c)
    # Neighbour list with a skin, rebuilt only when some disk has moved half the skin:
    # the tree query dominates the cost otherwise.
    skin = 0.3 * rm
    pairs, c_at_build = None, None
    mean_ov = max_ov = 0.0
    shrink = 1.0
    at_rest = False
    it = 0
    for it in range(1, spec.max_iterations + 1):
        if pairs is None or np.abs(c - c_at_build).max() > 0.5 * skin:
            pairs = cKDTree(c).query_pairs(2.0 * r.max() + skin, output_type="ndarray")
            c_at_build = c.copy()
        i, j = pairs[:, 0], pairs[:, 1]
        dx, dy = c[j, 0] - c[i, 0], c[j, 1] - c[i, 1]
        dist = np.sqrt(dx * dx + dy * dy)
        ov = r[i] + r[j] - dist
        k = ov > 0
        i, j, ov = i[k], j[k], ov[k]
        scale = ov / np.maximum(dist[k], 1e-12 * rm)
        push_x, push_y = dx[k] * scale, dy[k] * scale
        f = np.empty_like(c)
        f[:, 0] = np.bincount(j, push_x, n) - np.bincount(i, push_x, n)
        f[:, 1] = np.bincount(j, push_y, n) - np.bincount(i, push_y, n)
        # Frictionless rigid walls: the overlap with a wall pushes along its normal.
        wall = np.column_stack([r - c[:, 0], c[:, 0] + r - w, r - c[:, 1], c[:, 1] + r - h])
        f[:, 0] += np.clip(wall[:, 0], 0, None) - np.clip(wall[:, 1], 0, None)
        f[:, 1] += np.clip(wall[:, 2], 0, None) - np.clip(wall[:, 3], 0, None)
        f /= rm
        mean_ov = float(ov.mean() / rm) if ov.size else 0.0
        max_ov = float(max(ov.max() if ov.size else 0.0, wall.max(), 0.0) / rm)
        # At rest: every net force small against the typical contact force (or absolute
        # when nothing overlaps, i.e. below jamming).
        if np.abs(f).max() < max(REST_FORCE_RATIO * mean_ov, 1e-6):
            if mean_ov <= spec.overlap_tolerance:
                at_rest = True
                break
            # Jammed with too much overlap (locked-in isotropic stress): shrink every
            # radius by half the mean overlap and relax again, as PFC's isotropic-stress
            # installation does.
            r *= 1.0 - 0.5 * mean_ov
            rm = r.mean()
            shrink *= 1.0 - 0.5 * mean_ov
            v[:] = 0.0
            dt, alpha, n_pos = dt0, 0.1, 0
            continue
        if np.sum(f * v) > 0:
            v_norm, f_norm = math.sqrt(np.sum(v * v)), math.sqrt(np.sum(f * f))
            v = (1 - alpha) * v + alpha * f * (v_norm / max(f_norm, 1e-300))
            n_pos += 1
            if n_pos > 5:
                dt, alpha = min(1.1 * dt, dt_max), 0.99 * alpha
        else:
            n_pos, dt, alpha = 0, 0.5 * dt, 0.1
            v[:] = 0.0
        v += dt * f / mass[:, None]
        c += dt * v * rm
    # Place disks exactly inside the walls.
    c[:, 0] = np.clip(c[:, 0], r, w - r)
    c[:, 1] = np.clip(c[:, 1], r, h - r)
    return c, r, it, mean_ov, max_ov, shrink, at_rest


def _remove_floaters(c, r, gap_ratio):
    """Step 4: drop disks with < 2 neighbours, repeatedly (a removal can make new ones)."""
    removed = 0
    while True:
        pairs = _pairs_within(c, r, gap_ratio)
        coord = np.bincount(pairs.ravel(), minlength=r.size)
        keep = coord >= 2
        if keep.all():
            return c, r, removed
        removed += int((~keep).sum())
        c, r = c[keep], r[keep]


class PackingNotConverged(ValueError):
    """The relaxation reached its iteration cap before the packing came to rest."""


def cache_dir() -> Path:
    """$ROCKBOLT_CACHE if set, else ~/.cache/rockbolt (never inside the repository)."""
    return Path(os.environ.get("ROCKBOLT_CACHE", Path.home() / ".cache" / "rockbolt"))


def generate_packing(spec: SpecimenSpec, *, use_cache: bool = True) -> Packing:
    """The packing of ``spec`` (module docstring), from the cache if it holds it."""
    path = cache_dir() / "packings" / f"{spec.key()}.npz"
    if use_cache and path.exists():
        z = np.load(path)
        packing = Packing(spec, z["centres_m"], z["radii_m"], int(z["iterations"]),
                          float(z["mean_overlap_ratio"]), float(z["max_overlap_ratio"]),
                          int(z["floaters_removed"]))
        note_packing(spec.key(), packing.content_hash())
        return packing
    rng = np.random.default_rng(spec.seed)
    c, r, iters, mean_ov, max_ov, shrink, at_rest = _relax(spec, rng)
    if not at_rest or mean_ov > spec.overlap_tolerance:
        raise PackingNotConverged(
            f"packing did not come to rest within max_iterations {spec.max_iterations} (-): "
            f"mean overlap {mean_ov:.3g} of the mean radius (overlap_tolerance "
            f"{spec.overlap_tolerance}); raise max_iterations, or lower "
            f"target_area_fraction {spec.target_area_fraction} (-) if it is far above "
            "jamming")
    c, r, removed = _remove_floaters(c, r, spec.bond_gap_ratio)
    packing = Packing(spec, c, r, iters, mean_ov, max_ov, removed)
    note_packing(spec.key(), packing.content_hash())
    if use_cache:
        save_npz(path, centres_m=c, radii_m=r, iterations=iters, mean_overlap_ratio=mean_ov,
                 max_overlap_ratio=max_ov, floaters_removed=removed)
    return packing
