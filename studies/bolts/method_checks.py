"""What YADE allows and refuses for the five bolt methods (yade_scripts/bolts/methods.py),
what the JCFpm rock of method (c) is, and where each method's back analysis starts.

1. YADE checks. Each is a small scene run in its own YADE process, TRIALS times (several
   abort the process, which is the finding), with the outcome expected by methods.py's
   docstring:
     mixed_dispatch       a CpmMat and a JCFpmMat sphere touch, both laws in the loop
                          -> abort, "Undefined or ambiguous IPhys dispatch"
     hybrid_jcfpm_on_cpm  a JCFpmPhys set by hand on a CPM rock / JCFpm ball pair, pulled
                          apart until the bond breaks -> segmentation fault (139)
     python_phys_erased   CohFrictPhys made in Python on 50 pairs, the bonds broken and the
                          interactions erased inside O.run -> abort, "GIL is released",
                          in some runs, not all (a race of YADE's loop thread)
     frictmat_cpmmat_swap Ip2_FrictMat_CpmMat_FrictPhys on a pair whose CPM body has the
                          lower id -> abort, "Assertion `!swap' failed"
     made_bond_runs       the same with methods._make_bond (the phys made by YADE's CohFrict
                          Ip2) -> runs (0) every time
2. The JCFpm rock of (c) against the calibrated CPM concrete (concrete_pullout) it is mapped
   from: uniaxial compression of one specimen 20 mean diameters wide (seed 1), the same
   packing and loading for both (rock/labtests): UCS, E50, Poisson's ratio; then the
   JCFpm rock again with its strengths scaled by the UCS ratio (one secant step: JCFpm's
   UCS is near proportional to its contact strengths), the value for
   MethodOptions.jcfpm_strength_scale.
3. Each method's installed interface at the pull-out's base resolution (the stored
   concrete's particle size, the study's settings, built, not run): bonded contacts, their
   area over the embedded interface's 2 L t. The back analysis's starting values of the
   per-area parameters (c, k_s) for a method are the PIM's over this ratio (the same
   force per contact from the same per-area value needs 1/ratio of it).

Run: yade-double -n -j1 -x studies/bolts/method_checks.py   (about 4 min, one core)
Writes results/methods/method_checks.json (with provenance) and method_checks.csv.
"""
import os
import subprocess
import sys
import tempfile
import textwrap
import time

sys.path.insert(0, os.getcwd())


from yade_scripts.common.atomic_write import write_json, write_text  # noqa: E402
from yade_scripts.common.provenance import REPO, provenance  # noqa: E402

OUT = REPO / "results" / "methods"

_HEAD = """
import math, sys
sys.path.insert(0, {repo!r})
from yade import O, utils, wrapper as w
O.reset()
cpm = O.materials.append(w.CpmMat(young=1e9, poisson=0.3, density=2600, frictionAngle=0.5,
                                  sigmaT=1e6, epsCrackOnset=1e-4, relDuctility=10))
"""

