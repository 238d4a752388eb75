"""The light rigid bolt's mass check (issue 10, item 2): is the mass that its interface
allows at the rock's step light enough?

Method. studies/tunnel/rigid_bolt_light_probe.py's case, with each clump's mass (and
moment of inertia) a quarter of that probe's, and the time step halved so that the
package's rule dt = safety sqrt(m / k) still holds for it (the rock then runs at half
its step). The answer is light enough if the crown moves by less than 2% along the
release.

Run:     yade-double -n -j1 -x studies/tunnel/rigid_bolt_quarter_probe.py run [--quick]
Writes results/tunnel/rigid_bolt_light_quarter/rigid_<case>.json (the rigid probe's run
with this installation); tools/readme_numbers.py's tunnel_bolt_limit reads it.
"""
import os
import sys
from pathlib import Path

sys.path.insert(0, os.getcwd())  # yade -x: the package is found from the repository root
sys.path.insert(0, str(Path(os.getcwd()) / "studies" / "tunnel"))

import rigid_bolt_light_probe as light  # noqa: E402
import rigid_bolt_probe as rigid  # noqa: E402

from yade_scripts.common.provenance import REPO  # noqa: E402

OUT = REPO / "results" / "tunnel" / "rigid_bolt_light_quarter"
MASS_FACTOR = 0.25
LIGHT_BOLTS = light.install_rigid_light


def install_rigid_quarter(case, ground, opening, rock_ids):
    """The light rigid bolts, a quarter as heavy, at half the time step."""
    from yade import O
    from yade import wrapper as w
    system = LIGHT_BOLTS(case, ground, opening, rock_ids)
    gravity = next(e for e in O.engines if isinstance(e, w.NewtonIntegrator)).gravity
    for cid in system.clump_ids:
        st = O.bodies[cid].state
        st.mass = st.mass * MASS_FACTOR
        st.inertia = st.inertia * MASS_FACTOR
        O.forces.setPermF(cid, (-st.mass * gravity[0], -st.mass * gravity[1], 0.0))
    O.dt = O.dt * MASS_FACTOR ** 0.5
    print(f"rigid bolt masses x{MASS_FACTOR:g}: {[O.bodies[c].state.mass for c in system.clump_ids]}"
          f" kg; dt {O.dt:.4g} s", flush=True)
    return system


if __name__ == "__main__":
    args = sys.argv[1:]
    if args in (["run"], ["run", "--quick"]):
        rigid.install_rigid = install_rigid_quarter
        rigid.OUT = OUT
        rigid.run(quick="--quick" in args)
    else:
        raise SystemExit(__doc__)
