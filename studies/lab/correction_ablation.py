"""Each PIM correction's effect on the lab tests (issue 11 item 5).

Why these cases. The interface ablation (studies/bolts/ablation.py) found no measurable
effect of shear force compensation, so the lab tests were where it could act: in the
direct shear test the bolt bends across the joint and presses into rock it did not touch
before, while most of the interface still sticks. It did not act there either (no change
in the pull-out, +0.44% on the shear's peak against a time-step noise of 0.77%, commit
c616fc4), and it is no longer a correction (engines/include/pim/corrections.hpp says
why). The five that remain are ablated here.

Method. The fitted base case of each test (data/fitted/<test>.json; packing seed 1, the
study settings of studies/lab/pullout.py and shear.py), run with all five corrections on
(``none`` off), with each correction alone off (the others on), and with all on at a 10%
smaller time step (timestep_safety x0.9: a perturbation with no physical content, the
noise floor). Read from the boundary: the peak (kN per m of thickness) and the
displacement at the peak. A correction's effect on a test counts as measurable where the
change of the peak or of its displacement exceeds MEASURABLE_FLOOR and twice the noise
floor's change. The fitted values are kept (not refitted): the question is what each
correction does to the answer the package gives.

Run:     yade-double -n -j1 -x studies/lab/correction_ablation.py run TEST OFF
         (TEST pullout or shear; OFF none, a correction's name, or timestep_0.9)
collect: yade-double -n -j1 -x studies/lab/correction_ablation.py collect
`make lab-ablation` runs the stale ones and collects.
Writes results/lab/ablation/<test>_<off>.{json,csv} (the lab's run format) and
results/lab/correction_ablation.csv (test, corrections_off, peak_kN_per_m,
disp_at_peak_mm, peak_change, disp_change, noise_peak_change, noise_disp_change,
measurable, failure_mode, revision).
"""
import dataclasses
import os
import sys

sys.path.insert(0, os.getcwd())  # yade -x: the package is found from the repository root

import pandas as pd  # noqa: E402

from yade_scripts.bolts.interface import Corrections  # noqa: E402
from yade_scripts.common.atomic_write import write_csv  # noqa: E402
from yade_scripts.common.provenance import REPO  # noqa: E402
from yade_scripts.lab import cases  # noqa: E402

OUT = REPO / "results" / "lab" / "ablation"
TABLE = REPO / "results" / "lab" / "correction_ablation.csv"
CORRECTIONS = tuple(f.name for f in dataclasses.fields(Corrections))
NOISE = "timestep_0.9"
VARIANTS = ("none",) + CORRECTIONS + (NOISE,)
MEASURABLE_FLOOR = 0.005
"""Smallest relative change of the peak or its displacement that counts (-)."""


def variant_case(test: str, off: str):
    """The fitted base case of ``test`` with correction ``off`` switched off ('none': all
    on; NOISE: all on at 0.9 times the time-step safety factor)."""
    if test not in cases.TESTS:
        raise ValueError(f"test must be one of {cases.TESTS}, got {test!r}")
    if off not in VARIANTS:
        raise ValueError(f"correction off must be one of {VARIANTS}, got {off!r}")
    case = cases.base_case(test)
    if off == NOISE:
        return case.replace(timestep_safety=0.9 * case.timestep_safety)
    if off == "none":
        return case
    return case.replace(corrections=dataclasses.replace(case.corrections, **{off: False}))


def run_one(test: str, off: str):
    case = variant_case(test, off)
    result = cases.run(case)
    cases.save_run(OUT, f"{test}_{off}", case, result)
    print(test, off, cases.measured(result), result.failure_mode, flush=True)


def changes(rows: pd.DataFrame) -> pd.DataFrame:
    """Relative changes against the all-on run of the same test, and the measurable flag
    (module docstring). rows: test, corrections_off, peak_kN_per_m, disp_at_peak_mm."""
    out = []
    for test, group in rows.groupby("test", sort=False):
        g = group.set_index("corrections_off")
        if "none" not in g.index:
            continue
        on = g.loc["none"]
        noise = g.loc[NOISE] if NOISE in g.index else None
        noise_peak = abs(noise.peak_kN_per_m / on.peak_kN_per_m - 1) if noise is not None \
            else float("nan")
        noise_disp = abs(noise.disp_at_peak_mm / on.disp_at_peak_mm - 1) if noise is not None \
            else float("nan")
        for off, r in g.iterrows():
            dp = r.peak_kN_per_m / on.peak_kN_per_m - 1
            dd = r.disp_at_peak_mm / on.disp_at_peak_mm - 1
            floor_p = max(MEASURABLE_FLOOR, 2 * noise_peak) if noise is not None else float("nan")
            floor_d = max(MEASURABLE_FLOOR, 2 * noise_disp) if noise is not None else float("nan")
            measurable = (off not in ("none", NOISE) and noise is not None
                          and (abs(dp) > floor_p or abs(dd) > floor_d))
            out.append(dict(r.to_dict(), test=test, corrections_off=off, peak_change=dp,
                            disp_change=dd, noise_peak_change=noise_peak,
                            noise_disp_change=noise_disp, measurable=bool(measurable)))
    return pd.DataFrame(out)


def collect():
    rows = []
    for test in cases.TESTS:
        for off in VARIANTS:
            if not (OUT / f"{test}_{off}.json").exists():
                continue
            data, _ = cases.read_run(OUT, f"{test}_{off}")
            s = data["summary"]
            rows.append({"test": test, "corrections_off": off,
                         "peak_kN_per_m": s["peak_kN_per_m"],
                         "disp_at_peak_mm": s["disp_at_peak_mm"],
                         "failure_mode": s["failure_mode"],
                         "revision": data["git_revision"][:12]})
    if not rows:
        raise FileNotFoundError(f"no runs in {OUT}: run `correction_ablation.py run TEST OFF`")
    table = changes(pd.DataFrame(rows))
    cols = ["test", "corrections_off", "peak_kN_per_m", "disp_at_peak_mm", "peak_change",
            "disp_change", "noise_peak_change", "noise_disp_change", "measurable",
            "failure_mode", "revision"]
    write_csv(TABLE, table[cols])
    print(table[cols].to_string(index=False))


def main(argv):
    if argv[:1] == ["run"] and len(argv) == 3:
        run_one(argv[1], argv[2])
    elif argv[:1] == ["collect"]:
        collect()
    else:
        raise SystemExit(__doc__)


if __name__ == "__main__":
    main(sys.argv[1:])
