"""Five ways to put a rock bolt into a 2D bonded-particle scene, behind one switch.

``BoltMethod`` is the switch; ``METHODS`` holds, for each, what it models, what it ignores,
the rock law it needs and the parameters the back analysis fits (names of
``lab.cases.PARAMETERS``). ``build_scene`` builds a bolted scene by any of them; it is
``bolted_block.build_bolted_block``'s body, so every scene made like a bolted block (the
pull-out test included) takes ``method=``.

Every method reads the same inputs: the bolt's axis and diameter, the bolt body
(``body.BoltBodyParameters``) and the interface (``interface.InterfaceParameters``: k_n,
k_s per area, mu, c, brittle cohesion, dilation). Each maps them onto its own law; the
mapping is stated in the method's ``MethodInfo`` and where it is coded.

Where each method acts relative to the bonding step (``rock.bonding.bond_and_set_timestep``,
the step at which bonds form and the time step is set)

=====================  ======================================  =============================
method                 before bonding                          after bonding
=====================  ======================================  =============================
(a) pim, (b) pim_plain bolt balls laid over the rock (no        nothing: the PIM engine
                       collision with it), PIM engine in the     couples bolt and rock each
                       engine list                               step
(c) jcfpm_smooth_joint the whole scene on JCFpm: rock mapped     nothing: bolt-rock pairs
                       from its CPM values, joint flags on the   that overlap at the bonding
                       rock near the bolt and on the balls,      step are bonded on-joint
                       balls made JCFpm (their chain bonds       contacts (joint cohesion)
                       stay CohFrict)
(d) bonded_element     rock particles overlapping the bolt       bolt-rock bonds created at
                       removed from the packing; balls laid,     zero force (CohFrict), the
                       colliding with the rock                   time step already counts them
(e) strengthened_zone  rock particles of the zone get a stiffer, the zone's edge bonds (zone
                       stronger, heavier CPM material (their     to rock) replaced by CohFrict
                       mutual bonds are the bolt)                interface bonds at zero force
=====================  ======================================  =============================

Status (issue 12)
  Done: the five methods build and pull out of the reduced pull-out scene of the tests
  (tests/yade_scripts/bolts/test_methods.py: peak, rising branch, force balance, each
  method's defining property); the default (a) is the bolted block's sequence before
  methods existed, bit for bit (same test file), and reproduces the reduced pull-out of
  tests/yade_scripts/lab/test_pullout.py to every digit. (c) works only with its whole
  scene on JCFpm: with a CPM rock YADE crashes (below).
  Fitted: each method's free parameters for the pull-out (``free_parameters``, by
  studies/methods/pullout_methods.py into data/fitted/methods/), and the accuracy,
  stability and scene-size studies run on them (results/methods/README.md says which
  runs are current). The direct shear test takes ``method=`` for (a) to (d)
  (tests/yade_scripts/lab/test_direct_shear.py); (e) cannot bolt its joint (no rock bond
  crosses it) and is refused there. Not done: the methods' direct shear fits and runs.

What YADE 2023.02a allowed and refused (checked on this build; studies/bolts/method_checks.py
repeats the checks)
  * Two contact laws in one InteractionLoop: allowed (the scenes already run CPM and
    CohFrict side by side). The phys functor is chosen by the pair of *materials*, so a pair
    (CpmMat, JCFpmMat) has none: the first step stops with "Undefined or ambiguous IPhys
    dispatch for types CpmMat and JCFpmMat." A CPM rock with a JCFpm law only for bolt-rock
    pairs therefore needs the JCFpmPhys set by hand, and then crashes: when such a bond
    breaks, JCFpm's law casts the rock's CpmState to JCFpmState and dereferences it
    (segmentation fault, exit 139, in the check); CPM's law static-casts to CpmState the
    other way round. So (c) runs its whole scene on JCFpm.
  * An interaction's phys can be replaced from Python (``i.phys = CohFrictPhys(...)``), and
    the law dispatcher then runs the law of the new phys: a CohFrict bond between a CpmMat
    and a CohFrictMat body, or between two JCFpmMat bodies, works. But a phys made in
    Python is freed through Python: when YADE's loop thread erases its interaction (a
    broken bond that separates) the process aborts ("PyThreadState_Get: the function must
    be called with the GIL held"). (d) and (e) therefore have YADE's own
    Ip2_CohFrictMat_CohFrictMat_CohFrictPhys make each bond (both bodies wear a CohFrictMat
    for that call) and set its values from Python (``_make_bond``).
  * Bolt-rock pairs that touch later (after a bond broke) get a plain frictional contact
    from ``Ip2_FrictMat_FrictMat_FrictPhys``. CPM's own ``Ip2_FrictMat_CpmMat_FrictPhys``
    cannot serve: it is ordered (FrictMat first), and a pair whose CPM body has the lower
    id stops the process ("Assertion `!swap' failed", InteractionLoop.cpp:159).
  * A body's material and state can be replaced before the first step (``b.material``,
    ``b.state``); interactions that already have a phys keep it. (c) lays the bolt as a
    CohFrict chain and then makes its balls JCFpm.
  * The bonds made here set CohFrict's ``unpMax = -1`` (no limit on plastic opening): by
    the law's rule in YADE's source a limit of 0 would break a bond made across a gap.
"""
from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from enum import Enum

import numpy as np

from ..common import scene
from ..common.validation import require_non_negative, require_positive
from .body import Bolt, bolt_bond_states, lay_bolt_balls
from .interface import Corrections


class BoltMethod(str, Enum):
    """The bolt representation of a scene (module docstring; ``METHODS`` describes each)."""

    PIM = "pim"
    PIM_PLAIN = "pim_plain"
    JCFPM_SMOOTH_JOINT = "jcfpm_smooth_joint"
    BONDED_ELEMENT = "bonded_element"
    STRENGTHENED_ZONE = "strengthened_zone"

    @classmethod
    def of(cls, value) -> "BoltMethod":
        """The method named by value (a BoltMethod or its string value)."""
        if isinstance(value, cls):
            return value
        try:
            return cls(value)
        except ValueError:
            raise ValueError(f"method must be one of {[m.value for m in cls]}, got "
                             f"{value!r}") from None

    @property
    def uses_pim(self) -> bool:
        return self in (BoltMethod.PIM, BoltMethod.PIM_PLAIN)

    @property
    def info(self) -> "MethodInfo":
        return METHODS[self]


@dataclass(frozen=True)
class MethodInfo:
    """What a method is: letter and title; what it models and what it ignores; the rock law
    it needs; the parameters the back analysis fits for each lab test (names of
    ``lab.cases.PARAMETERS``) and what they become in the method's law; the back
    analysis's first Jacobian, d log(peak, displacement at peak) / d log(parameters) per
    test (lab.back_analysis.broyden_fit), and where its search starts."""

    letter: str
    title: str
    models: str
    ignores: str
    rock_law: str
    free_parameters: dict
    parameter_meaning: str
    jacobian_guess: dict = None
    start_note: str = ""


_FREE = {"pullout": ("interface_cohesion_Pa", "interface_shear_stiffness_N_per_m3"),
         "shear": ("interface_normal_stiffness_N_per_m3", "bond_shear_strength_Pa")}
_STIFFNESSES = {"pullout": ("interface_normal_stiffness_N_per_m3",
                            "interface_shear_stiffness_N_per_m3"),
                "shear": _FREE["shear"]}
