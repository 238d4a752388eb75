"""The wall's convergence read over stretches of wall (tunnel.wall): exact on a known
profile, blind to one detached grain, and not to a real local convergence."""
import numpy as np
import pytest

from yade_scripts.tunnel import wall

ANGLES = np.arange(0.0, 360.0, 6.0)  # 60 perimeter particles
D = 1.9


def elliptic(a_deg, crown=0.30, side=0.10):
    """A smooth wall profile: crown and invert converge more than the sidewalls."""
    t = np.radians(a_deg)
    return side + (crown - side) * np.sin(t) ** 2


def sector(centre):
    """The median of the smooth profile over the particles within 15 deg of centre."""
    near = np.abs((ANGLES - centre + 180.0) % 360.0 - 180.0) <= 15.0
    return float(np.median(elliptic(ANGLES[near])))


CROWN = sector(90.0)  # 78-102 deg: 0.2978 m, below the 0.30 m peak by the stretch's shape


def test_smooth_wall_reads_its_own_values():
    u = elliptic(ANGLES)
    r = wall.wall_convergence(ANGLES, u, np.zeros(len(u), bool), D)
    assert r["detached"] == 0
    assert 0.29 < CROWN < 0.30
    assert r["crown_wall_m"] == pytest.approx(CROWN, abs=1e-12)
    assert r["invert_wall_m"] == pytest.approx(CROWN, abs=1e-12)
    assert r["sidewall_wall_m"] == pytest.approx(sector(0.0), abs=1e-12)
    assert r["max_wall_inward_m"] == pytest.approx(CROWN, abs=1e-12)
    # The sectors at 84, 90 and 96 deg hold the same median: any of them is the maximum.
    assert min(abs(r["angle_of_max_deg"] - c) for c in (90.0, 270.0)) <= 6.0
    assert r["mean_wall_m"] == pytest.approx(np.mean(u))


def test_one_grain_dropped_into_the_opening_does_not_move_the_wall():
    u = elliptic(ANGLES)
    u[19] += 1.8  # 114 deg: a grain 1.8 m into the opening, still bonded to a neighbour
    r = wall.wall_convergence(ANGLES, u, np.zeros(len(u), bool), D)
    assert r["detached"] == 1
    assert r["max_wall_inward_m"] == pytest.approx(CROWN, abs=1e-12)
    # The particle maximum that measure reports would read the grain.
    assert u.max() > 2.0


def test_a_real_local_convergence_is_kept():
    """A stretch of the crown (five particles, 24 deg) moving 0.6 m more is the wall, not
    a grain: it is kept and read."""
    u = elliptic(ANGLES)
    crown = np.abs(ANGLES - 90.0) <= 12.0
    u[crown] += 0.6
    r = wall.wall_convergence(ANGLES, u, np.zeros(len(u), bool), D)
    assert r["detached"] == 0
    assert r["crown_wall_m"] == pytest.approx(CROWN + 0.6, abs=1e-12)
    assert r["max_wall_inward_m"] > 0.85


def test_fallen_particles_are_left_out_and_bad_input_refused():
    u = elliptic(ANGLES)
    fallen = np.zeros(len(u), bool)
    fallen[15] = True
    u[15] = 5.0
    assert wall.wall_convergence(ANGLES, u, fallen, D)["max_wall_inward_m"] == \
        pytest.approx(CROWN, abs=1e-12)
    with pytest.raises(ValueError, match="mean_diameter_m"):
        wall.detached(ANGLES, u, fallen, 0.0)
    with pytest.raises(ValueError, match="one value per particle"):
        wall.wall_convergence(ANGLES[:-1], u, fallen, D)


def test_geometric_wall_keeps_a_crushed_crown():
    # A crown of unbonded grains held 1.8 m in (the bolted basic case): without bonding
    # information it is the wall, and its convergence is read; a bond rule would drop it.
    a = np.arange(0.0, 360.0, 10.0)
    u = np.where(np.abs(a - 90.0) <= 30.0, 1.8, 0.3)
    w = wall.geometric_wall(a, u, 1.9)
    assert w["crown_wall_m"] == pytest.approx(1.8)
    assert w["max_wall_inward_m"] == pytest.approx(1.8)
    assert np.isnan(wall.wall_convergence(a, u, np.abs(a - 90.0) <= 30.0, 1.9)["crown_wall_m"])


def test_detached_does_not_depend_on_the_particles_order():
    """A block of three grains 2.1, 1.4 and 1.1 m into the opening, side by side: each is
    tested against the same wall (all but the fallen), in any order of the particles."""
    u = elliptic(ANGLES)
    block = [14, 15, 16]  # 84, 90, 96 deg
    u[block] += [2.1, 1.4, 1.1]
    fallen = np.zeros(len(u), bool)
    reference = wall.detached(ANGLES, u, fallen, D)
    # The grain 2.1 m in stands out of its stretch; its two neighbours, each beside it
    # and the 2.1 m grain, do not.
    assert reference[14] and reference.sum() == 1
    rng = np.random.default_rng(7)
    for _ in range(20):
        order = rng.permutation(len(u))
        got = wall.detached(ANGLES[order], u[order], fallen[order], D)
        assert np.array_equal(got, reference[order])
    reverse = np.arange(len(u))[::-1]
    assert np.array_equal(wall.detached(ANGLES[reverse], u[reverse], fallen, D),
                          reference[reverse])


def test_a_wall_with_no_particle_left_reads_nan():
    u = elliptic(ANGLES)
    r = wall.wall_convergence(ANGLES, u, np.ones(len(u), bool), D)
    assert r["detached"] == len(u)
    for key in ("max_wall_inward_m", "angle_of_max_deg", "crown_wall_m", "sidewall_wall_m",
                "invert_wall_m", "mean_wall_m"):
        assert np.isnan(r[key]), key
