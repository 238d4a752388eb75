"""The rigid-bolt probe again, with the bolts' mass set by their interface instead of by
the capped stiffness (issue 10, item 2).

Why. In the tunnel study a bolt ball's mass is scaled with the bolt's capped contact
stiffness so that the bolt runs at the rock's time step (yade_scripts/tunnel/bolting.py):
at the default cap a 0.3 m ball weighs about as much as 50 rock particles, and raising the
cap raises that mass with it. A rigid bolt (studies/tunnel/rigid_bolt_probe.py) has no
internal spring, so its mass is limited only by the interface springs that hold it to the
rock: the lightest rigid bolt that is stable at the rock's step.

Method. As rigid_bolt_probe.py (the same case, the same clumping, the same reading), then
each clump's mass (and its moment of inertia, in proportion) set to
K (dt / safety)^2: K the sum over its balls of the stiffest interface contact a ball can
get (``max_contact_stiffness_on_node``), dt the scene's time step, safety the case's
timestep_safety, the package's rule dt = safety sqrt(m / k) read for the clump. Its weight
is cancelled again for the new mass.

Run:     yade-double -n -j1 -x studies/tunnel/rigid_bolt_light_probe.py run [--quick]
Writes results/tunnel/rigid_bolt_light/rigid_<case>.json (the rigid probe's run with this
installation); tools/readme_numbers.py's tunnel_bolt_limit reads it beside the others.
"""
import os
import sys
from pathlib import Path

sys.path.insert(0, os.getcwd())  # yade -x: the package is found from the repository root
sys.path.insert(0, str(Path(os.getcwd()) / "studies" / "tunnel"))

import rigid_bolt_probe as rigid  # noqa: E402

from yade_scripts.common.provenance import REPO  # noqa: E402

OUT = REPO / "results" / "tunnel" / "rigid_bolt_light"
CLUMP_BOLTS = rigid.install_rigid  # the rigid probe's installation, before the mass change


def install_rigid_light(case, ground, opening, rock_ids):
    """rigid_bolt_probe.install_rigid, then each clump as light as its interface allows."""
    from yade import O
    from yade import wrapper as w
    system = CLUMP_BOLTS(case, ground, opening, rock_ids)
    largest_rock_radius = max(O.bodies[int(i)].shape.radius for i in rock_ids)
    gravity = next(e for e in O.engines if isinstance(e, w.NewtonIntegrator)).gravity
    system.clump_masses_kg = []
    for k, (bolt, cid) in enumerate(zip(system.bolts, system.clump_ids)):
        k_node = system.pim.system.max_contact_stiffness_on_node(
            k, bolt.ball_spacing_m, float(largest_rock_radius))
        stiffness = k_node * len(bolt.ball_ids)
        mass = stiffness * (O.dt / case.control.timestep_safety) ** 2
        st = O.bodies[cid].state
        ratio = mass / st.mass
        system.clump_masses_kg.append({"before_kg": st.mass, "after_kg": mass})
        st.mass = mass
        st.inertia = st.inertia * ratio
        O.forces.setPermF(cid, (-mass * gravity[0], -mass * gravity[1], 0.0))
    print("rigid bolt masses (kg):", system.clump_masses_kg, flush=True)
    return system


if __name__ == "__main__":
    args = sys.argv[1:]
    if args in (["run"], ["run", "--quick"]):
        # The rigid probe's run, with this installation and this directory.
        rigid.install_rigid = install_rigid_light
        rigid.OUT = OUT
        rigid.run(quick="--quick" in args)
    else:
        raise SystemExit(__doc__)