# The physics of a smooth interface (studies/lab/back_analysis.py): pull-out peak ~ c,
# u_peak ~ c / k_s; shear peak ~ bond strength, u_peak ~ strength / k_n.
_SMOOTH_JACOBIAN = {"pullout": [[1.0, 0.0], [1.0, -1.0]], "shear": [[0.0, 1.0], [-1.0, 1.0]]}
_START_PER_AREA = ("the PIM's start (lab.cases.starting_values, or its stored fit) over the "
                   "method's installed bonded area / 2 L t at the base resolution "
                   "(studies/bolts/method_checks.py)")

# The registry: one entry per method. To add a method: a BoltMethod member, its MethodInfo
# here, a builder in _BUILDERS (it lays the bolts around the bonding step and returns a
# coupling object with the interface of _Coupling), and a test in
# tests/yade_scripts/bolts/test_methods.py that asserts its defining property.
METHODS = {
    BoltMethod.PIM: MethodInfo(
        "a", "PIM, corrections on (this package's model)",
        models="bolt balls laid over the rock, nothing removed; bolt-rock contacts resolved "
               "on the bolt surface (smooth joint) by the C++ law with the five corrections: "
               "the contact areas sum to the interface's real area, stiffness and forces "
               "redistributed so the interface behaves as its parameters say whatever the "
               "particle size and arrangement",
        ignores="the rock across a laid-over bolt stays bonded (bolts.inclusion cuts it); "
                "no bolt pre-stress, no ductile yield of the bolt, bending never breaks a "
                "bond (CohFrict)",
        rock_law="CPM", free_parameters=_FREE,
        parameter_meaning="k_n, k_s per area of the interface, c per area, mu: as the "
                          "paper's PIM (brittle cohesion optional, dilation optional)",
        jacobian_guess=_SMOOTH_JACOBIAN,
        start_note="the stored fit (data/fitted/<test>.json)"),
    BoltMethod.PIM_PLAIN: MethodInfo(
        "b", "PIM with every correction off (the plain smooth-joint law, same code)",
        models="as (a): the same engine, contact geometry and law, Corrections.none()",
        ignores="what the corrections correct: each contact's area is the smooth joint's "
                "pi min(R1, R2)^2 (the areas need not sum to the interface's), no stiffness "
                "adjustment, a contact's force is lost when it ends or slips, no normal "
                "redistribution; and all that (a) ignores",
        rock_law="CPM", free_parameters=_FREE,
        parameter_meaning="as (a)", jacobian_guess=_SMOOTH_JACOBIAN,
        start_note=_START_PER_AREA),
    BoltMethod.JCFPM_SMOOTH_JOINT: MethodInfo(
        "c", "YADE's built-in smooth joint (JCFpm, smoothJoint=True)",
        models="bolt balls laid over the rock; each bolt-rock pair a JCFpm on-joint "
               "contact: forces along and across the bolt's direction (not the particle "
               "surfaces), k = joint stiffness x pi min(R1, R2)^2, Coulomb slip with joint "
               "cohesion (brittle: tension up to c, lost at the first slip or break) and dilation",
        ignores="contact areas pi min(R)^2 that do not sum to the interface's area (the "
                "fitted values absorb it); a contact erased after sliding 2 min(R1, R2) "
                "restarts from zero force; the joint plane is the bolt's straight axis (not "
                "the deformed one); non-brittle cohesion cannot be expressed. The rock is "
                "JCFpm, not CPM (YADE refuses the mixed pair, module docstring): mapped "
                "contact by contact from the CPM values (mean normal stiffness of the "
                "packing's pairs, tensile and shear strength at CPM's crack onset), "
                "brittle, without CPM's tension softening: E as CPM's, UCS about half "
                "unless its strengths are scaled (MethodOptions.jcfpm_strength_scale; "
                "studies/bolts/method_checks.py measures both)",
        rock_law="JCFpm (mapped from the CPM material)", free_parameters=_FREE,
        parameter_meaning="jointNormalStiffness = k_n, jointShearStiffness = k_s, "
                          "jointCohesion = c, jointFrictionAngle = atan(mu), "
                          "jointDilationAngle = psi, per pi min(R)^2 of each contact",
        jacobian_guess=_SMOOTH_JACOBIAN,
        start_note=_START_PER_AREA + "; the rock's strengths scaled to the CPM concrete's "
                   "UCS (MethodOptions.jcfpm_strength_scale)"),
    BoltMethod.BONDED_ELEMENT: MethodInfo(
        "d", "bonded-element bolt (PFC practice)",
        models="the rock particles that overlap the bolt are removed before bonding (and "
               "any left with fewer than two bonds); bolt balls are bonded to every rock "
               "particle within a gap of their surface by YADE's cohesive-frictional "
               "bonds: k_n, k_s per area times A = 2 min(R, r) t (PFC's parallel-bond "
               "area), shear strength c A + mu F_n; brittle cohesion: tension up to c A "
               "until the bond breaks on slip or opening (the PIM's rule), else no tension "
               "and plastic shear; then frictional contact",
        ignores="the particle arrangement changes (a hole with a rough wall, gaps bridged "
                "by bonds); forces act at the particle contacts, so the rock rides over "
                "the bolt balls' bumps; no area equalization (bond areas are per pair); "
                "no moment in the bolt-rock bonds; no dilation",
        rock_law="CPM", free_parameters=_STIFFNESSES,
        parameter_meaning="bolt-rock bond kn = k_n A, ks = k_s A, shear adhesion c A, "
                          "friction mu; A = 2 min(R, r) t per bond. Pull-out: the rock "
                          "keyed between the balls carries the load, so k_n and k_s set "
                          "the peak, not c (reduced scene: c from 3.45e5 to 1e3 Pa moved "
                          "the peak by 0.1% at Table 1's k_n, 5% at k_n / 10; mu from 0.83 "
                          "to 0.1 by 0.1%)",
        # Reduced scene (tests' pull-out): k_n / 10 -> peak / 5.1, u x 1.7; then k_s x 10
        # -> peak x 2.1, u x 1.15 (at the stroke's end).
        jacobian_guess={"pullout": [[0.7, 0.3], [-0.2, 0.1]],
                        "shear": _SMOOTH_JACOBIAN["shear"]},
        start_note=_START_PER_AREA),
    BoltMethod.STRENGTHENED_ZONE: MethodInfo(
        "e", "strengthened zone (no bolt body)",
        models="the rock particles whose centres lie within the zone's half-width of the "
               "bolt axis are the bolt: their mutual CPM bonds are stiffened by the bolt's "
               "share of the zone's section (E x (1 + EA_bolt / (E_rock 2 w t))), "
               "strengthened likewise (tension by the bolt's tensile force, shear by its "
               "shear force), their density raised by the bolt's mass per length; the "
               "bonds across the zone's edge carry the interface as CohFrict bonds "
               "(as (d)); the head is the zone's particles within one rock diameter of "
               "its end",
        ignores="the bolt's own geometry (its diameter becomes the zone's width, at least "
                "one rock particle), the bolt's bending stiffness beyond the rock's, the "
                "smooth bolt surface (the interface is the zone's rough edge), no area "
                "equalization, no dilation",
        rock_law="CPM", free_parameters=_STIFFNESSES,
        parameter_meaning="edge bonds as (d)'s bolt-rock bonds; bond_shear_strength_Pa "
                          "sets the zone's shear strengthening through the bolt's shear "
                          "force. Pull-out: the zone's rough edge is keyed into the "
                          "concrete, which fails in a cone (reduced scene: c, mu and k_s "
                          "over two decades moved the peak by -1% to +15%, k_n / 10 by "
                          "+46%): no interface value sets the peak; if the cone is "
                          "stronger than the target at the base resolution, (e) cannot "
                          "meet it, and that is its result",
        # Reduced scene: k_n / 10 -> peak x 1.46, u x 1.27; k_s x 10 -> x 1.15, x 0.99;
        # near singular: the search may stop at max_runs.
        jacobian_guess={"pullout": [[-0.17, 0.05], [-0.10, 0.03]],
                        "shear": _SMOOTH_JACOBIAN["shear"]},
        start_note=_START_PER_AREA),
}


