"""Benchmark: what the PIM coupling costs per time step on a tunnel-sized 2D slab.

Scene: about 11,000 bonded particles (mean diameter 1.94 m, i.e. mean radius ~1 m: see
the brief's note on the paper's sizes) filling 200 m x 192 m, a 20 m tunnel excavated at
86 m overburden (particles inside erased before bonding), generic bonded rock.
The slab settles under gravity (bottom row held, sides on rollers), so every contact law,
the interface's included, works on real loads; every variant runs with the same time step
(the bolted scene's stable one), timed over the same number of steps after a warm-up, on
one thread:
  no_bolts       the rock alone;
  pim            13 radial bolts, 8 m, balls of 0.3 m, crown and sidewalls, coupled by
                 the PIM engine (python_share: share of the step spent in the engine's
                 Python gathering, scattering and candidate search; law_share: in the C++
                 law call);
  jcfpm_smooth   the same bolts as YADE interactions: every material JCFpm, bolt-rock
                 pairs on-joint with smoothJoint=True (the built-in smooth joint).
Writes results/bench/coupling.csv.
"""
import math
import os
import sys
import time

sys.path.insert(0, os.getcwd())  # yade -x: the package is found from the repository root

import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402

from yade_scripts.common import scene  # noqa: E402
from yade_scripts.bolts.body import BoltBodyParameters, ball_centres  # noqa: E402
from yade_scripts.bolts.bolted_block import GENERIC_ROCK  # noqa: E402
from yade_scripts.common.conventions import PLANAR_BLOCKED_DOFS, slab_thickness_m  # noqa: E402
from yade_scripts.common.guards import stable_timestep_s  # noqa: E402
from yade_scripts.bolts.interface import InterfaceParameters  # noqa: E402
from yade_scripts.bolts.pim_engine import PimInterface, install_bolt  # noqa: E402
from yade_scripts.common.atomic_write import write_json, write_text  # noqa: E402
from yade_scripts.common.provenance import REPO, provenance  # noqa: E402
from yade_scripts.rock.bonding import add_bonded_rock, bond_and_set_timestep, bonding_radius_factor  # noqa: E402,E501
from yade_scripts.rock.specimen import SpecimenSpec, generate_packing  # noqa: E402

WIDTH, DEPTH, MEAN_D = 200.0, 192.0, 1.94
TUNNEL_RADIUS, OVERBURDEN = 10.0, 86.0
CENTRE = (WIDTH / 2, DEPTH - OVERBURDEN - TUNNEL_RADIUS)
BOLTS, BOLT_LENGTH, BOLT_D = 13, 8.0, 0.3
WARMUP, STEPS = 200, 1000
OUT = REPO / "results" / "bench"


def packing():
    return generate_packing(SpecimenSpec(width_m=WIDTH, height_m=DEPTH, mean_diameter_m=MEAN_D,
                                         size_ratio=1.5, seed=1))


def outside_tunnel(pk):
    keep = np.hypot(*(pk.centres_m - np.array(CENTRE)).T) > TUNNEL_RADIUS + pk.radii_m
    return keep


def bolt_axes():
    """13 radial bolts from the wall, over the crown and the sidewalls (not the invert)."""
    angles = np.radians(np.linspace(-10.0, 190.0, BOLTS))
    for a in angles:
        u = np.array([math.cos(a), math.sin(a)])
        start = np.array(CENTRE) + (TUNNEL_RADIUS + 0.05) * u
        yield tuple(start), tuple(start + BOLT_LENGTH * u)


class Subset:
    """The packing without the tunnel's particles (same interface as specimen.Packing)."""
    def __init__(self, pk, keep):
        self.centres_m, self.radii_m, self.spec = pk.centres_m[keep], pk.radii_m[keep], pk.spec


