"""Bonded rock and concrete: CPM micro-parameters and the calibrated material files.

Why CPM (YADE's concrete particle model: CpmMat, Ip2_CpmMat_CpmMat_CpmPhys,
Law2_ScGeom_CpmPhys_Cpm) and not another bonded law
  * It is a bonded law made for concrete and rock: cohesive bonds formed at the start,
    tensile softening with damage, a pressure-dependent shear yield surface, so UCS,
    tensile strength and friction angle are all micro-parameter controlled.
  * The reference distance of each bond is taken when it forms (``CpmPhys.refPD``), so a
    packing with small overlaps is stress-free after bonding: no locked-in stress to
    relax, no motion at rest.
  * With ``dmgTau`` and ``plTau`` left at -1 it has no viscosity, so strengths are
    rate-independent except through inertia, which the loading-rate checks measure.
  * ``scene.planar_engines`` already dispatches it; JCFpm (the other candidate) is kept
    for the bolt-rock peer of the interface law.

The CPM stiffness of a bond is ``kn = young * pi * min(r1, r2)^2 / refLength`` (a 3D
cross-section): the macroscopic modulus of a 2D slab read with the convention of
``conventions`` differs from ``young`` by a packing-dependent factor, which is why the
parameters are calibrated (``studies/rock/calibrate.py``) and not set from the targets.

Calibrated materials live in ``data/materials/<name>.json`` (one file per material,
written by ``studies/rock/calibrate.py``): the CPM parameters, the particle size they were
calibrated at, the targets and the achieved values. Every study loads them with
``load_material``.
"""
from __future__ import annotations

import dataclasses
import json
import math
from dataclasses import dataclass, field
from pathlib import Path

from ..common.atomic_write import write_text
from ..common.provenance import note_input
from ..common.validation import require_at_least, require_finite, require_positive, require_non_negative

MATERIALS_DIR = Path(__file__).resolve().parents[2] / "data" / "materials"


@dataclass(frozen=True)
class CpmParams:
    """CPM micro-parameters (the fields of ``CpmMat``), validated on construction.

    young_Pa (Pa): contact modulus (CpmMat.young), not the macroscopic one.
    ks_over_kn (-): shear over normal contact stiffness (CpmMat.poisson; not a Poisson ratio).
    friction_angle_deg (deg): contact friction angle of the shear yield surface.
    sigma_t_Pa (Pa): cohesion of the shear yield surface (CpmMat.sigmaT).
    eps_crack_onset (-): normal strain at which tensile damage starts; times young it is
        the contact tensile strength.
    rel_ductility (-): strain at full damage over eps_crack_onset (tension softening).
    density_kg_m3 (kg/m^3): particle density.
    """
    young_Pa: float
    ks_over_kn: float
    friction_angle_deg: float
    sigma_t_Pa: float
    eps_crack_onset: float
    rel_ductility: float
    density_kg_m3: float

    def __post_init__(self):
        require_positive("young_Pa", self.young_Pa, "Pa")
        r = require_positive("ks_over_kn", self.ks_over_kn, "(-)")
        # Free particle rotation softens the shear response of a random 2D packing, so a
        # macroscopic Poisson's ratio near 0.2 needs ks/kn somewhat above 1.
        if r > 3.0:
            raise ValueError(f"ks_over_kn must be in (0, 3] (-), got {self.ks_over_kn!r}")
        phi = require_finite("friction_angle_deg", self.friction_angle_deg, "deg")
        if not 0.0 <= phi < 90.0:
            raise ValueError(
                f"friction_angle_deg must be in [0, 90) deg, got {self.friction_angle_deg!r}")
        require_positive("sigma_t_Pa", self.sigma_t_Pa, "Pa")
        e0 = require_positive("eps_crack_onset", self.eps_crack_onset, "(-)")
        if e0 >= 0.1:
            raise ValueError(f"eps_crack_onset must be < 0.1 (-), got {self.eps_crack_onset!r}")
        require_at_least("rel_ductility", self.rel_ductility, 1.0, "(-)")
        require_positive("density_kg_m3", self.density_kg_m3, "kg/m^3")

    def cpm_mat(self, label: str = ""):
        """A YADE CpmMat with these parameters (rate-independent: no viscous damage)."""
        from yade import wrapper as w
        return w.CpmMat(young=self.young_Pa, poisson=self.ks_over_kn,
                        frictionAngle=math.radians(self.friction_angle_deg),
                        sigmaT=self.sigma_t_Pa, epsCrackOnset=self.eps_crack_onset,
                        relDuctility=self.rel_ductility, density=self.density_kg_m3,
                        label=label)

    def replace(self, **changes) -> "CpmParams":
        return dataclasses.replace(self, **changes)