@dataclass(frozen=True)
class MethodOptions:
    """Settings of the methods that have any (SI units; none of them is fitted).

    bond_gap_over_diameter (-), (d): a rock particle is bonded to a bolt ball when the gap
        between their surfaces is at most this many mean rock diameters.
    zone_half_width_m (m), (e): half-width w of the zone; None: the narrowest from the
        larger of the bolt radius and the mean rock radius up (in tenths of a mean
        diameter) whose particles form one bonded chain from head to deep end (a zone
        narrower than a particle holds no chain).
    zone_stiffness_factor, zone_strength_factor (-), (e): the zone bonds' factors on the
        rock's E and on its tensile and shear strength; None: from the bolt's share
        (``zone_factors``).
    joint_reach_over_diameter (-), (c): rock particles within the bolt radius + their own
        radius + this many mean diameters of the axis carry the joint flag (those that can
        touch the bolt while the test runs).
    jcfpm_strength_scale (-), (c): factor on the JCFpm rock's contact strengths (tensile
        and cohesion) over their contact-by-contact mapping from CPM (``jcfpm_rock_values``;
        1: the mapping). Mapped, the brittle JCFpm concrete has CPM's E but about half its
        UCS (studies/bolts/method_checks.py measures both and the scale that matches).
    """
    bond_gap_over_diameter: float = 0.5
    zone_half_width_m: float | None = None
    zone_stiffness_factor: float | None = None
    zone_strength_factor: float | None = None
    joint_reach_over_diameter: float = 1.0
    jcfpm_strength_scale: float = 1.0

    def __post_init__(self):
        require_positive("jcfpm_strength_scale", self.jcfpm_strength_scale, "(-)")
        require_non_negative("bond_gap_over_diameter", self.bond_gap_over_diameter, "(-)")
        require_non_negative("joint_reach_over_diameter", self.joint_reach_over_diameter, "(-)")
        for name, unit in (("zone_half_width_m", "m"), ("zone_stiffness_factor", "(-)"),
                           ("zone_strength_factor", "(-)")):
            if getattr(self, name) is not None:
                require_positive(name, getattr(self, name), unit)


BOND_TENSILE_OVER_COHESION = 1.0
"""(c), (d), (e): a brittle interface bond's tensile strength over its cohesion (-), as the
PIM's (a bonded contact holds tension up to c A until it breaks: engines/include/pim/
contact_law.hpp). JCFpm would carry unlimited tension with a zero tensile strength."""

# ---- geometry ---------------------------------------------------------------------------
def _axis(start_m, end_m):
    a, b = np.asarray(start_m[:2], float), np.asarray(end_m[:2], float)
    length = float(np.hypot(*(b - a)))
    t = (b - a) / length
    n = np.array([-t[1], t[0]])
    # One orientation for parallel bolts whatever their direction (JCFpm's joint test
    # compares normals: parallel bolts must give the rock the same one).
    if n[0] < 0 or (n[0] == 0 and n[1] < 0):
        n = -n
    return a, b, t, n, length


def _segment_distance(points, a, b):
    """Distance (m) of each point to the segment a-b, and the projection along it (m)."""
    r = b - a
    length2 = float(r @ r)
    s = (points - a) @ r / length2
    clipped = np.clip(s, 0.0, 1.0)
    d = np.hypot(*(points - (a + clipped[:, None] * r)).T)
    return d, s * math.sqrt(length2)


class _Made:
    """A YADE material made here, in the shape rock.bonding.add_bonded_rock takes (an
    object with ``cpm_mat``): the zone of (e) and the JCFpm rock of (c)."""

    def __init__(self, material):
        self.material = material

    def cpm_mat(self, label=""):
        return self.material


def _subset(packing, keep):
    return dataclasses.replace(packing, centres_m=packing.centres_m[keep],
                               radii_m=packing.radii_m[keep])


def _add_functors(phys=(), laws=()):
    """Add phys and law functors to the scene's InteractionLoop."""
    from yade import O
    from yade import wrapper as w
    loop = next(e for e in O.engines if isinstance(e, w.InteractionLoop))
    loop.physDispatcher.functors = list(loop.physDispatcher.functors) + list(phys)
    loop.lawDispatcher.functors = list(loop.lawDispatcher.functors) + list(laws)


def _make_bond(id1, id2, kn, ks, adhesion_N, tan_friction, brittle):
    """A CohFrict bond between two bodies at zero force where they are now, whatever their
    materials and their gap (module docstring). An interaction the pair has is replaced.

    The phys is made by YADE's own Ip2_CohFrictMat_CohFrictMat_CohFrictPhys (both bodies
    wear a CohFrictMat for the call, then get their own back) and its values are then set:
    a phys made in Python and given to an interaction is freed through Python, which
    aborts the run ("PyThreadState_Get: ... GIL is released") when YADE's loop thread
    erases the interaction (a broken bond that separates)."""
    from yade import O, utils
    try:
        inter = O.interactions[id1, id2]
    except IndexError:
        inter = None
    if inter is not None:
        O.interactions.erase(id1, id2)
    b1, b2 = O.bodies[id1], O.bodies[id2]
    own = (b1.material, b2.material)
    b1.material = b2.material = _bonding_material()
    try:
        inter = utils.createInteraction(id1, id2)
    finally:
        b1.material, b2.material = own
    p = inter.phys
    # Brittle: tension up to the cohesion's force until the bond breaks (the PIM's rule);
    # otherwise no tension, and an opened bond remembers its gap (CohFrict's unp).
    tension = BOND_TENSILE_OVER_COHESION * adhesion_N if brittle else 0.0
    p.kn, p.ks, p.kr, p.ktw = float(kn), float(ks), 0.0, 0.0
    p.normalAdhesion, p.shearAdhesion = float(tension), float(adhesion_N)
    p.tangensOfFrictionAngle = float(tan_friction)
    p.fragile, p.cohesionBroken, p.initCohesion = bool(brittle), False, False
    p.momentRotationLaw, p.unpMax = False, -1.0
    p.unp = float(inter.geom.penetrationDepth)
    return inter


_BONDING_MATERIAL = {}


def _bonding_material():
    """The CohFrictMat bodies wear while a bond is made (not in O.materials: no body keeps
    it)."""
    from yade import wrapper as w
    mat = _BONDING_MATERIAL.get("mat")
    if mat is None:
        mat = w.CohFrictMat(young=1.0, poisson=1.0, density=1.0, frictionAngle=0.0,
                            isCohesive=False, momentRotationLaw=False, label="bond_maker")
        _BONDING_MATERIAL["mat"] = mat
    return mat


def _bond_area(r1, r2, t):
    """(d), (e): a bolt-rock or edge bond's area (m^2), 2 min(R1, R2) t: PFC's parallel
    bond of radius multiplier 1 between disks of thickness t."""
    return 2.0 * min(r1, r2) * t


