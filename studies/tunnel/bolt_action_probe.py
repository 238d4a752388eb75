"""Which action of a bolt moves the reduced tunnel's wall: its axial grip, its transverse
push, or its bending stiffness? (issue 10: the bolts' effect on the reduced scene)

Why. On the reduced scene (reduced_collapse_probe.py) the rigid bolts of the default
model raised the crown's convergence at seed 2 by 22% at lambda 0.6 and doubled the
perimeter mean, against the unsupported case on the same ground. A bolt at rest takes
energy from the rock (the interface's work on the bodies, ``InterfaceWork``: -40 kJ at seed 2),
so this is not a bolt that pushes by itself; but a rigid clump is rigid in bending as
well as along its axis, and its interface acts across the bolt (the normal springs, in the
plane) as well as along it (the shear springs).

Method. The quick preset (yade_scripts/tunnel/presets.py), seeds 1-3, each case on its
ground built in its process, five bolt variants against no support:
  * rigid: the default (one clump per bolt, Table 2's interface);
  * rigid, transverse weak: the interface normal stiffness / 100, so the bolt barely
    pushes across its axis; 1 MPa of interface cohesion keeps its axial grip, which would
    otherwise go with the normal force (Mohr-Coulomb);
  * rigid, axial weak: the interface shear stiffness / 100 (the transverse push alone);
  * bonded: the chain of bonded balls (parameters.BOLT_MODELS), which bends;
  * rigid, heavy: the rigid bolt at the bonded chain's mass (bolt_density_factor
    HEAVY_FACTOR; the bonded chain's balls are mass-scaled to run at the rock's step):
    does the bonded bolt act by its bending or by its inertia?
  * axially rigid: rigid along its axis, free across it (no bending stiffness): each ball
    a free body at the mass its own interface springs allow at the rock's step, the
    chain's bonds erased, and after every step the balls' axial positions and velocities
    set to their mass-weighted mean (momentum kept). Defined here, for this probe only
    (``axially_rigid_install``; no tunnel code changes), to test whether a bolt that
    keeps the rigid one's axial grip but not its bending acts as the bonded one does;
    its axial force is the rigid bar's statics (``bolting.axial_forces``);
  * none.
Read: the crown and perimeter mean at lambda 0.6, 0.9 and 1 (readings.release_at), the
cracks and the largest bolt force, each against none at the same seed; the mass that
moves a bolt; the interface's work on the bodies (InterfaceWork: at or below zero for an
interface that takes energy, as a passive one must).

Run:  yade-double -n -j1 -x studies/tunnel/bolt_action_probe.py [SEED ...] [--variants=a,b]
      (about 12 min a seed, every variant)
Writes results/tunnel/bolt_action_probe.csv and its _provenance.json (written, then
renamed; rows of the other seeds and variants already in the CSV are kept, each with the
revision it ran at).
"""
import dataclasses
import os
import sys
import time

sys.path.insert(0, os.getcwd())  # yade -x: the package is found from the repository root

import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402

from yade_scripts.common.atomic_write import write_csv, write_json  # noqa: E402
from yade_scripts.common.guards import RunawayError, stable_timestep_s  # noqa: E402
from yade_scripts.common.progress import Progress  # noqa: E402
from yade_scripts.common.scene import BOLT_GROUP  # noqa: E402
from yade_scripts.tunnel import bolting  # noqa: E402
from yade_scripts.common.provenance import REPO, git_revision, provenance  # noqa: E402
from yade_scripts.tunnel.presets import QUICK_BOLTS, QUICK_GEOMETRY, quick_case  # noqa: E402
from yade_scripts.tunnel.readings import release_at  # noqa: E402
from yade_scripts.tunnel.run import run_case  # noqa: E402

