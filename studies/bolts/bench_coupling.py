"""Benchmark: what the PIM coupling costs per time step on a tunnel-sized 2D slab, measured
fairly (issue 12 item 5).

Scene: about 11,000 bonded particles (mean diameter 1.94 m, i.e. mean radius ~1 m: see
the brief's note on the paper's sizes) filling 200 m x 192 m, a 20 m tunnel excavated at
86 m overburden (particles inside erased before bonding), generic bonded rock.
The slab settles under gravity (bottom row held, sides on rollers), so every contact law,
the interface's included, works on real loads. Variants:
  no_bolts       the rock alone;
  pim            radial bolts of 8 m, balls of 0.3 m, over the crown and sidewalls (13), or
                 N bolts on a regular grid of horizontal bolts over the rock away from the
                 tunnel (layout "grid": 13, 52, 208), coupled by the PIM engine
                 (python_share: share of the step in the engine's Python gathering,
                 scattering and candidate search; law_share: in the C++ law call);
  jcfpm_smooth   the 13 radial bolts as YADE interactions: every material JCFpm, bolt-rock
                 pairs on-joint with smoothJoint=True (the built-in smooth joint).
Fairness. Each measurement is its own YADE process (one thread), so no variant inherits
another's memory or caches; the variants are alternated (forward, then reversed order)
over REPEATS (5) repetitions (the scaling cases over SCALING_REPEATS, 3) and the median,
minimum and maximum reported. Every variant of
one particle size runs the same collider settings: sweep distance (verletDist) fixed at
half the smallest *rock* radius (YADE's default, -0.5, would follow the bolt balls'
smaller radius and change the rock's detection, the unfairness the issue found), and
the same time step (the 13-bolt PIM scene's stable one, measured first). Real and total
interactions are reported per variant. Timed over STEPS steps after WARMUP.
Outputs (results/bench/): coupling.csv (the 13-bolt comparison at 11,000 particles),
scaling.csv and scaling.png (seconds per step against bolts, 0-208, and particles,
11,000 and 43,000 (the packing tiled 2 x 2, 400 m x 384 m; a new 44,000-particle packing
took over 35 min to generate), with 13 bolts), coupling_runs.csv (every measurement),
coupling_provenance.json. Nothing else may run on the machine meanwhile.

Run: yade-double -n -j1 -x studies/bolts/bench_coupling.py [--repeats=N] [--scaling-repeats=N]
      [--quick]
  (the driver; it starts one process per measurement: ... bench_coupling.py one ...)
"""
import json
import math
import os
import subprocess
import sys
import tempfile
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
from yade_scripts.common.atomic_write import save_figure, write_json, write_text  # noqa: E402
from yade_scripts.common.provenance import REPO, provenance  # noqa: E402
from yade_scripts.rock.bonding import add_bonded_rock, bond_and_set_timestep, bonding_radius_factor  # noqa: E402,E501
from yade_scripts.rock.specimen import SpecimenSpec, generate_packing  # noqa: E402

WIDTH, DEPTH, MEAN_D = 200.0, 192.0, 1.94
TUNNEL_RADIUS, OVERBURDEN = 10.0, 86.0
CENTRE = (WIDTH / 2, DEPTH - OVERBURDEN - TUNNEL_RADIUS)
RADIAL_BOLTS, BOLT_LENGTH, BOLT_D = 13, 8.0, 0.3
WARMUP, STEPS, REPEATS, SCALING_REPEATS = 200, 1000, 5, 3
GRAVITY = (0.0, -9.81, 0.0)
OUT = REPO / "results" / "bench"


def domain(tiles):
    """(width m, depth m, tunnel centre m) of the slab made of tiles x tiles packings; the
    tunnel keeps its 86 m overburden, at mid-width."""
    width, depth = WIDTH * tiles, DEPTH * tiles
    return width, depth, (width / 2, depth - OVERBURDEN - TUNNEL_RADIUS)


def packing(tiles):
    """The 200 m x 192 m packing (seed 1); tiles > 1: tiles x tiles copies side by side
    (the larger slab of the particle scaling: its cost, not its seams, is measured)."""
    pk = generate_packing(SpecimenSpec(width_m=WIDTH, height_m=DEPTH, mean_diameter_m=MEAN_D,
                                       size_ratio=1.5, seed=1))
    if tiles == 1:
        return pk
    shifts = [(i * WIDTH, j * DEPTH) for i in range(tiles) for j in range(tiles)]
    tiled = Subset(pk, np.ones(len(pk.radii_m), bool))
    tiled.centres_m = np.vstack([pk.centres_m + np.array(sh) for sh in shifts])
    tiled.radii_m = np.tile(pk.radii_m, len(shifts))
    return tiled


