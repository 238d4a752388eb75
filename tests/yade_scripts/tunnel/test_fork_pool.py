"""The pool that builds a shared state once per group and forks a child per case
(yade_scripts/tunnel/fork_pool.py): each case runs once, from its group's state, never more
processes computing than asked (the build counts), a failing case does not stop the rest
and writes nothing, and the parent's own state is untouched by its children."""
import json
import os
import time

import pytest

from yade_scripts.tunnel.fork_pool import group_items, run_pool

BUILD_S = 0.15
RUN_S = 0.3


def _spans(path):
    """[(kind, name, start, end)] that the parent and children wrote to path."""
    return [tuple(json.loads(line)) for line in path.read_text().splitlines()]


def _note(path, kind, name, t0):
    with open(path, "a") as f:   # one short line per write: whole lines under O_APPEND
        f.write(json.dumps([kind, name, t0, time.time()]) + "\n")


def _pool(tmp_path, items, jobs, fail=()):
    spans, out = tmp_path / "spans.jsonl", tmp_path / "out"
    out.mkdir()
    state = {"value": None}

    def build(key, members):
        t0 = time.time()
        time.sleep(BUILD_S)
        state["value"] = f"state of {key}"
        _note(spans, "build", key, t0)
        return state["value"]

    def run(item, built):
        t0 = time.time()
        state["value"] = "changed by a child"       # the child's copy only
        time.sleep(RUN_S)
        if item in fail:
            raise RuntimeError(f"case {item} fails")
        (out / item).write_text(built)
        _note(spans, "run", item, t0)

    groups = group_items(items, key=lambda s: s.split("-")[0])
    report = run_pool(groups, build, run, jobs=jobs, log_dir=tmp_path, echo=lambda *_: None)
    return report, _spans(spans), out, state


def _most_at_once(spans):
    events = sorted([(s, 1) for _, _, s, _ in spans] + [(e, -1) for _, _, _, e in spans],
                    key=lambda x: (x[0], x[1]))
    now = most = 0
    for _, step in events:
        now += step
        most = max(most, now)
    return most


def test_each_case_runs_once_from_its_groups_state(tmp_path):
    items = ["s1-a", "s1-b", "s2-a", "s1-c", "s2-b"]
    report, spans, out, state = _pool(tmp_path, items, jobs=2)
    assert not report.failed
    assert sorted(o.label for o in report.outcomes) == sorted(items)
    builds = [name for kind, name, *_ in spans if kind == "build"]
    assert builds == ["s1", "s2"]                    # one build per group, in order
    for item in items:
        assert (out / item).read_text() == f"state of {item.split('-')[0]}"
    assert state["value"] == "state of s2"          # children did not change the parent


def test_never_more_processes_than_jobs(tmp_path):
    items = [f"s{g}-{i}" for g in (1, 2) for i in range(3)]
    for jobs in (1, 2):
        sub = tmp_path / f"jobs{jobs}"
        sub.mkdir()
        report, spans, _, _ = _pool(sub, items, jobs=jobs)
        assert _most_at_once(spans) <= jobs
        # and the pool used what it was given: with 2 jobs, two cases ran side by side
        assert _most_at_once(spans) == jobs
        assert len(report.outcomes) == len(items)


def test_a_failing_case_is_reported_and_the_rest_go_on(tmp_path):
    items = ["s1-a", "s1-b", "s1-c"]
    report, _, out, _ = _pool(tmp_path, items, jobs=2, fail=("s1-b",))
    assert [o.label for o in report.failed] == ["s1-b"]
    assert report.failed[0].status != 0
    assert "case s1-b fails" in open(report.failed[0].log).read()
    assert not (out / "s1-b").exists()
    assert (out / "s1-a").exists() and (out / "s1-c").exists()


def test_jobs_below_one_is_refused_before_anything_runs(tmp_path):
    calls = []
    with pytest.raises(ValueError, match="jobs"):
        run_pool([("s1", ["a"])], lambda k, m: calls.append("build"),
                 lambda i, b: calls.append("run"), jobs=0, log_dir=tmp_path)
    assert calls == [] and os.listdir(tmp_path) == []
