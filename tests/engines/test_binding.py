"""The pybind11 binding of the PIM law: arrays in and out, errors as ValueError."""
import numpy as np
import pytest

from yade_scripts import _pim


def make_system(corrections=None, thickness=0.5):
    params = _pim.InterfaceParameters(2e8, 9e7, 0.83, 1e4)
    return _pim.InterfaceSystem(params, corrections or _pim.Corrections(), thickness)


def random_scene(seed=0, n=40):
    rng = np.random.default_rng(seed)
    nodes = np.column_stack([np.linspace(0.15, 9.85, 33), np.zeros(33)])
    x = rng.uniform(0, 10, n)
    side = rng.choice([-1.0, 1.0], n)
    radius = rng.uniform(0.15, 0.35, n)
    y = side * (0.15 + radius - rng.uniform(0.01, 0.1, n))
    return nodes, np.arange(n), np.column_stack([x, y]), radius


def test_forces_balance_over_a_step_of_loading():
    system = make_system()
    system.add_bolt(0.15, 33)
    nodes, ids, pos, radius = random_scene()
    pairs = np.zeros(len(ids), np.int64), np.arange(len(ids))
    system.step(nodes, ids, pos, radius, np.zeros(len(ids)), *pairs)
    pos2 = pos.copy()
    pos2[:, 1] -= np.sign(pos[:, 1]) * 1e-4   # press both faces
    pos2[:, 0] += 2e-5                         # and shear
    f_rock, t_rock, f_node = system.step(nodes, ids, pos2, radius, np.zeros(len(ids)), *pairs)
    total = f_rock.sum(0) + f_node.sum(0)
    scale = np.abs(f_rock).sum()
    assert scale > 0
    assert np.abs(total).max() <= 1e-12 * scale
    # Moment about the origin: rock forces, rock torques and node forces.
    moment = (np.cross(pos2, f_rock).sum() + t_rock.sum() + np.cross(nodes, f_node).sum())
    assert abs(moment) <= 1e-10 * scale * 10.0
    contacts = system.contacts()
    assert set(np.unique(contacts["side"])) == {-1, 1}
    assert np.all(contacts["normal_force_N"] >= 0.0)


def test_bad_parameters_raise_value_error_with_name_and_unit():
    with pytest.raises(ValueError, match="shear_stiffness.*N/m\\^3"):
        _pim.InterfaceParameters(2e8, 0.0, 0.5, 0.0)
    with pytest.raises(ValueError, match="friction_coefficient"):
        _pim.InterfaceParameters(2e8, 1e8, -0.1, 0.0)
    with pytest.raises(ValueError, match="cohesion.*Pa"):
        _pim.InterfaceParameters(2e8, 1e8, 0.5, float("nan"))
    with pytest.raises(ValueError, match="slab_thickness.*m"):
        make_system(thickness=0.0)


def test_wrong_array_shapes_are_rejected():
    system = make_system()
    system.add_bolt(0.15, 33)
    nodes, ids, pos, radius = random_scene()
    with pytest.raises(ValueError, match="node positions"):
        system.step(nodes[:-1], ids, pos, radius, np.zeros(len(ids)),
                    np.zeros(1, np.int64), np.zeros(1, np.int64))


def test_non_finite_positions_raise_before_the_step():
    system = make_system()
    system.add_bolt(0.15, 33)
    nodes, ids, pos, radius = random_scene()
    pairs = np.zeros(len(ids), np.int64), np.arange(len(ids))
    bad = pos.copy()
    bad[3, 0] = np.nan
    with pytest.raises(ValueError, match="rock particle 3.*position"):
        system.step(nodes, ids, bad, radius, np.zeros(len(ids)), *pairs)
    nodes_bad = nodes.copy()
    nodes_bad[0, 1] = np.inf
    with pytest.raises(ValueError, match="bolt node position"):
        system.step(nodes_bad, ids, pos, radius, np.zeros(len(ids)), *pairs)
    assert len(system.contacts()["rock_id"]) == 0   # nothing was created