OUT = REPO / "results" / "tunnel"
CSV = OUT / "bolt_action_probe.csv"
LAMBDAS = (0.6, 0.9, 1.0)
WEAK = 100.0                 # the factor a weakened stiffness is divided by (-)
GRIP_COHESION_PA = 1e6       # keeps the axial grip of the transversely weak bolt (Pa)
HEAVY_FACTOR = 211.0         # bonded chain's mass / rigid clump's on the reduced scene (-):
                             # 1.55e7 against 7.35e4 kg per bolt at seed 2 (bolt_mass_kg)
SELF_AVOID_GROUP = 0b100     # the axially rigid balls' own collision bit: no ball-ball contacts
AXIALLY_RIGID = "axially_rigid"


class AxialConstraint:
    """After each step, every bolt's balls share one axial displacement and velocity along
    the bolt's axis at installation (their mass-weighted means: momentum is kept); across
    the axis each ball moves on its own."""

    def __init__(self, bolts):
        from yade import O
        self.sets = []
        for b in bolts:
            ids = [int(i) for i in b.ball_ids]
            u = np.array(b.end_m) - np.array(b.start_m)
            u = u / np.linalg.norm(u)
            x0 = np.array([[O.bodies[i].state.pos[0], O.bodies[i].state.pos[1]] for i in ids])
            m = np.array([O.bodies[i].state.mass for i in ids])
            self.sets.append(([O.bodies[i].state for i in ids], u, x0, m))

    def project(self):
        from yade import Vector3
        for states, u, x0, m in self.sets:
            p = np.array([[s.pos[0], s.pos[1]] for s in states])
            v = np.array([[s.vel[0], s.vel[1]] for s in states])
            a, va = (p - x0) @ u, v @ u
            da, dv = (m @ a) / m.sum() - a, (m @ va) / m.sum() - va
            for s, x, y in zip(states, da, dv):
                s.pos = s.pos + Vector3(x * u[0], x * u[1], 0.0)
                s.vel = s.vel + Vector3(y * u[0], y * u[1], 0.0)


_installed = {}


def axially_rigid_install(case, ground, opening, rock_ids):
    """bolting.install's bonded chain, then made axially rigid and free across (module
    docstring). Every ball's mass: its interface stiffness K times (dt / safety)^2, dt the
    rock's step with the interface on it (the rigid bolt's rule, ball by ball)."""
    from yade import O, Vector3
    from yade import wrapper as w
    bonded = case.replace(bolts=dataclasses.replace(case.bolts, model="bonded"))
    system = _ORIGINAL_INSTALL(bonded, ground, opening, rock_ids)
    pim = system.pim
    for bolt in system.bolts:
        ids = [int(i) for i in bolt.ball_ids]
        for a, b in zip(ids[:-1], ids[1:]):
            if O.interactions.has(a, b):
                O.interactions.erase(a, b)
        for i in ids:
            O.bodies[i].state.blockedDOFs = "xyzXYZ"     # not limiting the step below
            O.bodies[i].groupMask = BOLT_GROUP | SELF_AVOID_GROUP
    next(e for e in O.engines if isinstance(e, w.InsertionSortCollider)
         ).avoidSelfInteractionMask = SELF_AVOID_GROUP
    safety = case.control.timestep_safety
    dt = stable_timestep_s(pim, safety)
    gravity = next(e for e in O.engines if isinstance(e, w.NewtonIntegrator)).gravity
    for index, bolt in enumerate(system.bolts):
        k = bolting._node_stiffness_N_per_m(pim, index, bolt, rock_ids)
        for i in bolt.ball_ids:
            st = O.bodies[int(i)].state
            mass = k * (dt / safety) ** 2
            st.inertia = st.inertia * (mass / st.mass)
            st.mass = mass
            st.blockedDOFs = "zXYZ"                       # in-plane translation only
            st.vel = Vector3.Zero
            O.forces.setPermF(int(i), (-mass * gravity[0], -mass * gravity[1], 0.0))
    O.dt = dt
    constraint = AxialConstraint(system.bolts)
    import builtins
    builtins._bolt_action_project = constraint.project   # PyRunner runs in yade's namespace
    O.engines = O.engines + [w.PyRunner(command="_bolt_action_project()", iterPeriod=1,
                                        label="axial_constraint")]
    _installed["system"] = system
    return system


