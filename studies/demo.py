"""Demo: pull a rock bolt out of a bonded rock block (embedded quick preset, ~1 minute).

Set-up. A 2D block of bonded rock (GENERIC_ROCK, 8 m x 4 m, mean particle diameter
0.4 m), its bottom row held; a 0.3 m bolt (the tunnel study's bolt body, Table 2) laid
vertically over the rock from 2.5 m deep to 0.6 m above the surface. The interface has the
tunnel's stiffness and friction and a cohesion of 0.1 MPa (unconfined rock: without
cohesion a straight bolt pulled along its axis meets no resistance). The bolt's head is
pulled up at constant velocity. With no confining stress the interface holds by cohesion
alone, and only where it stays closed: 2 c L t (both faces of the embedded length L
closed) is an upper bound of the peak.

Conventions: slab thickness t = mean particle diameter; forces are in the slab (N) and
also given per metre of thickness (the PFC2D convention). Mass scaling: the bolt balls'
density is scaled by BOLT_DENSITY_SCALE so that the stiff bolt does not set a tiny time
step; the pull is slow (0.05 m/s, reached over 2,000 steps) and the kinetic energy watched.

Output: results/demo/pullout_demo.csv (head displacement, interface resistance, head bond
force), pullout_demo.png,
pullout_demo.json (summary and provenance).
"""
import os
import sys
import time

sys.path.insert(0, os.getcwd())  # yade -x: the package is found from the repository root

import numpy as np  # noqa: E402

from yade_scripts.bolts.body import BoltBodyParameters  # noqa: E402
from yade_scripts.bolts.bolted_block import BoltedBlock, build_bolted_block  # noqa: E402
from yade_scripts.common.conventions import force_per_unit_thickness  # noqa: E402
from yade_scripts.common.guards import EnergyWatch  # noqa: E402
from yade_scripts.bolts.interface import InterfaceParameters  # noqa: E402
from yade_scripts.common.atomic_write import save_figure, write_json, write_text  # noqa: E402
from yade_scripts.common.provenance import REPO, provenance  # noqa: E402
from yade_scripts.common.runners import run_until  # noqa: E402

PRESET = dict(width_m=8.0, height_m=4.0, mean_diameter_m=0.4, seed=1,
              embedded_depth_m=2.5, head_above_surface_m=0.6, bolt_diameter_m=0.3,
              interface_cohesion_Pa=1e5, pull_velocity_m_per_s=0.05,
              pull_distance_m=0.006)
BOLT_DENSITY_SCALE = 100.0
OUT = REPO / "results" / "demo"


def main():
    from yade import O
    started = time.time()
    p = PRESET
    x = 0.5 * p["width_m"]
    top = p["height_m"]
    tunnel = InterfaceParameters.paper_tunnel()
    interface = InterfaceParameters(tunnel.normal_stiffness_N_per_m3,
                                    tunnel.shear_stiffness_N_per_m3,
                                    tunnel.friction_coefficient, p["interface_cohesion_Pa"])
    body = BoltBodyParameters.paper_tunnel()
    body = BoltBodyParameters(**{**body.__dict__,
                                 "density_kg_per_m3": body.density_kg_per_m3 * BOLT_DENSITY_SCALE})
    spec = BoltedBlock(width_m=p["width_m"], height_m=top, mean_diameter_m=p["mean_diameter_m"],
                       seed=p["seed"], interface=interface, body=body,
                       bolt_diameter_m=p["bolt_diameter_m"],
                       bolts=(((x, top - p["embedded_depth_m"]),
                               (x, top + p["head_above_surface_m"])),))
    watch = EnergyWatch(max_kinetic_energy_J=1e5, period=200)
    pim, (bolt,), rock = build_bolted_block(spec, after_newton=[watch.engine()])
    for i in rock:  # the bottom row is the reaction
        if O.bodies[i].state.pos[1] < p["mean_diameter_m"]:
            O.bodies[i].state.blockedDOFs = "xyzXYZ"
    head = bolt.ball_ids[-1]
    O.bodies[head].state.blockedDOFs = "xyzXYZ"
    y0 = O.bodies[head].state.pos[1]
    rows = []

    def pull():
        ramp = min(1.0, len(rows) / 20.0)  # start smoothly
        O.bodies[head].state.vel = (0.0, ramp * p["pull_velocity_m_per_s"], 0.0)
        # The interface's resistance: minus the sum of its forces on the bolt along the
        # pull (the head's own bond force rings with the stiff bolt's axial vibration).
        on_bolt = pim.last_forces[4][:, 1].sum() if pim.last_forces is not None else 0.0
        rows.append((O.iter, O.time, O.bodies[head].state.pos[1] - y0, -on_bolt,
                     -O.forces.f(head)[1]))
        return rows[-1][2] >= p["pull_distance_m"]

    # Bounded: three times the steps the pull needs at full speed, plus the ramp.
    run_until(pull, 100, watch=watch, max_steps=int(
        3 * p["pull_distance_m"] / (p["pull_velocity_m_per_s"] * O.dt)) + 2000)
    data = np.array(rows)
    t = pim.slab_thickness_m
    peak = float(data[:, 3].max())  # interface resistance
    static = 2.0 * interface.cohesion_Pa * p["embedded_depth_m"] * t
    summary = {"particles": len(rock), "bolt_balls": len(bolt.ball_ids), "steps": O.iter,
               "dt_s": O.dt, "peak_pull_N": peak,
               "peak_pull_per_unit_thickness_N": force_per_unit_thickness(peak, t),
               "upper_bound_2cLt_N": static, "peak_over_upper_bound": peak / static,
               "disp_at_peak_m": float(data[np.argmax(data[:, 3]), 2]),
               "python_seconds_per_step": pim.python_seconds_per_step(),
               "wall_s": time.time() - started}
    header = "iter,time_s,head_displacement_m,interface_resistance_N,head_bond_force_N\n"
    write_text(OUT / "pullout_demo.csv",
                 header + "\n".join(",".join(f"{v:.6g}" for v in r) for r in rows) + "\n")
    write_json(OUT / "pullout_demo.json",
                      {"summary": summary, **provenance(PRESET, seed=p["seed"],
                                                        wall_time_s=summary["wall_s"])})
    plot(data, summary)
    print(summary)


def plot(data, summary):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(5.5, 4))
    ax.plot(data[:, 2] * 1e3, data[:, 3] / 1e3, lw=1.2)
    ax.axhline(summary["upper_bound_2cLt_N"] / 1e3, ls="--", color="k", lw=0.8,
               label="upper bound 2 c L t (both faces closed)")
    ax.set(xlabel="head displacement (mm)", ylabel="interface resistance in the slab (kN)",
           title=f"demo pull-out: {summary['particles']} particles")
    ax.legend()
    fig.tight_layout()
    save_figure(fig, OUT / "pullout_demo.png")


if __name__ == "__main__":
    main()
