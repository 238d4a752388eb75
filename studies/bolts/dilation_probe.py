"""How far does the interface's dilation go in a sheared block? (issue 13 item 1, the
dilation read from the boundary)

Method. The interface direct shear (``bolts/interface_shear.py``: a block of the
calibrated rock, 0.375 m particles, seed 1, on a bolt, normal load held constant, sheared
by its platen) with Table 1-like interface values (k_n 2e8, k_s 9e7 N/m^3, mu 0.83,
c 0.2 MPa) and a dilation angle of 5 deg, with a slip limit (0.25 m: the contact opens to
s_d and closes by 2 s_d) and without one (0). Read from the boundary: the platen's rise
against tan(psi) times the slip (the platen's travel less its elastic part at the peak,
as ``tests/yade_scripts/bolts/test_interface_shear.py`` reads it), beside the number of
interface contacts and the length they hold (the law's, a diagnostic).

Why. Without an end the platen had been seen to rise 49.5 mm over 0.72 m of slip, 79% of
tan(psi) s; the guess was that the block's particles, laid overlapping the bolt by about
47 mm (``interface_shear``: contacts start at zero force), lose their contacts once the
opening passes that overlap.

Run: yade-double -n -j1 -x studies/bolts/dilation_probe.py      (make interface-dilation-probe)
Writes results/interface/dilation_probe.csv (every recorded step of both runs) and
dilation_probe_provenance.json.
"""
import math
import os
import sys
import time

sys.path.insert(0, os.getcwd())  # yade -x: the package is found from the repository root

import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402

from yade_scripts.bolts.interface import InterfaceParameters  # noqa: E402
from yade_scripts.bolts.interface_shear import InterfaceShearTest, run_interface_shear  # noqa: E402
from yade_scripts.common.atomic_write import write_csv, write_json  # noqa: E402
from yade_scripts.common.provenance import REPO, provenance  # noqa: E402

OUT = REPO / "results" / "interface"
DILATION_ANGLE_DEG = 5.0
SLIP_LIMITS_M = (0.25, 0.0)


def run(slip_limit_m: float) -> pd.DataFrame:
    interface = InterfaceParameters(2e8, 9e7, 0.83, 2e5, dilation_angle_deg=DILATION_ANGLE_DEG,
                                    dilation_slip_limit_m=slip_limit_m)
    test = InterfaceShearTest(mean_diameter_m=0.375, seed=1, interface=interface)
    c = run_interface_shear(test)["curve"]
    u, tau = c["platen_disp_m"], c["boundary_shear_stress_Pa"]
    elastic = u[np.argmax(tau >= 0.95 * test.expected_peak_Pa)]
    slip = u - elastic
    tan_psi = math.tan(math.radians(DILATION_ANGLE_DEG))
    if slip_limit_m > 0:  # the ridden rib: up to s_d, down to 2 s_d, then flat
        s = np.clip(slip, 0.0, None)
        opening = tan_psi * np.where(s <= slip_limit_m, s, np.clip(2 * slip_limit_m - s, 0, None))
    else:
        opening = tan_psi * np.clip(slip, 0.0, None)
    return pd.DataFrame({"slip_limit_m": slip_limit_m, "slip_m": slip,
                         "platen_rise_m": c["platen_normal_disp_m"], "tan_psi_opening_m": opening,
                         "boundary_shear_over_expected": tau / test.expected_peak_Pa,
                         "interface_contacts": c["contacts"],
                         "contact_length_over_width": c["contact_length_over_width"]})


def main():
    started = time.time()
    table = pd.concat([run(s_d) for s_d in SLIP_LIMITS_M], ignore_index=True)
    write_csv(OUT / "dilation_probe.csv", table)
    write_json(OUT / "dilation_probe_provenance.json", provenance(
        {"dilation_angle_deg": DILATION_ANGLE_DEG, "slip_limits_m": list(SLIP_LIMITS_M),
         "mean_diameter_m": 0.375}, seed=1, wall_time_s=time.time() - started))
    for s_d, t in table.groupby("slip_limit_m", sort=False):
        print(f"s_d {s_d} m: {summary(t)}", flush=True)


def summary(t: pd.DataFrame) -> str:
    """The largest rise, where the first interface contact ended, and how far the rise
    strayed from tan(psi) s before that (mm)."""
    top = t.platen_rise_m.idxmax()
    out = (f"largest rise {1e3 * t.platen_rise_m[top]:.2f} mm at slip {t.slip_m[top]:.3f} m "
           f"(tan psi opening there {1e3 * t.tan_psi_opening_m[top]:.2f} mm)")
    lost = t[(t.interface_contacts < t.interface_contacts.iloc[0]) & (t.slip_m > 0)]
    held = t[(t.slip_m > 0) & (t.slip_m < (lost.slip_m.iloc[0] if len(lost) else np.inf))]
    gap = (held.platen_rise_m - held.tan_psi_opening_m) * 1e3
    out += f"; rise - tan psi opening {gap.min():.2f} to {gap.max():.2f} mm while every contact held"
    if len(lost):
        first = lost.iloc[0]
        out += (f"; the first contact ended at slip {first.slip_m:.3f} m, opening "
                f"{1e3 * first.tan_psi_opening_m:.2f} mm; fewest contacts "
                f"{int(t.interface_contacts.min())} of {int(t.interface_contacts.iloc[0])}")
    return out


if __name__ == "__main__":
    main()
