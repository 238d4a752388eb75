"""Specimen packings and bonded rock: validation, reproducibility, density, rest state."""
import numpy as np
import pytest

from yade_scripts.rock import specimen
from yade_scripts.rock.specimen import SpecimenSpec, generate_packing

SMALL = dict(width_m=0.1, height_m=0.05, mean_diameter_m=0.004, size_ratio=1.66, seed=3)


@pytest.fixture(autouse=True)
def private_cache(tmp_path, monkeypatch):
    monkeypatch.setenv("ROCKBOLT_CACHE", str(tmp_path / "cache"))


@pytest.mark.parametrize("change, words", [
    (dict(width_m=0.0), "width_m"),
    (dict(height_m=-1.0), "height_m"),
    (dict(mean_diameter_m=float("nan")), "mean_diameter_m"),
    (dict(size_ratio=0.9), "size_ratio"),
    (dict(seed=-1), "seed"),
    (dict(seed=1.5), "seed"),
    (dict(mean_diameter_m=0.011), "particles across"),
    (dict(target_area_fraction=0.95), "target_area_fraction"),
])
def test_bad_inputs_raise_before_anything_runs(change, words):
    with pytest.raises(ValueError, match=words):
        SpecimenSpec(**dict(SMALL, **change))


def test_packing_is_dense_inside_and_without_floaters():
    p = generate_packing(SpecimenSpec(**SMALL))
    s = p.spec
    assert 0.80 <= p.area_fraction <= 0.87
    assert np.all(p.centres_m[:, 0] - p.radii_m >= -1e-12)
    assert np.all(p.centres_m[:, 0] + p.radii_m <= s.width_m + 1e-12)
    assert np.all(p.centres_m[:, 1] - p.radii_m >= -1e-12)
    assert np.all(p.centres_m[:, 1] + p.radii_m <= s.height_m + 1e-12)
    assert p.coordination().min() >= 2
    # Radii honour the size distribution and the mean diameter (sampling tolerance).
    assert p.radii_m.min() >= s.r_min_m and p.radii_m.max() <= s.r_max_m
    assert abs(p.mean_diameter_m / s.mean_diameter_m - 1) < 0.03
    assert p.mean_overlap_ratio <= s.overlap_tolerance


def test_same_seed_same_packing_other_seed_other_packing():
    a = generate_packing(SpecimenSpec(**SMALL), use_cache=False)
    b = generate_packing(SpecimenSpec(**SMALL), use_cache=False)
    c = generate_packing(SpecimenSpec(**dict(SMALL, seed=4)), use_cache=False)
    assert np.array_equal(a.centres_m, b.centres_m) and np.array_equal(a.radii_m, b.radii_m)
    assert a.radii_m.size != c.radii_m.size or not np.allclose(a.centres_m, c.centres_m)


def test_cache_is_keyed_by_every_input(tmp_path):
    spec = SpecimenSpec(**SMALL)
    keys = {spec.key()}
    for change in (dict(width_m=0.11), dict(seed=4), dict(size_ratio=1.5),
                   dict(target_area_fraction=0.83), dict(bond_gap_ratio=0.03)):
        keys.add(SpecimenSpec(**dict(SMALL, **change)).key())
    assert len(keys) == 6
    first = generate_packing(spec)
    files = list((specimen.cache_dir() / "packings").glob("*.npz"))
    assert [f.stem for f in files] == [spec.key()]
    again = generate_packing(spec)
    assert np.array_equal(first.centres_m, again.centres_m)


def test_bonded_block_is_at_rest():
    """Bonding a packing with overlaps must leave no force and no motion (CPM refPD)."""
    from yade import O
    from yade_scripts.rock import bonding as rock
    from yade_scripts.common import scene
    from yade_scripts.rock.materials import CpmParams
    p = generate_packing(SpecimenSpec(**SMALL))
    cpm = CpmParams(young_Pa=30e9, ks_over_kn=0.2, friction_angle_deg=38.7, sigma_t_Pa=3e6,
                    eps_crack_onset=1e-4, rel_ductility=30, density_kg_m3=2400)
    O.reset()
    ids = rock.add_bonded_rock(p, cpm)
    O.engines = scene.planar_engines(interaction_radius_factor=rock.bonding_radius_factor(p))
    n_bonds = rock.bond_and_set_timestep()["bonds"]
    # Same neighbourhood as the generator's: as many bonds as its neighbour pairs.
    assert n_bonds == len(p.neighbour_pairs())
    before = np.array([O.bodies[i].state.pos for i in ids])
    O.run(300, True)
    after = np.array([O.bodies[i].state.pos for i in ids])
    assert np.abs(after - before).max() < 1e-9 * p.mean_diameter_m
    assert np.all(np.abs(after[:, 2]) == 0.0)
    O.reset()


def test_specimen_size_summary_picks_widths_by_both_rules():
    """studies/rock/specimen_size.py: the 2% rule and the standard-error rule, on rows whose
    mean UCS converges from below with a seed scatter of +-1 MPa."""
    from yade_scripts.rock.specimen_size import size_summary
    means = {10: 30e6, 20: 38e6, 30: 39.5e6, 60: 40e6}
    rows = [dict(width_particles=w, ucs_Pa=m + d) for w, m in means.items()
            for d in (-1e6, 0.0, 1e6)]
    s = size_summary(rows, list(means))
    assert s["reference_width"] == 60
    assert s["chosen_width_particles"] == 30          # 39.5 within 2% of 40, 38 is not
    assert s["width_within_standard_error"] == 30     # se 0.577 MPa each: 0.816 combined
    assert s["rel_diff_to_largest"]["10"] == pytest.approx(-0.25)
    assert s["standard_error_ucs_Pa"]["20"] == pytest.approx(1e6 / 3 ** 0.5)


def test_same_packing_without_simd_and_with_another_blas_kernel(tmp_path):
    """The generator's arithmetic does not depend on the CPU: numpy's SIMD dispatch off
    and OpenBLAS's kernel of another CPU family give the same bits (what another x86-64
    machine would run)."""
    import os
    import subprocess
    import sys
    code = ("import sys; sys.path.insert(0, %r)\n"
            "from yade_scripts.rock.specimen import SpecimenSpec, generate_packing\n"
            "p = generate_packing(SpecimenSpec(**%r), use_cache=False)\n"
            "print(p.content_hash(), p.count)\n") % (os.getcwd(), SMALL)
    here = generate_packing(SpecimenSpec(**SMALL), use_cache=False)
    env = dict(os.environ, NPY_DISABLE_CPU_FEATURES="AVX512F AVX512CD AVX512_SKX AVX512_CLX "
               "AVX512_CNL AVX512_ICL AVX2 FMA3 F16C AVX", OPENBLAS_CORETYPE="Haswell")
    out = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True,
                         check=True).stdout.split()
    assert out == [here.content_hash(), str(here.count)]


def test_a_packing_that_does_not_come_to_rest_is_an_error():
    with pytest.raises(specimen.PackingNotConverged, match="max_iterations"):
        generate_packing(SpecimenSpec(**dict(SMALL, max_iterations=50)), use_cache=False)