def outside_tunnel(pk, centre):
    return np.hypot(*(pk.centres_m - np.array(centre)).T) > TUNNEL_RADIUS + pk.radii_m


def radial_axes(n=RADIAL_BOLTS, centre=CENTRE):
    """n radial bolts from the wall, over the crown and the sidewalls (not the invert)."""
    for a in np.radians(np.linspace(-10.0, 190.0, n)):
        u = np.array([math.cos(a), math.sin(a)])
        start = np.array(centre) + (TUNNEL_RADIUS + 0.05) * u
        yield tuple(start), tuple(start + BOLT_LENGTH * u)


def grid_axes(n):
    """n horizontal bolts on a regular grid over the rock, 10 m from the boundaries and
    clear of the tunnel and its 2 m surroundings: n evenly spaced of a 16 x 26 lattice."""
    xs = np.linspace(10.0, WIDTH - 10.0 - BOLT_LENGTH, 16)
    ys = np.linspace(10.0, DEPTH - 10.0, 26)
    cells = []
    for y in ys:
        for x in xs:
            # clear of the tunnel: the bolt's nearest point to the centre
            px = min(max(CENTRE[0], x), x + BOLT_LENGTH)
            if math.hypot(px - CENTRE[0], y - CENTRE[1]) > TUNNEL_RADIUS + 2.0:
                cells.append(((x, y), (x + BOLT_LENGTH, y)))
    if n > len(cells):
        raise ValueError(f"bolts: at most {len(cells)} on the grid, got {n}")
    return [cells[k] for k in np.linspace(0, len(cells) - 1, n).round().astype(int)]


def bolt_axes(layout, n, tiles=1):
    if n == 0:
        return []
    if layout == "radial":
        return list(radial_axes(n, domain(tiles)[2]))
    if layout == "grid" and tiles == 1:
        return grid_axes(n)
    raise ValueError(f"layout must be radial or grid (grid on one tile), got {layout!r}")


class Subset:
    """The packing without the tunnel's particles (same interface as specimen.Packing)."""
    def __init__(self, pk, keep):
        self.centres_m, self.radii_m, self.spec = pk.centres_m[keep], pk.radii_m[keep], pk.spec


def hold_boundaries(rock_ids, width):
    """Bottom row fixed, lateral sides on rollers; gravity does the rest."""
    from yade import O
    for i in rock_ids:
        st = O.bodies[i].state
        x, y = st.pos[0], st.pos[1]
        if y < MEAN_D:
            st.blockedDOFs = "xyzXYZ"
        elif x < MEAN_D or x > width - MEAN_D:
            st.blockedDOFs = "x" + PLANAR_BLOCKED_DOFS


def fix_collider(sub):
    """The same sweep distance for every variant: half the smallest rock radius."""
    from yade import O, wrapper as w
    verlet = 0.5 * float(np.min(sub.radii_m))
    for e in O.engines:
        if isinstance(e, w.InsertionSortCollider):
            e.verletDist = verlet
    return verlet


def build_cpm(axes, tiles):
    from yade import O
    O.reset()
    pk = packing(tiles)
    width, _, centre = domain(tiles)
    sub = Subset(pk, outside_tunnel(pk, centre))
    hold_boundaries(add_bonded_rock(sub, GENERIC_ROCK), width)
    t = slab_thickness_m(MEAN_D)
    pim = PimInterface(InterfaceParameters.paper_tunnel(), t) if axes else None
    O.engines = scene.planar_engines(interaction_radius_factor=bonding_radius_factor(pk),
                                     after_interactions=[pim.engine()] if pim else [],
                                     gravity=GRAVITY)
    verlet = fix_collider(sub)
    for start, end in axes:
        install_bolt(pim, start, end, BOLT_D, BoltBodyParameters.paper_tunnel())
    bond_and_set_timestep(pim)
    return pim, len(sub.radii_m), verlet