def _require_no_dilation(method, interface):
    if interface.dilation_angle_deg > 0:
        raise ValueError(f"method {method.value!r} has no interface dilation: "
                         f"dilation_angle_deg must be 0 deg, got {interface.dilation_angle_deg}")


# ---- the couplings: what a scene's bolts are, seen from a test ------------------------
class _Coupling:
    """What a lab test reads from the bolts of a non-PIM scene (the PimInterface offers the
    same through its own members): slab_thickness_m, bolts, critical_timestep_s() (for
    common.guards), contacts() (a table like the PIM's), resistance_N(bolt) (the rock's
    force on the bolt), head_ids(bolt), broken_bolt_bonds(bolt), crack_recorder(ids),
    installed_area_m2(bolt, length) (the area the law uses, over the first length of the
    bolt)."""

    method: BoltMethod

    def __init__(self, interface, slab_thickness_m, bolts):
        self.parameters = interface
        self.slab_thickness_m = slab_thickness_m
        self.bolts = list(bolts)
        self.installed = None  # contacts() right after installation

    def bodies(self, bolt):
        return list(bolt.ball_ids)

    def head_ids(self, bolt):
        return [bolt.ball_ids[-1]]

    def resistance_N(self, bolt) -> np.ndarray:
        """The rock's resistance to the bolt's motion (N, x and y): minus the force of
        everything outside the bolt on it, i.e. minus the sum of the forces on its bodies
        (the bonds inside the bolt cancel in the sum)."""
        from yade import O
        f = np.zeros(2)
        for i in self.bodies(bolt):
            v = O.forces.f(i)
            f[0] += v[0]
            f[1] += v[1]
        return -f

    def broken_bolt_bonds(self, bolt) -> int:
        return sum(1 for *_, intact in bolt_bond_states(bolt) if not intact)

    def crack_recorder(self, rock_ids):
        from ..analysis.cracks import CrackRecorder
        return CrackRecorder(rock_ids)

    def installed_area_m2(self, bolt_index: int, length_m: float) -> float:
        c = self.installed
        sel = (c["bolt"] == bolt_index) & (c["arc_length_m"] <= length_m)
        return float(c["area_m2"][sel].sum())

    def mark_installed(self):
        self.installed = self.contacts()

    # contacts() and critical_timestep_s() per method

    def _pairs(self, bolt_index):
        """(interaction, bolt body id, rock id) of every interaction between the bolt's
        bodies and bodies outside it."""
        from yade import O
        bolt = self.bolts[bolt_index]
        own = set(self.bodies(bolt))
        for i in self.bodies(bolt):
            for inter in O.bodies[i].intrs():
                if not inter.isReal:
                    continue
                other = inter.id2 if inter.id1 == i else inter.id1
                if other in own or O.bodies[other].groupMask & scene.BOLT_GROUP:
                    continue
                yield inter, i, other

    def _table(self, rows):
        keys = ("bolt", "rock_id", "side", "arc_length_m", "area_m2", "normal_force_N",
                "shear_force_N", "bonded", "slipping", "contact_point_m")
        if not rows:
            out = {k: np.zeros(0) for k in keys}
            out["shear_force_N"] = np.zeros((0, 2))
            out["contact_point_m"] = np.zeros((0, 2))
            return out
        cols = list(zip(*rows))
        out = {k: np.asarray(v) for k, v in zip(keys, cols)}
        for k in ("bolt", "rock_id", "side"):
            out[k] = out[k].astype(np.int64)
        for k in ("bonded", "slipping"):
            out[k] = out[k].astype(bool)
        return out

    def _geometry_row(self, bolt_index, inter, bolt_body, rock_id):
        """side (+1/-1), arc length from the bolt's start (m), contact point (x, y), and the
        sign that turns a force on body 2 into the force on the rock."""
        from yade import O
        a, b, t, n, _ = _axis(self.bolts[bolt_index].start_m, self.bolts[bolt_index].end_m)
        p = O.bodies[rock_id].state.pos
        cp = inter.geom.contactPoint
        side = 1 if (p[0] - a[0]) * n[0] + (p[1] - a[1]) * n[1] >= 0 else -1
        arc = (cp[0] - a[0]) * t[0] + (cp[1] - a[1]) * t[1]
        to_rock = 1.0 if inter.id2 == rock_id else -1.0
        return side, float(arc), (float(cp[0]), float(cp[1])), to_rock


class JcfpmCoupling(_Coupling):
    """(c): bolt-rock pairs are JCFpm on-joint contacts (YADE interactions)."""

    method = BoltMethod.JCFPM_SMOOTH_JOINT

    def contacts(self) -> dict:
        from yade import wrapper as w
        rows = []
        for k in range(len(self.bolts)):
            for inter, ball, rock in self._pairs(k):
                p = inter.phys
                if not isinstance(p, w.JCFpmPhys) or not p.isOnJoint:
                    continue
                side, arc, cp, to_rock = self._geometry_row(k, inter, ball, rock)
                jn = p.jointNormal
                fn = p.normalForce.dot(jn)  # kn D along the joint normal: > 0 compression
                fs = to_rock * p.shearForce
                limit = p.FsMax + max(fn, 0.0) * p.tanFrictionAngle
                rows.append((k, rock, side, arc, p.crossSection, fn, (fs[0], fs[1]),
                             bool(p.isCohesive), bool(fs.norm() >= 0.999 * limit), cp))
        return self._table(rows)

    def critical_timestep_s(self) -> float:
        """sqrt(m / k) of the lightest movable body under the on-joint springs it can get:
        a rock particle touches at most two balls of a bolt, a ball at most six rock
        particles (k = max(k_n, k_s) pi min(R, r)^2 each)."""
        from yade import O
        k_area = max(self.parameters.normal_stiffness_N_per_m3,
                     self.parameters.shear_stiffness_N_per_m3)
        dt = math.inf
        for bolt in self.bolts:
            R = bolt.radius_m
            for i in self._flagged:
                st, r = O.bodies[i].state, O.bodies[i].shape.radius
                if st.blockedDOFs != "xyzXYZ":
                    dt = min(dt, math.sqrt(st.mass / (2.0 * k_area * math.pi * min(R, r) ** 2)))
            for i in bolt.ball_ids:
                st = O.bodies[i].state
                if st.blockedDOFs != "xyzXYZ":
                    dt = min(dt, math.sqrt(st.mass / (6.0 * k_area * math.pi * R ** 2)))
        return dt

    def crack_recorder(self, rock_ids):
        return JcfpmCrackRecorder(rock_ids)