_ORIGINAL_INSTALL = bolting.install
_bolt_mass_kg = {}
_interface_work = {}


class InterfaceWork:
    """The work the interface does on the bodies (J, in the slab): after each step the
    last step's interface forces and torques (PimInterface.last_forces) times the bodies'
    velocities after the step, times dt. A passive interface takes energy, so the sum
    stays at or below zero (its positive part is stored spring energy given back)."""

    def __init__(self, pim):
        self.pim = pim
        self.total_J = 0.0
        self.given_back_J = 0.0

    def accumulate(self):
        from yade import O
        if self.pim.last_forces is None:
            return
        rock_ids, f_rock, t_rock, node_ids, f_node = self.pim.last_forces
        t_rock = np.asarray(t_rock)
        power = 0.0
        for k, i in enumerate(rock_ids):
            s = O.bodies[int(i)].state
            torque = t_rock[k] if t_rock.ndim == 1 else t_rock[k][2]
            power += f_rock[k][0] * s.vel[0] + f_rock[k][1] * s.vel[1] + torque * s.angVel[2]
        for k, i in enumerate(node_ids):
            s = O.bodies[int(i)].state
            power += f_node[k][0] * s.vel[0] + f_node[k][1] * s.vel[1]
        self.total_J += power * O.dt
        self.given_back_J += max(power, 0.0) * O.dt


def _recording(install):
    """install, recording the mass that moves the first bolt (kg, in the slab) and, from
    then on, the interface's work on the bodies (InterfaceWork, run after every step)."""
    def run(case, ground, opening, rock_ids):
        from yade import O
        from yade import wrapper as w
        system = install(case, ground, opening, rock_ids)
        _bolt_mass_kg["kg"] = system.bolt_mass_kg(0)
        work = InterfaceWork(system.pim)
        _interface_work["work"] = work
        import builtins
        builtins._bolt_action_work = work.accumulate     # PyRunner runs in yade's namespace
        O.engines = O.engines + [w.PyRunner(command="_bolt_action_work()", iterPeriod=1,
                                            label="interface_work")]
        return system
    return run


def max_statics_force_N(system) -> float:
    """The largest axial force of the bolts by the rigid bar's statics (N)."""
    shim = dataclasses.replace(system, clump_ids=[-1] * len(system.bolts))
    return max(float(np.max(np.abs(bolting.axial_forces(shim, k)[1])))
               for k in range(len(system.bolts)))


def variants() -> dict:
    """Bolt variant name -> the BoltPattern (None: no support)."""
    i0 = QUICK_BOLTS.interface
    return {
        "none": None,
        "rigid": QUICK_BOLTS,
        "rigid_transverse_weak": dataclasses.replace(QUICK_BOLTS, interface=dataclasses.replace(
            i0, normal_stiffness_N_per_m3=i0.normal_stiffness_N_per_m3 / WEAK,
            cohesion_Pa=GRIP_COHESION_PA)),
        "rigid_axial_weak": dataclasses.replace(QUICK_BOLTS, interface=dataclasses.replace(
            i0, shear_stiffness_N_per_m3=i0.shear_stiffness_N_per_m3 / WEAK)),
        "bonded": dataclasses.replace(QUICK_BOLTS, model="bonded"),
        AXIALLY_RIGID: QUICK_BOLTS,
        "rigid_heavy": dataclasses.replace(QUICK_BOLTS, bolt_density_factor=HEAVY_FACTOR),
    }