def build_jcfpm(axes, tiles):
    """All-JCFpm peer: bonded rock, bonded bolt balls, bolt-rock pairs on-joint."""
    from yade import O, utils
    from yade import wrapper as w
    O.reset()
    pk = packing(tiles)
    width, _, centre = domain(tiles)
    sub = Subset(pk, outside_tunnel(pk, centre))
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
    hold_boundaries(rock_ids, width)
    centres = sub.centres_m
    for start, end in axes:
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
    verlet = fix_collider(sub)
    O.dt = 1e-12
    O.step()
    scene.reset_detection_radius()
    return None, len(rock_ids), verlet


def measure(variant, layout, bolts, tiles, dt):
    """One measurement in this process: build, warm up, time STEPS steps (dt None: the
    scene's own stable step, which is returned as dt_s)."""
    from yade import O, utils
    axes = bolt_axes(layout, bolts, tiles)
    build_started = time.perf_counter()
    pim, particles, verlet = (build_jcfpm(axes, tiles) if variant == "jcfpm_smooth"
                              else build_cpm(axes, tiles))
    build_s = time.perf_counter() - build_started
    O.dt = stable_timestep_s(pim, 0.5) if dt is None else dt
    O.run(WARMUP, True)
    if pim:
        pim.seconds_in_engine, pim.seconds_in_law, pim.steps = 0.0, 0.0, 0
    started = time.perf_counter()
    O.run(STEPS, True)
    elapsed = time.perf_counter() - started
    real = sum(1 for i in O.interactions if i.isReal)
    return {"variant": variant, "layout": layout if bolts else "", "bolts": bolts,
            "tiles": tiles, "particles": particles, "dt_s": O.dt,
            "verlet_dist_m": verlet, "threads": O.numThreads, "build_s": build_s,
            "seconds_per_step": elapsed / STEPS,
            "python_share": (pim.seconds_in_engine - pim.seconds_in_law) / elapsed
            if pim else float("nan"),
            "law_share": pim.seconds_in_law / elapsed if pim else float("nan"),
            "real_interactions": real, "total_interactions": len(O.interactions),
            "interface_contacts": len(pim.contacts()["rock_id"]) if pim else 0,
            "kinetic_energy_J": float(utils.kineticEnergy())}


def in_own_process(variant, layout, bolts, tiles, dt):
    """measure() in a fresh YADE process (one thread); its row."""
    with tempfile.NamedTemporaryFile(suffix=".json", delete=False) as f:
        out = f.name
    args = ["yade-double", "-n", "-j1", "-x", str(REPO / "studies/bolts/bench_coupling.py"),
            "one", variant, layout, str(bolts), str(tiles), repr(dt), out]
    done = subprocess.run(args, cwd=REPO, capture_output=True, text=True)
    if done.returncode != 0:
        raise RuntimeError(f"benchmark process {args[5:]} failed ({done.returncode}):\n"
                           + done.stdout[-2000:] + done.stderr[-2000:])
    row = json.loads(open(out).read())
    os.unlink(out)
    return row


# (variant, layout, bolts, tiles): the fair comparison first, then the scaling.
COMPARISON = [("no_bolts", "", 0, 1), ("pim", "radial", RADIAL_BOLTS, 1),
              ("jcfpm_smooth", "radial", RADIAL_BOLTS, 1)]
SCALING = [("pim", "grid", n, 1) for n in (13, 52, 208)] + [
    ("no_bolts", "", 0, 2), ("pim", "radial", RADIAL_BOLTS, 2)]


def summarise(runs, keys):
    rows = []
    for key, g in runs.groupby(keys, sort=False):
        sps = g.seconds_per_step
        rows.append({**dict(zip(keys, key)), "particles": int(g.particles.iloc[0]),
                     "repeats": len(g), "median_seconds_per_step": sps.median(),
                     "min_seconds_per_step": sps.min(), "max_seconds_per_step": sps.max(),
                     "real_interactions": int(g.real_interactions.median()),
                     "total_interactions": int(g.total_interactions.median()),
                     "interface_contacts": int(g.interface_contacts.median()),
                     "python_share": g.python_share.median(), "law_share": g.law_share.median(),
                     "dt_s": g.dt_s.iloc[0], "verlet_dist_m": g.verlet_dist_m.iloc[0]})
    return pd.DataFrame(rows)