def hold_boundaries(rock_ids):
    """Bottom row fixed, lateral sides on rollers; gravity does the rest."""
    from yade import O
    for i in rock_ids:
        st = O.bodies[i].state
        x, y = st.pos[0], st.pos[1]
        if y < MEAN_D:
            st.blockedDOFs = "xyzXYZ"
        elif x < MEAN_D or x > WIDTH - MEAN_D:
            st.blockedDOFs = "x" + PLANAR_BLOCKED_DOFS


GRAVITY = (0.0, -9.81, 0.0)


def build_cpm(with_bolts: bool):
    from yade import O
    O.reset()
    pk = packing()
    sub = Subset(pk, outside_tunnel(pk))
    hold_boundaries(add_bonded_rock(sub, GENERIC_ROCK))
    t = slab_thickness_m(MEAN_D)
    pim = PimInterface(InterfaceParameters.paper_tunnel(), t) if with_bolts else None
    O.engines = scene.planar_engines(interaction_radius_factor=bonding_radius_factor(pk),
                                     after_interactions=[pim.engine()] if pim else [],
                                     gravity=GRAVITY)
    if pim:
        for start, end in bolt_axes():
            install_bolt(pim, start, end, BOLT_D, BoltBodyParameters.paper_tunnel())
    bond_and_set_timestep(pim)
    return pim, len(sub.radii_m)


def build_jcfpm():
    """All-JCFpm peer: bonded rock, bonded bolt balls, bolt-rock pairs on-joint."""
    from yade import O, utils
    from yade import wrapper as w
    O.reset()
    pk = packing()
    sub = Subset(pk, outside_tunnel(pk))
    t = slab_thickness_m(MEAN_D)
    itf = InterfaceParameters.paper_tunnel()
    rock = O.materials.append(w.JCFpmMat(
        young=GENERIC_ROCK.young_Pa, poisson=GENERIC_ROCK.ks_over_kn, density=2600.0,
        frictionAngle=math.radians(30), tensileStrength=2e6, cohesion=2e6,
        jointNormalStiffness=itf.normal_stiffness_N_per_m3,
        jointShearStiffness=itf.shear_stiffness_N_per_m3,
        jointFrictionAngle=math.atan(itf.friction_coefficient), jointCohesion=0.0,
        jointTensileStrength=0.0))
    body = BoltBodyParameters.paper_tunnel()
    r = 0.5 * BOLT_D
    kn = body.contact_normal_stiffness_N_per_m(r, t)
    steel = O.materials.append(w.JCFpmMat(
        young=kn / r, poisson=body.contact_shear_stiffness_N_per_m(r, t) / kn,
        density=body.density_kg_per_m3, frictionAngle=math.radians(30),
        tensileStrength=body.bond_normal_strength_Pa, cohesion=body.bond_shear_strength_Pa,
        jointNormalStiffness=itf.normal_stiffness_N_per_m3,
        jointShearStiffness=itf.shear_stiffness_N_per_m3,
        jointFrictionAngle=math.atan(itf.friction_coefficient), jointCohesion=0.0,
        jointTensileStrength=0.0))
    rock_ids = []  # JCFpmMat gives its bodies JCFpmState (newAssocState)
    for (x, y), rr in zip(sub.centres_m, sub.radii_m):
        b = utils.sphere((float(x), float(y), 0.0), float(rr), material=rock)
        b.state.blockedDOFs = PLANAR_BLOCKED_DOFS
        rock_ids.append(O.bodies.append(b))
    hold_boundaries(rock_ids)
    centres = sub.centres_m
    for start, end in bolt_axes():
        a, e = np.array(start), np.array(end)
        length = np.linalg.norm(e - a)
        u = (e - a) / length
        n = np.array([-u[1], u[0]])
        for c in ball_centres(a, e, BOLT_D):
            b = utils.sphere((c[0], c[1], 0.0), r, material=steel)
            b.state.blockedDOFs = PLANAR_BLOCKED_DOFS
            # A ball carries one joint normal: pairs with the rock on the +n face are
            # smooth-joint contacts, those on the other face plain JCFpm contacts.
            b.state.onJoint, b.state.joint = True, 1
            b.state.jointNormal1 = (-n[0], -n[1], 0.0)
            O.bodies.append(b)
        rel = centres - a
        along = rel @ u
        lateral = rel @ n
        near = np.nonzero((along > -2) & (along < length + 2) & (np.abs(lateral) < 3.0))[0]
        for i in near:
            st = O.bodies[rock_ids[i]].state
            st.onJoint, st.joint = True, 1
            s = 1.0 if lateral[i] >= 0 else -1.0
            st.jointNormal1 = (s * n[0], s * n[1], 0.0)
    f = bonding_radius_factor(pk)
    O.engines = [
        w.ForceResetter(),
        w.InsertionSortCollider([w.Bo1_Sphere_Aabb(aabbEnlargeFactor=f)]),
        w.InteractionLoop([w.Ig2_Sphere_Sphere_ScGeom(interactionDetectionFactor=f)],
                          [w.Ip2_JCFpmMat_JCFpmMat_JCFpmPhys(cohesiveTresholdIteration=1)],
                          [w.Law2_ScGeom_JCFpmPhys_JointedCohesiveFrictionalPM(smoothJoint=True)]),
        w.NewtonIntegrator(damping=0.2, gravity=GRAVITY)]
    O.dt = 1e-12
    O.step()
    scene.reset_detection_radius()
    return None, len(rock_ids)