class BondedCoupling(_Coupling):
    """(d) and (e): bolt-rock (or zone-rock) bonds are CohFrict bonds made by hand."""

    def __init__(self, interface, slab_thickness_m, bolts, method):
        super().__init__(interface, slab_thickness_m, bolts)
        self.method = method
        self.planned = []   # (bolt index, bolt body, rock id, area m^2) of every bond
        self.frictional_k_N_per_m = {}  # body id -> stiffest later frictional contact (N/m)

    def plan(self, bolt_index, bolt_body, rock_id, area_m2):
        self.planned.append((bolt_index, int(bolt_body), int(rock_id), float(area_m2)))

    def install(self):
        """Create the planned bonds at zero force (after the bonding step)."""
        itf = self.parameters
        for _, a, b, area in self.planned:
            _make_bond(a, b, itf.normal_stiffness_N_per_m3 * area,
                       itf.shear_stiffness_N_per_m3 * area, itf.cohesion_Pa * area,
                       itf.friction_coefficient, itf.cohesion_breaks_on_slip)
        self.mark_installed()

    def contacts(self) -> dict:
        from yade import wrapper as w
        area = {(a, b): s for _, a, b, s in self.planned}
        rows = []
        for k in range(len(self.bolts)):
            for inter, own, rock in self._pairs(k):
                p = inter.phys
                if not isinstance(p, (w.CohFrictPhys, w.FrictPhys)):
                    continue
                side, arc, cp, to_rock = self._geometry_row(k, inter, own, rock)
                fn = p.normalForce.dot(inter.geom.normal)  # > 0 in compression
                fs = to_rock * p.shearForce
                bonded = isinstance(p, w.CohFrictPhys) and not p.cohesionBroken
                adhesion = p.shearAdhesion if bonded else 0.0
                limit = adhesion + max(fn, 0.0) * p.tangensOfFrictionAngle
                rows.append((k, rock, side, arc, area.get((own, rock), 0.0), fn,
                             (fs[0], fs[1]), bonded, bool(fs.norm() >= 0.999 * limit), cp))
        return self._table(rows)

    def critical_timestep_s(self) -> float:
        """sqrt(m / sum k) of every movable body over its planned bonds (k = max(k_n, k_s)
        A), and over the stiffest frictional contact it can get later."""
        from yade import O
        k_area = max(self.parameters.normal_stiffness_N_per_m3,
                     self.parameters.shear_stiffness_N_per_m3)
        k_sum = {}
        for _, a, b, area in self.planned:
            for i in (a, b):
                k_sum[i] = k_sum.get(i, 0.0) + k_area * area
        for i, k in self.frictional_k_N_per_m.items():
            k_sum[i] = k_sum.get(i, 0.0) + k
        dt = math.inf
        for i, k in k_sum.items():
            st = O.bodies[i].state
            if st.blockedDOFs != "xyzXYZ" and k > 0:
                dt = min(dt, math.sqrt(st.mass / k))
        return dt


class ZoneCoupling(BondedCoupling):
    """(e): the bolt is the zone's particles; its bonds are CPM bonds (strengthened)."""

    def __init__(self, interface, slab_thickness_m, bolts, head_ids, inner_bonds, rock_ids):
        super().__init__(interface, slab_thickness_m, bolts, BoltMethod.STRENGTHENED_ZONE)
        self._heads = head_ids       # per bolt
        self.inner_bonds = inner_bonds  # per bolt: [(id1, id2)] zone bonds at bonding
        self.rock_ids = rock_ids

    def head_ids(self, bolt):
        return list(self._heads[self.bolts.index(bolt)])

    def broken_bolt_bonds(self, bolt) -> int:
        """Zone bonds removed by CPM or damaged to omega >= cracks.TENSILE_DAMAGE."""
        from yade import O
        from ..analysis.cracks import TENSILE_DAMAGE
        broken = 0
        for a, b in self.inner_bonds[self.bolts.index(bolt)]:
            try:
                i = O.interactions[a, b]
            except IndexError:
                i = None
            if i is None or not i.isReal or i.phys.omega >= TENSILE_DAMAGE:
                broken += 1
        return broken


class JcfpmCrackRecorder:
    """Cracks of a JCFpm rock, with the interface of analysis.cracks.CrackRecorder: a bond
    is a cohesive JCFpm contact between two of the bodies at creation; a bond that YADE
    removed counts as a tensile crack, one still in contact but no longer cohesive as a
    shear crack (JCFpm erases a bond broken in tension, keeps one broken in shear while
    the particles touch)."""

    def __init__(self, ids):
        from yade import O
        from yade import wrapper as w
        wanted = set(int(i) for i in ids)
        self._bonds = {}
        for i in O.interactions:
            if (i.isReal and isinstance(i.phys, w.JCFpmPhys) and i.phys.isCohesive
                    and not i.phys.isOnJoint and i.id1 in wanted and i.id2 in wanted):
                a, b = O.bodies[i.id1].state.pos, O.bodies[i.id2].state.pos
                self._bonds[(i.id1, i.id2)] = [0.5 * (a[0] + b[0]), 0.5 * (a[1] + b[1]), None]
        if not self._bonds:
            raise ValueError("JcfpmCrackRecorder: the bodies have no cohesive JCFpm bonds; "
                             "create it after the bonding step")

    @property
    def bond_count(self) -> int:
        return len(self._bonds)

    def snapshot(self):
        from yade import O
        for key, rec in self._bonds.items():
            if rec[2] is not None:
                continue
            try:
                i = O.interactions[key[0], key[1]]
            except IndexError:
                i = None
            if i is None or not i.isReal:
                rec[2] = "tensile"
            elif not i.phys.isCohesive:
                rec[2] = "shear"

    def cracks(self, since_baseline: bool = False) -> dict:
        recs = [rec for rec in self._bonds.values() if rec[2] is not None]
        return {"x_m": np.array([r[0] for r in recs]), "y_m": np.array([r[1] for r in recs]),
                "kind": np.array([r[2] for r in recs], dtype=object)}


# ---- the rock of (c) ---------------------------------------------------------------------
def jcfpm_rock_values(cpm, packing, strength_scale: float = 1.0) -> dict:
    """JCFpmMat values of the rock of (c), mapped contact by contact from CPM values:
    young such that the mean contact normal stiffness over the packing's bonded pairs is
    CPM's (CPM: E pi min(r)^2 / L; JCFpm: 2 E r1 r2 / (r1 + r2)); the same stiffness ratio
    (poisson), friction angle, and the strengths at CPM's crack onset on the same cross
    section pi min(r)^2 (tensile E eps_0, cohesion sigma_T), both times strength_scale (-).
    CPM's tension softening (relDuctility) has no JCFpm counterpart."""
    pairs = packing.neighbour_pairs()
    c, r = packing.centres_m, packing.radii_m
    r1, r2 = r[pairs[:, 0]], r[pairs[:, 1]]
    dist = np.hypot(*(c[pairs[:, 0]] - c[pairs[:, 1]]).T)
    cpm_shape = np.mean(math.pi * np.minimum(r1, r2) ** 2 / dist)
    jcfpm_shape = np.mean(2.0 * r1 * r2 / (r1 + r2))
    young = cpm.young_Pa * cpm_shape / jcfpm_shape
    return dict(young=float(young), poisson=cpm.ks_over_kn, density=cpm.density_kg_m3,
                frictionAngle=math.radians(cpm.friction_angle_deg),
                tensileStrength=strength_scale * cpm.young_Pa * cpm.eps_crack_onset,
                cohesion=strength_scale * cpm.sigma_t_Pa)


def _joint_values(interface) -> dict:
    if interface.dilation_slip_limit_m > 0:
        raise ValueError("YADE's smooth joint dilates without an end: interface "
                         f"dilation_slip_limit_m must be 0 m, got {interface.dilation_slip_limit_m}")
    c = interface.cohesion_Pa
    return dict(jointNormalStiffness=interface.normal_stiffness_N_per_m3,
                jointShearStiffness=interface.shear_stiffness_N_per_m3,
                jointFrictionAngle=math.atan(interface.friction_coefficient),
                jointCohesion=c, jointTensileStrength=BOND_TENSILE_OVER_COHESION * c,
                jointDilationAngle=math.radians(interface.dilation_angle_deg))