CHECKS = {
    "mixed_dispatch": ("abort: Undefined or ambiguous IPhys dispatch", """
jm = O.materials.append(w.JCFpmMat(young=1e9, poisson=0.3, density=2600, frictionAngle=0.5))
O.bodies.append(utils.sphere((0, 0, 0), 1.0, material=cpm))
O.bodies.append(utils.sphere((1.99, 0, 0), 1.0, material=jm))
O.engines = [w.ForceResetter(), w.InsertionSortCollider([w.Bo1_Sphere_Aabb()]),
    w.InteractionLoop([w.Ig2_Sphere_Sphere_ScGeom()],
        [w.Ip2_CpmMat_CpmMat_CpmPhys(), w.Ip2_JCFpmMat_JCFpmMat_JCFpmPhys()],
        [w.Law2_ScGeom_CpmPhys_Cpm(),
         w.Law2_ScGeom_JCFpmPhys_JointedCohesiveFrictionalPM(smoothJoint=True)]),
    w.NewtonIntegrator()]
O.dt = 1e-6
O.run(5, True)
"""),
    "hybrid_jcfpm_on_cpm": ("segmentation fault (139)", """
jm = O.materials.append(w.JCFpmMat(young=1e9, poisson=0.3, density=2600, frictionAngle=0.5,
                                   type=2))
a = O.bodies.append(utils.sphere((0, 0, 0), 1.0, material=cpm))
b = O.bodies.append(utils.sphere((1.99, 0, 0), 1.0, material=jm))
O.engines = [w.ForceResetter(), w.InsertionSortCollider([w.Bo1_Sphere_Aabb()]),
    w.InteractionLoop([w.Ig2_Sphere_Sphere_ScGeom()],
        [w.Ip2_CpmMat_CpmMat_CpmPhys(), w.Ip2_JCFpmMat_JCFpmMat_JCFpmPhys(),
         w.Ip2_FrictMat_FrictMat_FrictPhys()],
        [w.Law2_ScGeom_CpmPhys_Cpm(),
         w.Law2_ScGeom_JCFpmPhys_JointedCohesiveFrictionalPM(smoothJoint=True),
         w.Law2_ScGeom_FrictPhys_CundallStrack()]),
    w.NewtonIntegrator(damping=0.0)]
O.dt = 1e-5
i = utils.createInteraction(a, b)
i.phys = w.JCFpmPhys(kn=1e8, ks=1e7, isCohesive=True, FnMax=10.0, FsMax=10.0,
                     crossSection=math.pi, tanFrictionAngle=0.5)
O.bodies[a].state.blockedDOFs = 'xyzXYZ'
O.bodies[b].state.blockedDOFs = 'xyzXYZ'
O.bodies[b].state.vel = (1.0, 0, 0)
for k in range(5):
    O.step()
"""),
    "python_phys_erased": ("abort: GIL is released (not every time: 50 bonds per run)", """
cf = O.materials.append(w.CohFrictMat(young=1e9, poisson=0.3, density=2600, frictionAngle=0.5))
pairs = [(O.bodies.append(utils.sphere((0, 3.0 * k, 0), 1.0, material=cpm)),
          O.bodies.append(utils.sphere((2.0, 3.0 * k, 0), 1.0, material=cf))) for k in range(50)]
O.engines = [w.ForceResetter(), w.InsertionSortCollider([w.Bo1_Sphere_Aabb()]),
    w.InteractionLoop([w.Ig2_Sphere_Sphere_ScGeom6D()],
        [w.Ip2_CpmMat_CpmMat_CpmPhys(), w.Ip2_CohFrictMat_CohFrictMat_CohFrictPhys(),
         w.Ip2_FrictMat_FrictMat_FrictPhys()],
        [w.Law2_ScGeom_CpmPhys_Cpm(), w.Law2_ScGeom6D_CohFrictPhys_CohesionMoment(),
         w.Law2_ScGeom_FrictPhys_CundallStrack()]),
    w.NewtonIntegrator(damping=0.0)]
O.dt = 1e-5
for k, (a, b) in enumerate(pairs):
    i = utils.createInteraction(a, b)
    i.phys = w.CohFrictPhys(kn=1e8, ks=1e7, normalAdhesion=1.0 + k, shearAdhesion=1.0,
                            fragile=True, cohesionBroken=False, unpMax=-1.0,
                            unp=i.geom.penetrationDepth)
    O.bodies[a].state.blockedDOFs = 'xyzXYZ'
    O.bodies[b].state.blockedDOFs = 'xyzXYZ'
    O.bodies[b].state.vel = (1.0, 0, 0)
O.run(200, True)
print("erased inside O.run:", 50 - O.interactions.countReal(), "of 50; process alive")
"""),
    "frictmat_cpmmat_swap": ("abort: Assertion `!swap' failed", """
cf = O.materials.append(w.CohFrictMat(young=1e9, poisson=0.3, density=2600, frictionAngle=0.5))
O.bodies.append(utils.sphere((0, 0, 0), 1.0, material=cpm))       # CPM body: id 0
O.bodies.append(utils.sphere((1.99, 0, 0), 1.0, material=cf))
O.engines = [w.ForceResetter(), w.InsertionSortCollider([w.Bo1_Sphere_Aabb()]),
    w.InteractionLoop([w.Ig2_Sphere_Sphere_ScGeom6D()],
        [w.Ip2_CpmMat_CpmMat_CpmPhys(), w.Ip2_FrictMat_CpmMat_FrictPhys()],
        [w.Law2_ScGeom_CpmPhys_Cpm(), w.Law2_ScGeom_FrictPhys_CundallStrack()]),
    w.NewtonIntegrator()]
O.dt = 1e-6
O.run(5, True)
"""),
    "made_bond_runs": ("runs (0), every time", """
from yade_scripts.bolts.methods import _make_bond
cf = O.materials.append(w.CohFrictMat(young=1e9, poisson=0.3, density=2600, frictionAngle=0.5))
pairs = [(O.bodies.append(utils.sphere((0, 3.0 * k, 0), 1.0, material=cpm)),
          O.bodies.append(utils.sphere((2.0, 3.0 * k, 0), 1.0, material=cf))) for k in range(50)]
O.engines = [w.ForceResetter(), w.InsertionSortCollider([w.Bo1_Sphere_Aabb()]),
    w.InteractionLoop([w.Ig2_Sphere_Sphere_ScGeom6D()],
        [w.Ip2_CpmMat_CpmMat_CpmPhys(), w.Ip2_CohFrictMat_CohFrictMat_CohFrictPhys(),
         w.Ip2_FrictMat_FrictMat_FrictPhys()],
        [w.Law2_ScGeom_CpmPhys_Cpm(), w.Law2_ScGeom6D_CohFrictPhys_CohesionMoment(),
         w.Law2_ScGeom_FrictPhys_CundallStrack()]),
    w.NewtonIntegrator(damping=0.0)]
O.dt = 1e-5
for k, (a, b) in enumerate(pairs):
    _make_bond(a, b, 1e8, 1e7, 1.0 + k, 0.5, True)
    O.bodies[a].state.blockedDOFs = 'xyzXYZ'
    O.bodies[b].state.blockedDOFs = 'xyzXYZ'
    O.bodies[b].state.vel = (1.0, 0, 0)
O.run(200, True)
assert O.interactions.countReal() == 0, "the broken bonds should be erased"
print("erased inside O.run: 50 of 50; process alive")
"""),
}


