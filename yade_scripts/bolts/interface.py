"""Parameters of the bolt-rock interface (the PIM's four micro-parameters) and the
switches of its corrections. The law itself is C++ (engines/include/pim)."""
from __future__ import annotations

from dataclasses import dataclass, fields

from ..common.paper_data import lab_parameters, tunnel_parameters
from ..common.validation import require_non_negative, require_positive


@dataclass(frozen=True)
class InterfaceParameters:
    """Interface micro-parameters, per unit area of the interface plane.

    normal_stiffness_N_per_m3: k_n,sj, normal force per area per closure (N/m^3).
    shear_stiffness_N_per_m3: k_s,sj, shear force per area per slip (N/m^3).
    friction_coefficient: mu (-).
    cohesion_Pa: c_sj, shear strength at zero normal stress (Pa).
    cohesion_breaks_on_slip: brittle cohesion (PFC's bonded smooth joint): a contact loses
        its cohesion when it first slips or opens, and only contacts present when the bolt
        is installed have any. False: Mohr-Coulomb with cohesion kept while slipping.
    dilation_angle_deg (deg): PFC's smooth-joint dilation: while a contact slips its normal
        force grows by k_n A tan(psi) times the slip (0: none; engines/include/pim).
    dilation_slip_limit_m (m): the slip over which a contact dilates, as a rib of that
        half-length is ridden over; over the next as much slip it closes again, then slides
        flat, so the dilation ends and its load peaks (0: no end).
    """

    normal_stiffness_N_per_m3: float
    shear_stiffness_N_per_m3: float
    friction_coefficient: float
    cohesion_Pa: float = 0.0
    cohesion_breaks_on_slip: bool = False
    dilation_angle_deg: float = 0.0
    dilation_slip_limit_m: float = 0.0

    def __post_init__(self):
        require_positive("interface normal_stiffness_N_per_m3", self.normal_stiffness_N_per_m3,
                         "N/m^3")
        require_positive("interface shear_stiffness_N_per_m3", self.shear_stiffness_N_per_m3,
                         "N/m^3")
        require_non_negative("interface friction_coefficient", self.friction_coefficient, "(-)")
        require_non_negative("interface cohesion_Pa", self.cohesion_Pa, "Pa")
        psi = require_non_negative("interface dilation_angle_deg", self.dilation_angle_deg,
                                   "deg")
        if psi >= 90.0:
            raise ValueError(f"interface dilation_angle_deg must be below 90 deg, got {psi!r}")
        require_non_negative("interface dilation_slip_limit_m", self.dilation_slip_limit_m, "m")

    @classmethod
    def from_table(cls, values: dict) -> "InterfaceParameters":
        """From a paper table column ({(group, parameter): value})."""
        return cls(normal_stiffness_N_per_m3=values[("interface", "normal_stiffness")],
                   shear_stiffness_N_per_m3=values[("interface", "shear_stiffness")],
                   friction_coefficient=values[("interface", "friction_coefficient")],
                   cohesion_Pa=values[("interface", "cohesion")])

    @classmethod
    def paper_lab(cls, test: str) -> "InterfaceParameters":
        """Table 1 values of the 'pullout' or 'shear' test."""
        return cls.from_table(lab_parameters(test))

    @classmethod
    def paper_tunnel(cls) -> "InterfaceParameters":
        return cls.from_table(tunnel_parameters())

    def to_engine(self):
        from .. import _pim
        return _pim.InterfaceParameters(self.normal_stiffness_N_per_m3,
                                        self.shear_stiffness_N_per_m3,
                                        self.friction_coefficient, self.cohesion_Pa,
                                        bool(self.cohesion_breaks_on_slip),
                                        float(self.dilation_angle_deg),
                                        float(self.dilation_slip_limit_m))


@dataclass(frozen=True)
class Corrections:
    """The PIM corrections, each switchable alone (see engines/include/pim/corrections.hpp
    for what error each corrects). ``Corrections.none()`` is the plain smooth-joint law.
    The paper's shear force compensation is not among them: corrections.hpp says why."""

    area_equalization: bool = True
    normal_stiffness_adjustment: bool = True
    shear_stiffness_adjustment: bool = True
    surplus_force_recapture: bool = True
    normal_force_redistribution: bool = True

    @classmethod
    def none(cls) -> "Corrections":
        return cls(**{f.name: False for f in fields(cls)})

    @property
    def label(self) -> str:
        on = [f.name for f in fields(self) if getattr(self, f.name)]
        return "all" if len(on) == len(fields(self)) else ("none" if not on else "+".join(on))

    def to_engine(self):
        from .. import _pim
        return _pim.Corrections(**{f.name: getattr(self, f.name) for f in fields(self)})