# ---- the zone of (e) --------------------------------------------------------------------
def zone_factors(body, cpm, material, half_width_m, slab_thickness_m, bolt_radius_m) -> dict:
    """(e): the zone bonds' factors from the bolt's share of the zone's section 2 w t:
    stiffness 1 + EA_bolt / (E 2 w t), tensile strength 1 + F_t / (sigma_t 2 w t), shear
    strength 1 + F_s / (c 2 w t), density rho + m_bolt per length / (2 w t). E, sigma_t, c
    are the rock's macroscopic values when the material states them (achieved), else its
    contact values (young, young eps_0, sigma_T). The bolt's values are the body's, for
    balls of the bolt's radius in the slab (body.derived)."""
    d = body.derived(bolt_radius_m, slab_thickness_m)
    achieved = getattr(material, "achieved", {}) or {}
    e = achieved.get("youngs_modulus", cpm.young_Pa)
    sigma_t = achieved.get("tensile_strength", cpm.young_Pa * cpm.eps_crack_onset)
    cohesion = achieved.get("cohesion", cpm.sigma_t_Pa)
    section = 2.0 * half_width_m * slab_thickness_m
    line_mass = d["ball_mass_kg"] / (2.0 * bolt_radius_m)
    return {"stiffness": 1.0 + d["axial_stiffness_EA_N"] / (e * section),
            "tensile": 1.0 + d["bond_tensile_force_N"] / (sigma_t * section),
            "shear": 1.0 + d["bond_shear_force_N"] / (cohesion * section),
            "density_kg_m3": cpm.density_kg_m3 + line_mass / section}


# ---- builders ---------------------------------------------------------------------------
def build_scene(method, *, packing, rock, bolts, bolt_diameter_m, body, interface,
                slab_thickness_m, corrections=Corrections(), damping=0.2,
                timestep_safety=0.5, after_newton=(), options=MethodOptions()):
    """Build a bolted scene by `method` on an empty scene (O.reset() done); returns
    (coupling, bolts, rock_ids).

    packing: the rock's ``specimen.Packing``; rock: CpmParams or a CalibratedMaterial;
    bolts: ((x0, y0), (x1, y1)) end points of each bolt (m, the second is the head);
    body, interface: as the PIM's; corrections: (a)'s switches ((b) turns them all off).
    coupling is the PimInterface for (a), (b), else the method's coupling (``_Coupling``).
    For (e), the bolts' ball_ids are the zone's particles (ordered along the axis) and
    rock_ids leaves them out.
    """
    method = BoltMethod.of(method)
    return _BUILDERS[method](method, packing=packing, rock=rock, bolts=bolts,
                             bolt_diameter_m=bolt_diameter_m, body=body, interface=interface,
                             t=slab_thickness_m, corrections=corrections, damping=damping,
                             safety=timestep_safety, after_newton=after_newton, options=options)


def _build_pim(method, *, packing, rock, bolts, bolt_diameter_m, body, interface, t,
               corrections, damping, safety, after_newton, options):
    """(a), (b): the sequence of the bolted block before methods existed, unchanged."""
    from yade import O
    from ..rock.bonding import add_bonded_rock, bond_and_set_timestep, bonding_radius_factor
    from .pim_engine import PimInterface, install_bolt
    rock_ids = add_bonded_rock(packing, rock)
    pim = PimInterface(interface, t,
                       corrections if method is BoltMethod.PIM else Corrections.none())
    O.engines = scene.planar_engines(interaction_radius_factor=bonding_radius_factor(packing),
                                     damping=damping, after_interactions=[pim.engine()],
                                     after_newton=list(after_newton))
    laid = [install_bolt(pim, start, end, bolt_diameter_m, body) for start, end in bolts]
    bond_and_set_timestep(pim, safety)
    return pim, laid, rock_ids


def _build_jcfpm(method, *, packing, rock, bolts, bolt_diameter_m, body, interface, t,
                 corrections, damping, safety, after_newton, options):
    """(c): the whole scene on JCFpm (module docstring: YADE refuses the mixed pair)."""
    from yade import O
    from yade import wrapper as w
    from ..rock.bonding import add_bonded_rock, bond_and_set_timestep, bonding_radius_factor
    if interface.cohesion_Pa > 0 and not interface.cohesion_breaks_on_slip:
        raise ValueError("method 'jcfpm_smooth_joint': JCFpm's joint cohesion is brittle (lost "
                         "at the first slip, or at an opening beyond its tensile strength); "
                         "set cohesion_breaks_on_slip=True or cohesion_Pa = 0")
    cpm = getattr(rock, "cpm", rock)
    joint = _joint_values(interface)
    rock_mat = w.JCFpmMat(type=1, label="rock_jcfpm", **joint,
                          **jcfpm_rock_values(cpm, packing, options.jcfpm_strength_scale))
    rock_ids = list(add_bonded_rock(packing, _Made(rock_mat)))
    O.engines = scene.planar_engines(interaction_radius_factor=bonding_radius_factor(packing),
                                     damping=damping, after_newton=list(after_newton))
    loop = next(e for e in O.engines if isinstance(e, w.InteractionLoop))
    # JCFpm for rock-rock and bolt-rock; CohFrict for the bolt's own chain (kept from laying).
    # CPM's Ip2 stays (no CpmMat body uses it): rock.bonding.bond() reads its threshold.
    loop.physDispatcher.functors = [
        w.Ip2_JCFpmMat_JCFpmMat_JCFpmPhys(cohesiveTresholdIteration=1, label="jcfpm_ip2"),
        w.Ip2_CohFrictMat_CohFrictMat_CohFrictPhys(label="bolt_ip2"),
        *[f for f in loop.physDispatcher.functors if isinstance(f, w.Ip2_CpmMat_CpmMat_CpmPhys)]]
    loop.lawDispatcher.functors = [
        w.Law2_ScGeom_JCFpmPhys_JointedCohesiveFrictionalPM(smoothJoint=True, label="jcfpm_law"),
        w.Law2_ScGeom6D_CohFrictPhys_CohesionMoment(useIncrementalForm=True,
                                                    always_use_moment_law=True)]
    xy = packing.centres_m
    radii = packing.radii_m
    d_mean = float(2.0 * radii.mean())
    laid, flagged = [], set()
    for start, end in bolts:
        bolt = lay_bolt_balls(start, end, bolt_diameter_m, body, t)
        a, b, _, n, _ = _axis(start, end)
        dist, _ = _segment_distance(xy, a, b)
        near = np.nonzero(dist < bolt.radius_m + radii + options.joint_reach_over_diameter
                          * d_mean)[0]
        for k in near:
            st = O.bodies[rock_ids[k]].state
            slot = st.joint + 1 if st.onJoint else 1
            if slot > 3:
                raise ValueError("a rock particle lies near more than three bolts; JCFpm holds "
                                 "three joint normals per particle")
            st.onJoint, st.joint = True, slot
            setattr(st, f"jointNormal{slot}", (float(n[0]), float(n[1]), 0.0))
            flagged.add(rock_ids[k])
        ball_mat = O.materials.append(w.JCFpmMat(
            type=2, label="bolt_jcfpm", young=O.bodies[bolt.ball_ids[0]].material.young,
            poisson=O.bodies[bolt.ball_ids[0]].material.poisson,
            density=O.bodies[bolt.ball_ids[0]].material.density,
            frictionAngle=math.atan(interface.friction_coefficient), **joint))
        for i in bolt.ball_ids:
            _make_jcfpm_ball(O.bodies[i], O.materials[ball_mat], n)
        laid.append(bolt)
    coupling = JcfpmCoupling(interface, t, laid)
    coupling._flagged = sorted(flagged)
    bond_and_set_timestep(coupling, safety)
    coupling.mark_installed()
    return coupling, laid, rock_ids


