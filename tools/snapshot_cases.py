"""A snapshot of the stored tunnel cases before a rerun replaces them: one row per case
file (results/tunnel/cases/*.json as committed), with what a rerun is compared on.

    python3 tools/snapshot_cases.py results/tunnel/before_rerun.csv
    python3 tools/snapshot_cases.py --at REV OUT.csv   (the case files as committed at REV)

Why: a rerun writes each case over its predecessor, and the README compares the two
(tools/readme_numbers.py, block tunnel_rerun). The wall is read by the code as it is
(``study.case_wall``), from each case's stored perimeter.
"""
import json
import sys
from pathlib import Path

import pandas as pd

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO))

from yade_scripts.common.atomic_write import write_csv  # noqa: E402
from yade_scripts.tunnel.readings import bolt_model, release_at  # noqa: E402
from yade_scripts.tunnel.study import CASES_DIR, case_wall  # noqa: E402


def case_row(data: dict) -> dict:
    w = case_wall(data)
    final = data["stages"]["support_and_release"]
    s = data["summary"]
    released = final.get("perimeter_grains_loosened")   # [id, lambda, step]; since d18c88e
    return {"case": data["name"], "git_revision": data.get("git_revision"),
            "bolt_model": bolt_model(data),
            **{f"crown_at_{lam:g}_m": release_at(data, lam)["crown_inward_m"]
               for lam in (0.6, 0.9, 1.0)},
            "mean_at_1_m": release_at(data, 1.0)["mean_inward_m"],
            "max_wall_inward_m": w["max_wall_inward_m"], "crown_wall_m": w["crown_wall_m"],
            "settled": w["settled"],
            "final_wall_speed_m_per_s": final.get("final_wall_speed_m_per_s", float("nan")),
            "max_bolt_force_N": s.get("max_bolt_force_N"),
            "fallen_particles": s.get("fallen_particles"), "cracks": s.get("cracks"),
            # Simulated time of the final stage (s): the budget is in time since bc543d6,
            # it was 20,000 steps before, at each case's time step.
            "final_stage_s": final.get("final_time_s", final["final_equilibrium_steps"]
                                       * data["stages"]["total"]["dt_s"]),
            "grains_released": (len(released) if released is not None else None),
            "grains_released_before_1": (";".join(f"{lam:.3g}" for _, lam, _ in released
                                                  if lam < 1.0) if released else ""),
            "wall_s": data["stages"]["total"]["wall_s"]}


def committed_cases(revision: str) -> list:
    """The case files of results/tunnel/cases as committed at ``revision`` (parsed)."""
    import subprocess
    rel = CASES_DIR.relative_to(REPO).as_posix()
    names = subprocess.run(["git", "ls-tree", "--name-only", f"{revision}:{rel}"], cwd=REPO,
                           capture_output=True, text=True, check=True).stdout.split()
    return [json.loads(subprocess.run(["git", "show", f"{revision}:{rel}/{n}"], cwd=REPO,
                                      capture_output=True, text=True, check=True).stdout)
            for n in sorted(names) if n.endswith(".json")]


def main(argv) -> int:
    if len(argv) == 3 and argv[0] == "--at":
        cases, argv = committed_cases(argv[1]), argv[2:]
    elif len(argv) == 1:
        cases = [json.loads(f.read_text()) for f in sorted(CASES_DIR.glob("*.json"))]
    else:
        raise SystemExit(__doc__)
    rows = [case_row(d) for d in cases]
    write_csv(Path(argv[0]), pd.DataFrame(rows))
    print(f"{argv[0]}: {len(rows)} cases")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