def scaling_figure(scaling):
    import matplotlib.pyplot as plt
    fig, (a, b) = plt.subplots(1, 2, figsize=(10, 4))
    coarse = scaling[scaling.tiles == 1].sort_values("bolts")
    for layout, g in coarse.groupby("layout"):
        a.errorbar(g.bolts, 1e3 * g.median_seconds_per_step,
                   yerr=[1e3 * (g.median_seconds_per_step - g.min_seconds_per_step),
                         1e3 * (g.max_seconds_per_step - g.median_seconds_per_step)],
                   fmt="o-" if layout else "ks", capsize=3, label=layout or "no bolts")
    a.set_xlabel("bolts"), a.set_ylabel("ms per step (median, min-max)")
    a.set_title(f"{int(coarse.particles.iloc[0]):,} particles"), a.legend(), a.grid(alpha=0.3)
    for v, g in scaling[scaling.layout != "grid"].groupby("variant"):
        g = g.sort_values("particles")
        b.plot(g.particles, 1e3 * g.median_seconds_per_step, "o-", label=v)
    b.set_xlabel("particles"), b.set_ylabel("ms per step (median)")
    b.set_title("13 radial bolts against none"), b.legend(), b.grid(alpha=0.3)
    fig.tight_layout()
    save_figure(fig, OUT / "scaling.png")


def main(argv):
    started = time.time()
    repeats = next((int(a.split("=")[1]) for a in argv if a.startswith("--repeats=")), REPEATS)
    if repeats < 1:
        raise ValueError(f"--repeats (-) must be >= 1, got {repeats}")
    scaling_repeats = next((int(a.split("=")[1]) for a in argv
                            if a.startswith("--scaling-repeats=")), SCALING_REPEATS)
    cases = COMPARISON + ([] if "--quick" in argv else SCALING)
    # The time step of every variant of a particle size: the 13-bolt PIM scene's.
    dts = {n: in_own_process("pim", "radial", RADIAL_BOLTS, n, None)["dt_s"]
           for n in sorted({c[3] for c in cases})}
    rows = []
    for rep in range(repeats):
        this = [c for c in cases if c in COMPARISON or rep < scaling_repeats]
        order = this if rep % 2 == 0 else this[::-1]
        for variant, layout, bolts, tiles in order:
            row = {**in_own_process(variant, layout, bolts, tiles, dts[tiles]), "repeat": rep}
            rows.append(row)
            print(row, flush=True)
    runs = pd.DataFrame(rows)
    keys = ["variant", "layout", "bolts", "tiles"]
    table = summarise(runs, keys)
    comparison = table[table.tiles == 1].merge(
        pd.DataFrame([dict(zip(keys, c)) for c in COMPARISON]), on=keys)
    base = comparison.set_index("variant").median_seconds_per_step["no_bolts"]
    comparison["over_no_bolts"] = comparison.median_seconds_per_step / base
    columns = ["variant", "particles", "bolts", "repeats", "median_seconds_per_step",
               "min_seconds_per_step", "max_seconds_per_step", "real_interactions",
               "total_interactions", "over_no_bolts", "interface_contacts", "python_share",
               "law_share", "dt_s", "verlet_dist_m"]
    texts = {OUT / "coupling.csv": comparison[columns].to_csv(index=False, float_format="%.5g"),
             OUT / "coupling_runs.csv": runs.to_csv(index=False, float_format="%.6g")}
    if "--quick" not in argv:
        no_bolts = table[table.variant == "no_bolts"].set_index("tiles")
        table["over_no_bolts"] = [r.median_seconds_per_step
                                  / no_bolts.median_seconds_per_step.get(r.tiles,
                                                                         float("nan"))
                                  for r in table.itertuples()]
        texts[OUT / "scaling.csv"] = table.to_csv(index=False, float_format="%.5g")
        scaling_figure(table)
    for path, text in texts.items():
        write_text(path, text)
    write_json(OUT / "coupling_provenance.json",
               provenance({"warmup": WARMUP, "steps": STEPS, "repeats": repeats,
                           "scaling_repeats": scaling_repeats,
                           "threads": 1, "dt_s": {str(k): v for k, v in dts.items()},
                           "gravity": GRAVITY, "cases": cases},
                          seed=1, wall_time_s=time.time() - started))
    print(comparison[columns].to_string(index=False))


def one(argv):
    variant, layout, bolts, tiles, dt, out = argv
    row = measure(variant, layout, int(bolts), int(tiles),
                  None if dt == "None" else float(dt))
    with open(out, "w") as f:
        json.dump(row, f)


if __name__ == "__main__":
    if sys.argv[1:2] == ["one"]:
        one(sys.argv[2:])
    else:
        main(sys.argv[1:])