def _make_jcfpm_ball(b, material, n):
    """A laid bolt ball made JCFpm: material and state replaced (mass and position kept),
    joint normal -n (the rock's is +n: JCFpm pairs opposite normals), colliding with rock."""
    from yade import wrapper as w
    old = b.state
    st = w.JCFpmState()
    for attr in ("pos", "ori", "vel", "angVel", "mass", "inertia", "blockedDOFs", "isDamped"):
        setattr(st, attr, getattr(old, attr))
    st.onJoint, st.joint = True, 1
    st.jointNormal1 = (-float(n[0]), -float(n[1]), 0.0)
    b.state = st
    b.material = material
    b.groupMask = scene.ROCK_GROUP | scene.BOLT_GROUP


def _build_bonded_element(method, *, packing, rock, bolts, bolt_diameter_m, body, interface,
                          t, corrections, damping, safety, after_newton, options):
    """(d): the path's particles removed before bonding, bolt-rock bonds after it."""
    from yade import O
    from yade import wrapper as w
    from ..rock.bonding import add_bonded_rock, bond_and_set_timestep, bonding_radius_factor
    _require_no_dilation(method, interface)
    R = 0.5 * bolt_diameter_m
    c, r = packing.centres_m, packing.radii_m
    d_mean = float(2.0 * r.mean())
    gap = options.bond_gap_over_diameter * d_mean
    keep = np.ones(r.size, bool)
    near_bolt = np.zeros(r.size, bool)  # within the bond gap of the bolt's surface
    for start, end in bolts:
        a, b, *_ = _axis(start, end)
        dist, _ = _segment_distance(c, a, b)
        keep &= dist >= R + r              # overlapping the bolt: on its path
        near_bolt |= dist <= R + r + gap
    # Particles left with fewer than two rock bonds and no bond to the bolt would be held
    # by one bond: removed too (the packing's floater rule).
    while True:
        sub = _subset(packing, keep)
        coord = np.zeros(r.size, int)
        coord[np.nonzero(keep)[0]] = sub.coordination()
        loose = keep & (coord < 2) & ~near_bolt
        if not loose.any():
            break
        keep &= ~loose
    sub = _subset(packing, keep)
    rock_ids = list(add_bonded_rock(sub, rock))
    O.engines = scene.planar_engines(interaction_radius_factor=bonding_radius_factor(packing),
                                     damping=damping, after_newton=list(after_newton))
    tan_mu = interface.friction_coefficient
    # Bolt-rock pairs that touch later (after a bond broke, or new): YADE's plain frictional
    # contact, at the interface's friction. Not CPM's Ip2_FrictMat_CpmMat_FrictPhys: it is
    # ordered (FrictMat first), and a pair whose CPM body has the lower id stops the
    # InteractionLoop ("Assertion `!swap' failed", module docstring).
    _add_functors(phys=[w.Ip2_FrictMat_FrictMat_FrictPhys(
                      frictAngle=w.MatchMaker(algo="val", val=math.atan(tan_mu)))],
                  laws=[w.Law2_ScGeom_FrictPhys_CundallStrack()])
    laid = []
    for start, end in bolts:
        bolt = lay_bolt_balls(start, end, bolt_diameter_m, body, t)
        for i in bolt.ball_ids:
            O.bodies[i].groupMask = scene.ROCK_GROUP | scene.BOLT_GROUP
        laid.append(bolt)
    coupling = BondedCoupling(interface, t, laid, method)
    rock_xy = sub.centres_m
    rock_r = sub.radii_m
    e_rock = getattr(rock, "cpm", rock).young_Pa
    for k, bolt in enumerate(laid):
        e_bolt = O.bodies[bolt.ball_ids[0]].material.young
        for ball in bolt.ball_ids:
            p = O.bodies[ball].state.pos
            surface_gap = np.hypot(rock_xy[:, 0] - p[0], rock_xy[:, 1] - p[1]) - rock_r - R
            for j in np.nonzero(surface_gap <= gap)[0]:
                coupling.plan(k, ball, rock_ids[j], _bond_area(R, rock_r[j], t))
            # later frictional contacts (FrictPhys: 2 E1 R1 E2 R2 / (E1 R1 + E2 R2))
            for j in np.nonzero(surface_gap <= 2.0 * d_mean)[0]:
                kf = 2 * e_bolt * R * e_rock * rock_r[j] / (e_bolt * R + e_rock * rock_r[j])
                rid = rock_ids[j]
                coupling.frictional_k_N_per_m[rid] = max(
                    coupling.frictional_k_N_per_m.get(rid, 0.0), 2.0 * kf)
                coupling.frictional_k_N_per_m[ball] = (
                    coupling.frictional_k_N_per_m.get(ball, 0.0) + kf)
    coupling.removed_particles = int((~keep).sum())
    bond_and_set_timestep(coupling, safety)
    coupling.install()
    return coupling, laid, rock_ids