TRIALS = 5
"""Runs of each check: an abort through a Python-made phys does not happen every time."""


def run_check(name):
    """The check's outcome over TRIALS runs: return codes, and the first message."""
    runs = [_run_once(name) for _ in range(TRIALS)]
    return {"check": name, "expected": CHECKS[name][0],
            "return_codes": [r[0] for r in runs],
            "message": next((r[1] for r in runs if r[0] != 0 and r[1]),
                            next((r[1] for r in runs if r[1]), ""))}


def _run_once(name):
    expected, body = CHECKS[name]
    with tempfile.NamedTemporaryFile("w", suffix=".py", delete=False) as f:
        f.write(_HEAD.format(repo=str(REPO)) + textwrap.dedent(body))
        path = f.name
    try:
        p = subprocess.run(["yade-double", "-n", "-j1", "-x", path], capture_output=True,
                           text=True, timeout=300, cwd=str(REPO),
                           env={**os.environ, "OMP_NUM_THREADS": "1"})
    finally:
        os.unlink(path)
    rc = p.returncode if p.returncode >= 0 else 128 - p.returncode
    lines = [ln for ln in (p.stderr + p.stdout).splitlines()
             if any(k in ln for k in ("dispatch", "GIL", "Assertion", "erased", "Error"))]
    return rc, lines[0].strip() if lines else ""