def time_steps(pim, dt):
    from yade import O
    O.dt = dt
    O.run(WARMUP, True)
    if pim:
        pim.seconds_in_engine, pim.seconds_in_law, pim.steps = 0.0, 0.0, 0
    started = time.perf_counter()
    O.run(STEPS, True)
    elapsed = time.perf_counter() - started
    if not pim:
        return elapsed / STEPS, float("nan"), float("nan")
    return (elapsed / STEPS, (pim.seconds_in_engine - pim.seconds_in_law) / elapsed,
            pim.seconds_in_law / elapsed)


def main():
    from yade import O, utils
    started = time.time()
    rows = []
    dt = None
    for variant, build in (("pim", lambda: build_cpm(True)), ("no_bolts", lambda: build_cpm(False)),
                           ("jcfpm_smooth", build_jcfpm)):
        pim, particles = build()
        if dt is None:  # the bolted scene's stable step, for every variant
            dt = stable_timestep_s(pim, 0.5)
        per_step, share, law_share = time_steps(pim, dt)
        rows.append({"variant": variant, "particles": particles,
                     "bolts": 0 if variant == "no_bolts" else BOLTS, "steps": STEPS,
                     "seconds_per_step": per_step, "python_share": share,
                     "law_share": law_share,
                     "interactions": len(O.interactions),
                     "interface_contacts": len(pim.contacts()["rock_id"]) if pim else 0,
                     "kinetic_energy_J": float(utils.kineticEnergy())})
        print(rows[-1], flush=True)
    table = pd.DataFrame(rows).sort_values("variant", key=lambda v: v.map(
        {"no_bolts": 0, "pim": 1, "jcfpm_smooth": 2}))
    base = table.set_index("variant").seconds_per_step
    table["over_no_bolts"] = table.seconds_per_step / base["no_bolts"]
    table["over_jcfpm_smooth"] = table.seconds_per_step / base["jcfpm_smooth"]
    write_text(OUT / "coupling.csv", table.to_csv(index=False, float_format="%.5g"))
    write_json(OUT / "coupling_provenance.json",
                      provenance({"warmup": WARMUP, "steps": STEPS, "threads": O.numThreads,
                                  "dt_s": dt, "gravity": GRAVITY},
                                 seed=1, wall_time_s=time.time() - started))
    print(table.to_string(index=False))


if __name__ == "__main__":
    main()