def _build_strengthened_zone(method, *, packing, rock, bolts, bolt_diameter_m, body, interface,
                             t, corrections, damping, safety, after_newton, options):
    """(e): the zone's material before bonding, its edge bonds replaced after it."""
    from yade import O
    from yade import wrapper as w
    from ..rock.bonding import add_bonded_rock, bond_and_set_timestep, bonding_radius_factor
    _require_no_dilation(method, interface)
    cpm = getattr(rock, "cpm", rock)
    R = 0.5 * bolt_diameter_m
    c, r = packing.centres_m, packing.radii_m
    d_mean = float(2.0 * r.mean())
    pairs = packing.neighbour_pairs()  # the pairs the bonding step bonds (same criterion)
    if options.zone_half_width_m:
        w_half = options.zone_half_width_m
        which, along = _zone_members(c, bolts, w_half)
    else:
        # The narrowest zone from max(R, mean rock radius) up, in steps of a tenth of the
        # mean diameter, whose particles form one bonded chain along each bolt.
        w_half = max(R, 0.5 * d_mean)
        while True:
            which, along = _zone_members(c, bolts, w_half)
            if _zone_is_chain(which, along, pairs, len(bolts), d_mean):
                break
            w_half += 0.1 * d_mean
            if w_half > 3.0 * d_mean:
                raise ValueError("no strengthened zone up to 3 mean diameters wide forms one "
                                 "bonded chain along the bolt: does the bolt lie in the rock?")
    f = zone_factors(body, cpm, rock, w_half, t, R)
    fk = options.zone_stiffness_factor or f["stiffness"]
    ft = options.zone_strength_factor or f["tensile"]
    fc = options.zone_strength_factor or f["shear"]
    zone_mat = w.CpmMat(young=cpm.young_Pa * fk, poisson=cpm.ks_over_kn,
                        frictionAngle=math.radians(cpm.friction_angle_deg),
                        sigmaT=cpm.sigma_t_Pa * fc,
                        epsCrackOnset=cpm.eps_crack_onset * ft / fk,
                        relDuctility=cpm.rel_ductility, density=f["density_kg_m3"],
                        label="bolt_zone")
    rest = which < 0
    rock_ids = list(add_bonded_rock(_subset(packing, rest), rock))
    zone_index = np.nonzero(~rest)[0]
    zone_ids = list(add_bonded_rock(_subset(packing, ~rest), _Made(zone_mat),
                                    color=(0.8, 0.1, 0.1)))
    body_of = dict(zip(zone_index.tolist(), zone_ids))
    O.engines = scene.planar_engines(interaction_radius_factor=bonding_radius_factor(packing),
                                     damping=damping, after_newton=list(after_newton))
    # A contact made later between a zone particle and the rock is as stiff as the rock's
    # (not CPM's average of the two moduli), so the rock's P-wave step covers it.
    for e in O.engines:
        if isinstance(e, w.InteractionLoop):
            for ip2 in e.physDispatcher.functors:
                if isinstance(ip2, w.Ip2_CpmMat_CpmMat_CpmPhys):
                    ip2.E = w.MatchMaker(algo="min")
    laid, heads = [], []
    for k, (start, end) in enumerate(bolts):
        members = [body_of[i] for i in zone_index[np.argsort(along[zone_index])]
                   if which[i] == k]
        s_sorted = np.sort(along[zone_index][which[zone_index] == k])
        heads.append([m for m, s in zip(members, s_sorted) if s >= s_sorted[-1] - d_mean])
        laid.append(Bolt(members, w_half, tuple(start[:2]), tuple(end[:2]), body))
    # The edge bonds, from the packing's bonding neighbourhood (the bonds the bonding step
    # makes): zone particle to rock particle.
    all_ids = np.full(r.size, -1)
    all_ids[np.nonzero(rest)[0]] = rock_ids
    all_ids[zone_index] = zone_ids
    coupling = ZoneCoupling(interface, t, laid, heads, [[] for _ in bolts], rock_ids)
    for i, j in pairs:
        zi, zj = which[i] >= 0, which[j] >= 0
        if zi and zj and which[i] == which[j]:
            coupling.inner_bonds[which[i]].append((int(all_ids[i]), int(all_ids[j])))
        elif zi != zj:
            z, o = (i, j) if zi else (j, i)
            coupling.plan(int(which[z]), all_ids[z], all_ids[o], _bond_area(r[z], r[o], t))
    coupling.factors = {"stiffness": fk, "tensile": ft, "shear": fc,
                        "density_kg_m3": f["density_kg_m3"], "half_width_m": w_half}
    bond_and_set_timestep(coupling, safety)
    # Keep only the pairs the bonding step bonded (CPM cohesive), then replace the edge ones.
    coupling.inner_bonds = [[p for p in bonds if _is_cpm_bond(*p)] for bonds in
                            coupling.inner_bonds]
    coupling.planned = [p for p in coupling.planned if _is_cpm_bond(p[1], p[2])]
    _require_connected(coupling)
    coupling.install()
    return coupling, laid, rock_ids


def _zone_members(c, bolts, w_half):
    """Per particle: the bolt whose zone holds it (-1: none) and its distance along it."""
    which = np.full(len(c), -1)
    along = np.zeros(len(c))
    for k, (start, end) in enumerate(bolts):
        a, b, _, _, length = _axis(start, end)
        dist, s = _segment_distance(c, a, b)
        inside = (dist < w_half) & (s >= 0) & (s <= length)
        if np.any(inside & (which >= 0)):
            raise ValueError("the zones of two bolts overlap (method 'strengthened_zone')")
        which[inside] = k
        along[inside] = s[inside]
    if np.any([np.sum(which == k) < 2 for k in range(len(bolts))]):
        raise ValueError(f"a strengthened zone of half-width {w_half:g} m holds fewer than two "
                         "particles: the bolt misses the rock, or widen zone_half_width_m")
    return which, along


def _zone_is_chain(which, along, pairs, bolt_count, d_mean) -> bool:
    """Whether each zone's particles, linked by the packing's bonding pairs, connect the
    head (within d_mean of the zone's far end) with the particle nearest the deep end."""
    for k in range(bolt_count):
        members = np.nonzero(which == k)[0]
        inner = pairs[(which[pairs[:, 0]] == k) & (which[pairs[:, 1]] == k)]
        links = {}
        for a, b in inner:
            links.setdefault(int(a), []).append(int(b))
            links.setdefault(int(b), []).append(int(a))
        far = along[members].max()
        seen = {int(i) for i in members if along[i] >= far - d_mean}
        todo = list(seen)
        while todo:
            for nxt in links.get(todo.pop(), ()):
                if nxt not in seen:
                    seen.add(nxt)
                    todo.append(nxt)
        if int(members[np.argmin(along[members])]) not in seen:
            return False
    return True


def _is_cpm_bond(a, b) -> bool:
    from yade import O
    from yade import wrapper as w
    try:
        i = O.interactions[int(a), int(b)]
    except IndexError:
        return False
    return bool(i is not None and i.isReal and isinstance(i.phys, w.CpmPhys)
                and i.phys.isCohesive)


def _require_connected(coupling):
    """Every zone must be one bonded chain from its head to its deep end (else it is no
    bolt): raise ValueError naming the remedy."""
    for k, bolt in enumerate(coupling.bolts):
        links = {}
        for a, b in coupling.inner_bonds[k]:
            links.setdefault(a, []).append(b)
            links.setdefault(b, []).append(a)
        seen = set(coupling.head_ids(bolt))
        todo = list(seen)
        while todo:
            for nxt in links.get(todo.pop(), ()):
                if nxt not in seen:
                    seen.add(nxt)
                    todo.append(nxt)
        if bolt.ball_ids[0] not in seen:
            raise ValueError(f"the strengthened zone of bolt {k} is not one bonded chain from "
                             f"its head to its deep end ({len(seen)} of {len(bolt.ball_ids)} "
                             "particles reached): widen zone_half_width_m")


_BUILDERS = {BoltMethod.PIM: _build_pim, BoltMethod.PIM_PLAIN: _build_pim,
             BoltMethod.JCFPM_SMOOTH_JOINT: _build_jcfpm,
             BoltMethod.BONDED_ELEMENT: _build_bonded_element,
             BoltMethod.STRENGTHENED_ZONE: _build_strengthened_zone}


# ---- what a lab test reads, for any method -----------------------------------------------
def head_ids(coupling, bolt) -> list:
    """The bodies a pull drives: the bolt's last ball, or (e) the zone's head particles."""
    return [bolt.ball_ids[-1]] if not isinstance(coupling, _Coupling) else coupling.head_ids(bolt)


def broken_bolt_bonds(coupling, bolt) -> int:
    if not isinstance(coupling, _Coupling):
        return sum(1 for *_, intact in bolt_bond_states(bolt) if not intact)
    return coupling.broken_bolt_bonds(bolt)


def crack_recorder(coupling, rock_ids):
    if not isinstance(coupling, _Coupling):
        from ..analysis.cracks import CrackRecorder
        return CrackRecorder(rock_ids)
    return coupling.crack_recorder(rock_ids)


def describe(method) -> str:
    """The method's entry of the registry, as text."""
    m = BoltMethod.of(method)
    i = m.info
    free = "; ".join(f"{test}: {', '.join(names)}" for test, names in i.free_parameters.items())
    return (f"({i.letter}) {m.value}: {i.title}\n  models: {i.models}\n  ignores: {i.ignores}"
            f"\n  rock: {i.rock_law}\n  fitted: {free}\n  they set: {i.parameter_meaning}")
