"""Laboratory tests run side by side, one YADE process each.

YADE holds one scene per process, and on two cores two one-thread runs side by side do
more than one two-thread run (../shared/notes/yade-facts.md). ``run_tests`` therefore runs
each test (packing spec, CPM parameters, loading) in its own ``yade-double -n -j1``
process, at most ``processes`` at a time, and returns the results in the order given. The
tests are deterministic, so the results are those of ``labtests.run_test`` in this
process (``processes=1`` runs them here, in turn).

Worker protocol: ``yade-double -n -j1 -x parallel_tests.py JOB.pickle RESULT.pickle``; the
job is a pickled (SpecimenSpec, CpmParams, LoadingSpec), the result a pickled TestResult.
A worker that fails raises ``RuntimeError`` here with the end of its log.
"""
from __future__ import annotations

import os
import pickle
import subprocess
import sys
import tempfile
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

WORKER = Path(__file__).resolve()
REPO = WORKER.parents[2]


def _run_in_process(job):
    from . import labtests
    from .specimen import generate_packing
    spec, cpm, loading = job
    return labtests.run_test(generate_packing(spec), cpm, loading)


def _run_in_worker(job, directory: Path, index: int):
    job_path, out_path = directory / f"job{index}.pickle", directory / f"result{index}.pickle"
    log_path = directory / f"log{index}.txt"
    job_path.write_bytes(pickle.dumps(job))
    env = dict(os.environ, OMP_NUM_THREADS="1",
               PYTHONPATH=os.pathsep.join([str(REPO), os.environ.get("PYTHONPATH", "")]))
    with open(log_path, "w") as log:
        code = subprocess.run(["yade-double", "-n", "-j1", "-x", str(WORKER), str(job_path),
                               str(out_path)], cwd=REPO, env=env, stdout=log,
                              stderr=subprocess.STDOUT).returncode
    if code != 0 or not out_path.exists():
        tail = log_path.read_text()[-2000:]
        raise RuntimeError(f"laboratory test worker {index} failed (exit {code}):\n{tail}")
    return pickle.loads(out_path.read_bytes())


def run_tests(jobs, processes: int = 2) -> list:
    """Run [(SpecimenSpec, CpmParams, LoadingSpec), ...]; results in the same order."""
    jobs = list(jobs)
    if processes <= 1 or len(jobs) <= 1:
        return [_run_in_process(j) for j in jobs]
    # Packings are generated here first, once, so that workers only read the cache.
    from .specimen import generate_packing
    for spec in {j[0] for j in jobs}:
        generate_packing(spec)
    with tempfile.TemporaryDirectory(prefix="labtests-") as tmp:
        with ThreadPoolExecutor(max_workers=processes) as pool:
            futures = [pool.submit(_run_in_worker, j, Path(tmp), k) for k, j in enumerate(jobs)]
            return [f.result() for f in futures]


if __name__ == "__main__" and len(sys.argv) == 3 and sys.argv[1].endswith(".pickle"):
    sys.path.insert(0, str(REPO))
    from yade_scripts.rock.parallel_tests import _run_in_process as run  # noqa: E402
    job = pickle.loads(Path(sys.argv[1]).read_bytes())
    result = run(job)
    tmp_out = sys.argv[2] + ".tmp"
    Path(tmp_out).write_bytes(pickle.dumps(result))
    os.replace(tmp_out, sys.argv[2])