PROPERTY_UNITS = {
    "ucs": "Pa", "youngs_modulus": "Pa", "poissons_ratio": "-", "cohesion": "Pa",
    "friction_angle": "deg", "tensile_strength": "Pa",
    "biaxial_strength_high": "Pa",
}
"""Macroscopic properties a material file may state as targets or achieved values
(biaxial_strength_high: the mean biaxial peak at the calibration's highest confinement)."""


@dataclass(frozen=True)
class CalibratedMaterial:
    """A material file: CPM parameters and the particle size they hold at.

    name: file stem in data/materials.
    cpm: the micro-parameters.
    mean_diameter_m (m), size_ratio (-): the particle size of the study that uses it
        (the calibration ran at this size).
    targets, achieved: {property: value in PROPERTY_UNITS}.
    provenance: how it was produced (git revision, yade version, wall time, ...).
    """
    name: str
    cpm: CpmParams
    mean_diameter_m: float
    size_ratio: float
    targets: dict = field(default_factory=dict)
    achieved: dict = field(default_factory=dict)
    provenance: dict = field(default_factory=dict)

    def __post_init__(self):
        if not self.name or not self.name.replace("_", "").isalnum():
            raise ValueError(f"name must be a non-empty identifier, got {self.name!r}")
        require_positive("mean_diameter_m", self.mean_diameter_m, "m")
        require_at_least("size_ratio", self.size_ratio, 1.0, "(-)")
        for kind in ("targets", "achieved"):
            for prop, value in getattr(self, kind).items():
                if prop not in PROPERTY_UNITS:
                    raise ValueError(f"{kind}: unknown property {prop!r}; "
                                     f"known: {sorted(PROPERTY_UNITS)}")
                require_finite(f"{kind}[{prop}]", value, PROPERTY_UNITS[prop])

    def to_dict(self) -> dict:
        return dataclasses.asdict(self)

    @classmethod
    def from_dict(cls, d: dict) -> "CalibratedMaterial":
        d = dict(d)
        d["cpm"] = CpmParams(**d["cpm"])
        return cls(**d)


def material_path(name: str, directory: Path | None = None) -> Path:
    return Path(directory or MATERIALS_DIR) / f"{name}.json"


def load_material(name: str, directory: Path | None = None) -> CalibratedMaterial:
    """The calibrated material ``data/materials/<name>.json``, validated."""
    path = material_path(name, directory)
    if not path.exists():
        raise FileNotFoundError(f"no calibrated material {name!r} at {path}; "
                                "run `make calibrate`")
    note_input(path)
    with open(path) as f:
        return CalibratedMaterial.from_dict(json.load(f))


def save_material(material: CalibratedMaterial, directory: Path | None = None) -> Path:
    """Write the material file (write to a temporary file, then rename)."""
    return write_text(material_path(material.name, directory), material_text(material))


def material_text(material: CalibratedMaterial) -> str:
    """The material file's text (what ``save_material`` writes)."""
    return json.dumps(material.to_dict(), indent=2, sort_keys=True) + "\n"


def available_materials(directory: Path | None = None) -> list:
    return sorted(p.stem for p in Path(directory or MATERIALS_DIR).glob("*.json"))