def run_one(seed: int, name: str, bolts) -> dict:
    from yade import O
    case = quick_case(name=f"bolt_action_{name}_s{seed}", bolts=bolts,
                      geometry=dataclasses.replace(QUICK_GEOMETRY, seed=seed))
    bolting.install = _recording(axially_rigid_install if name == AXIALLY_RIGID
                                 else _ORIGINAL_INSTALL)
    try:
        result = run_case(case, Progress(case.name))
        max_force = (max_statics_force_N(_installed.pop("system")) if name == AXIALLY_RIGID
                     else result.summary.get("max_bolt_force_N", 0.0))
    except RunawayError as stopped:
        # The scene's guard stopped it: a row that says so, not a crashed probe.
        O.reset()
        _interface_work.pop("work", None)
        row = {"seed": seed, "variant": name, "failed": str(stopped),
               "bolt_mass_kg": _bolt_mass_kg.pop("kg", 0.0)}
        print(row, flush=True)
        return row
    finally:
        bolting.install = _ORIGINAL_INSTALL
    O.reset()
    curve = {"release_curve": result.release_curve, "name": case.name}
    row = {"seed": seed, "variant": name}
    for lam in LAMBDAS:
        r = release_at(curve, lam)
        row[f"crown_at_{lam:g}_m"] = r["crown_inward_m"]
        row[f"mean_at_{lam:g}_m"] = r["mean_inward_m"]
    row.update({"cracks": result.summary["cracks"],
                "max_bolt_force_N": max_force,
                "dt_s": result.stages["total"]["dt_s"],
                "bolt_mass_kg": _bolt_mass_kg.pop("kg", 0.0),
                "interface_work_J": getattr(_interface_work.get("work"), "total_J", 0.0),
                "interface_work_given_back_J":
                    getattr(_interface_work.pop("work", None), "given_back_J", 0.0),
                "wall_s": result.stages["total"]["wall_s"], "failed": ""})
    print(row, flush=True)
    return row


def against_none(rows: list) -> list:
    """Each row with its crown and mean relative to none at the same seed (-)."""
    ref = {int(r["seed"]): r for r in rows if r["variant"] == "none"}
    for r in rows:
        base = ref.get(int(r["seed"]))
        for lam in LAMBDAS:
            for q in ("crown", "mean"):
                key = f"{q}_at_{lam:g}_m"
                r[f"{q}_change_at_{lam:g}"] = (r[key] / base[key] - 1.0
                                               if base and key in r else float("nan"))
    return rows


def main(seeds, names):
    """Run the variants ``names`` at ``seeds``; rows of other (seed, variant) pairs already
    in the CSV are kept, each with the revision it ran at."""
    started = time.time()
    rows = []
    if CSV.exists():
        rows = [r for r in pd.read_csv(CSV).to_dict("records")
                if not (int(r["seed"]) in seeds and r["variant"] in names)]
    for seed in seeds:
        rows += [dict(run_one(seed, name, bolts), git_revision=git_revision())
                 for name, bolts in variants().items() if name in names]
    order = list(variants())
    rows = against_none(sorted(rows, key=lambda r: (int(r["seed"]), order.index(r["variant"]))))
    write_csv(CSV, rows)
    write_json(OUT / "bolt_action_probe_provenance.json",
               provenance({"preset": "yade_scripts/tunnel/presets.py", "variants": order,
                           "weak_factor": WEAK, "grip_cohesion_Pa": GRIP_COHESION_PA,
                           "rows": [(int(r["seed"]), r["variant"], r["git_revision"])
                                    for r in rows]},
                          wall_time_s=time.time() - started))


if __name__ == "__main__":
    args = sys.argv[1:]
    chosen = next((a.split("=", 1)[1].split(",") for a in args if a.startswith("--variants=")),
                  list(variants()))
    unknown = set(chosen) - set(variants())
    if unknown:
        raise SystemExit(f"--variants: unknown {sorted(unknown)}; known {list(variants())}")
    main([int(a) for a in args if not a.startswith("--")] or [1, 2, 3], chosen)
