"""Can a packing seed's ground be built once and shared by its cases? (issue 10, item 7:
the cost of a case)

Why. Every tunnel case builds its own ground (9,000 steps, 230-238 s beside another
case, about a quarter of a case), because Debian's YADE does not keep CPM's contact state
through ``O.save`` / ``O.load`` (``yade_scripts/tunnel/ground.py``). A process that forks
after building the ground hands its children the whole state in memory, CPM's included
(copy on write), so the issue's "one geostatic state per packing seed, reused by every
case" would hold without a file.

Method. The quick preset (``tunnel.presets``, the scene of ``make demo``), its unsupported
and bolted cases:
  * in process (the reference): each case builds its own ground, as ``run_case`` does;
  * forked: one process builds the ground once and forks one child per case, each child
    running its case from the inherited ground (``tunnel.ground.ground`` answered by the
    parent's ``Ground``, in the child only; no tunnel code changes), one child at a time,
    so the two ways are timed alike.
Compared: each case's summary, perimeter displacements, release curve and bolt records,
number for number (as JSON text, so NaN equals NaN), and the wall time of the ground and
of each case.

Run: yade-double -n -j1 -x studies/tunnel/fork_ground_probe.py   (make tunnel-fork-ground-probe)
Writes results/tunnel/fork_ground_probe.csv (one row per case and way) and
fork_ground_probe_provenance.json.
"""
import json
import os
import sys
import tempfile
import time

sys.path.insert(0, os.getcwd())  # yade -x: the package is found from the repository root

from yade_scripts.common.atomic_write import write_csv, write_json  # noqa: E402
from yade_scripts.common.progress import Progress  # noqa: E402
from yade_scripts.common.provenance import REPO, provenance  # noqa: E402
from yade_scripts.tunnel import ground as ground_stage  # noqa: E402
from yade_scripts.tunnel.presets import QUICK_BOLTS, quick_case  # noqa: E402
from yade_scripts.tunnel.run import run_case  # noqa: E402
from yade_scripts.tunnel.study import _jsonable  # noqa: E402

OUT = REPO / "results" / "tunnel"
CASES = {"unsupported": dict(bolts=None), "bolted": dict(bolts=QUICK_BOLTS)}


def measured(result) -> dict:
    """What a case measured, as JSON-able values (wall times left out: they differ)."""
    return _jsonable({"summary": result.summary, "perimeter": result.perimeter,
                      "release_curve": result.release_curve, "bolts": result.bolts})


def in_process(case) -> tuple:
    """(measured, ground wall s, case wall s after the ground) with the ground built here."""
    from yade import O
    O.reset()
    t0 = time.time()
    result = run_case(case, Progress(case.name))
    total = time.time() - t0
    ground_s = result.stages["ground"]["wall_s"]
    return measured(result), ground_s, total - ground_s


def forked(cases: dict) -> tuple:
    """Build the ground once, then run each case in a child forked from it.
    Returns ({label: (measured, case wall s)}, ground wall s)."""
    from yade import O
    O.reset()
    first = next(iter(cases.values()))
    t0 = time.time()
    built = ground_stage.ground(first, Progress("shared ground"))
    ground_s = time.time() - t0
    out = {}
    for label, case in cases.items():
        if ground_stage.ground_key(case) != built.record["key"]:
            raise ValueError(f"case {case.name} needs another ground than {first.name}")
        fd, path = tempfile.mkstemp(suffix=".json")
        os.close(fd)
        sys.stdout.flush()  # or the child repeats what the parent has buffered
        pid = os.fork()
        if pid == 0:  # the child: this case from the parent's ground, then exit
            code = 1
            try:
                ground_stage.ground = lambda _case, progress=None: built
                t1 = time.time()
                result = run_case(case, Progress(f"{case.name} (forked)"))
                with open(path, "w") as f:
                    json.dump({"measured": measured(result), "wall_s": time.time() - t1}, f)
                code = 0
            except BaseException:
                import traceback
                traceback.print_exc()
            finally:
                sys.stdout.flush()
                os._exit(code)
        _, status = os.waitpid(pid, 0)
        if status != 0:
            raise RuntimeError(f"the forked child of case {case.name} failed (status {status})")
        with open(path) as f:
            d = json.load(f)
        os.unlink(path)
        out[label] = (d["measured"], d["wall_s"])
    return out, ground_s


def main():
    started = time.time()
    cases = {label: quick_case(name=f"fork_probe_{label}", **ch) for label, ch in CASES.items()}
    reference = {label: in_process(case) for label, case in cases.items()}
    shared, shared_ground_s = forked(cases)
    rows = []
    for label in cases:
        ref, ref_ground_s, ref_case_s = reference[label]
        fork, fork_case_s = shared[label]
        same = {k: json.dumps(ref[k]) == json.dumps(fork[k]) for k in ref}
        rows.append({"case": label, "way": "in process", "ground_wall_s": ref_ground_s,
                     "case_wall_s": ref_case_s, "identical_to_in_process": True,
                     "crown_inward_m": ref["summary"]["crown_inward_m"],
                     "max_inward_m": ref["summary"]["max_inward_m"]})
        rows.append({"case": label, "way": "forked from one ground",
                     "ground_wall_s": shared_ground_s if label == next(iter(cases)) else 0.0,
                     "case_wall_s": fork_case_s, "identical_to_in_process": all(same.values()),
                     "crown_inward_m": fork["summary"]["crown_inward_m"],
                     "max_inward_m": fork["summary"]["max_inward_m"],
                     "differs_in": " ".join(k for k, v in same.items() if not v)})
    write_csv(OUT / "fork_ground_probe.csv", rows)
    write_json(OUT / "fork_ground_probe_provenance.json", provenance(
        {"preset": "yade_scripts/tunnel/presets.py", "cases": list(CASES)},
        seed=next(iter(cases.values())).geometry.seed, wall_time_s=time.time() - started))
    for r in rows:
        print(r, flush=True)


if __name__ == "__main__":
    main()
