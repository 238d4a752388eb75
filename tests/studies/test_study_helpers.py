"""The study scripts' own computations that their results rest on: the methods study's
pre-peak stiffness and Pareto front, the benchmark's bolt layouts."""
import importlib.util
import math
import sys
from pathlib import Path

import numpy as np
import pytest

REPO = Path(__file__).resolve().parents[2]


def _load(relative):
    spec = importlib.util.spec_from_file_location(Path(relative).stem, REPO / relative)
    module = importlib.util.module_from_spec(spec)
    sys.path.insert(0, str(REPO))
    spec.loader.exec_module(module)
    return module


@pytest.fixture(scope="module")
def methods_study():
    return _load("studies/methods/pullout_methods.py")


@pytest.fixture(scope="module")
def bench():
    return _load("studies/bolts/bench_coupling.py")


def test_prepeak_stiffness_is_the_slope_below_half_the_peak(methods_study):
    # Linear at 30 kN/mm to 60 kN, then softer to the peak at 100 kN, then falling.
    d = np.linspace(0.0, 8.0, 801)
    load = np.where(d <= 2.0, 30.0 * d, 60.0 + 10.0 * (d - 2.0))
    load = np.where(d <= 6.0, load, 100.0 - 20.0 * (d - 6.0))
    assert methods_study.prepeak_stiffness_kN_per_mm(d, load) == pytest.approx(30.0, rel=1e-9)


def test_prepeak_stiffness_needs_points_on_the_rising_branch(methods_study):
    d = np.array([0.0, 1.0, 2.0])
    assert math.isnan(methods_study.prepeak_stiffness_kN_per_mm(d, np.array([0.0, 100.0, 50.0])))


def test_pareto_front_keeps_only_points_no_other_beats(methods_study):
    points = [(1.0, 10.0), (2.0, 5.0), (3.0, 7.0), (4.0, 1.0), (0.5, 20.0)]
    assert methods_study._pareto_front(points) == [(0.5, 20.0), (1.0, 10.0), (2.0, 5.0),
                                                    (4.0, 1.0)]


@pytest.mark.parametrize("n", [13, 52, 208])
def test_grid_bolts_are_distinct_inside_and_clear_of_the_tunnel(bench, n):
    axes = bench.grid_axes(n)
    assert len(set(axes)) == n
    cx, cy = bench.CENTRE
    for (x0, y), (x1, y1) in axes:
        assert y1 == y and x1 - x0 == pytest.approx(bench.BOLT_LENGTH)
        assert 0.0 < x0 and x1 < bench.WIDTH and 0.0 < y < bench.DEPTH
        nearest = min(max(cx, x0), x1)
        assert math.hypot(nearest - cx, y - cy) > bench.TUNNEL_RADIUS + 2.0


def test_grid_refuses_more_bolts_than_it_holds(bench):
    with pytest.raises(ValueError, match="bolts"):
        bench.grid_axes(10_000)