def jcfpm_rock_against_cpm():
    """UCS, E50, nu of the CPM concrete and of its JCFpm mapping, one specimen."""
    from yade import wrapper as w
    from yade_scripts.common import scene
    from yade_scripts.bolts.methods import _Made, jcfpm_rock_values
    from yade_scripts.rock import labtests
    from yade_scripts.rock.materials import load_material
    from yade_scripts.rock.specimen import generate_packing
    material = load_material("concrete_pullout")
    packing = generate_packing(labtests.lab_specimen(material.mean_diameter_m,
                                                     material.size_ratio, width_particles=20))
    peak = material.provenance["parameters"]["ucs_test_for_regression"]["strain_at_peak"]
    loading = labtests.quasi_static_loading(peak)
    out = {}
    cpm_result = labtests.run_test(packing, material.cpm, loading)
    planar = scene.planar_engines

    def jcfpm_engines(**kw):  # the same engine list, JCFpm's functors (methods._build_jcfpm)
        engines = planar(**kw)
        loop = next(e for e in engines if isinstance(e, w.InteractionLoop))
        # CPM's Ip2 kept, unused: rock.bonding.bond() reads its threshold.
        loop.physDispatcher.functors = [w.Ip2_JCFpmMat_JCFpmMat_JCFpmPhys(
            cohesiveTresholdIteration=1)] + [f for f in loop.physDispatcher.functors
                                            if isinstance(f, w.Ip2_CpmMat_CpmMat_CpmPhys)]
        loop.lawDispatcher.functors = [
            w.Law2_ScGeom_JCFpmPhys_JointedCohesiveFrictionalPM(smoothJoint=True)]
        return engines
    def jcfpm_test(scale):
        jcfpm = _Made(w.JCFpmMat(type=1, **jcfpm_rock_values(material.cpm, packing, scale)))
        scene.planar_engines = jcfpm_engines
        try:
            return labtests.run_test(packing, jcfpm, loading)
        finally:
            scene.planar_engines = planar
    jcfpm_result = jcfpm_test(1.0)
    scale = cpm_result.peak_stress_Pa / jcfpm_result.peak_stress_Pa
    scaled_result = jcfpm_test(scale)
    out["strength_scale"] = scale
    for name, r in (("cpm", cpm_result), ("jcfpm", jcfpm_result),
                    ("jcfpm_scaled", scaled_result)):
        out[name] = {"ucs_Pa": r.peak_stress_Pa, "youngs_modulus_Pa": r.youngs_modulus_Pa,
                     "poissons_ratio": r.poissons_ratio, "strain_at_peak": r.strain_at_peak,
                     "steps": r.steps, "dt_s": r.timestep_s, "particles": r.particles}
    out["jcfpm_material"] = jcfpm_rock_values(material.cpm, packing)
    out["jcfpm_material_scaled"] = jcfpm_rock_values(material.cpm, packing, scale)
    return out


def installed_interfaces():
    """Each method's installed interface in the pull-out at its base resolution."""
    from yade import O
    from yade_scripts.bolts.methods import BoltMethod
    from yade_scripts.lab.cases import base_case
    from yade_scripts.lab.pullout import build
    rows = []
    for method in BoltMethod:
        test = base_case("pullout").replace(method=method)
        started = time.time()
        parts = build(test)
        O.run(20, True)
        c = parts["pim"].contacts()
        emb = c["arc_length_m"] <= test.embedment_m
        nominal = 2.0 * test.embedment_m * parts["slab_thickness_m"]
        bonded = float(c["area_m2"][emb & c["bonded"].astype(bool)].sum())
        row = {"method": method.value, "particles": len(parts["rock"]), "dt_s": O.dt,
               "contacts": int(emb.sum()), "bonded": int((emb & c["bonded"]).sum()),
               "bonded_area_over_2Lt": bonded / nominal, "build_s": time.time() - started}
        coupling = parts["pim"]
        if hasattr(coupling, "factors"):
            row.update({f"zone_{k}": v for k, v in coupling.factors.items()})
        if hasattr(coupling, "removed_particles"):
            row["removed_particles"] = coupling.removed_particles
        rows.append(row)
        O.reset()
    return rows


def main():
    started = time.time()
    checks = [run_check(name) for name in CHECKS]
    for c in checks:
        print(c, flush=True)
    rock = jcfpm_rock_against_cpm()
    print(rock, flush=True)
    interfaces = installed_interfaces()
    for r in interfaces:
        print(r, flush=True)
    OUT.mkdir(parents=True, exist_ok=True)
    lines = ["check,expected,return_codes,message"] + [
        f"{c['check']},\"{c['expected']}\",{' '.join(map(str, c['return_codes']))},"
        f"\"{c['message']}\"" for c in checks]
    write_text(OUT / "method_checks.csv", "\n".join(lines) + "\n")
    write_json(OUT / "method_checks.json",
               {"yade_checks": checks, "jcfpm_rock": rock, "installed_interfaces": interfaces,
                **provenance({"checks": list(CHECKS)}, seed=1,
                             wall_time_s=time.time() - started)})


if __name__ == "__main__":
    main()
