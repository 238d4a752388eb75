"""Laboratory tests: read-outs on synthetic curves, and physics of small YADE specimens."""
import math

import numpy as np
import pytest

from yade_scripts.rock import labtests
from yade_scripts.rock.labtests import LoadingSpec
from yade_scripts.rock.materials import CpmParams
from yade_scripts.rock.specimen import SpecimenSpec, generate_packing

CPM = CpmParams(young_Pa=30e9, ks_over_kn=0.2, friction_angle_deg=38.7, sigma_t_Pa=3e6,
                eps_crack_onset=1e-4, rel_ductility=30, density_kg_m3=2400)


@pytest.fixture(autouse=True)
def private_cache(tmp_path, monkeypatch):
    monkeypatch.setenv("ROCKBOLT_CACHE", str(tmp_path / "cache"))


def test_mohr_coulomb_fit_recovers_c_and_phi():
    c, phi = 1e5, 35.0
    ucs = labtests.ucs_from_mohr_coulomb(c, phi)
    # UCS = 2 c cos(phi) / (1 - sin(phi)) = 384 kPa for the tunnel rock's targets.
    assert ucs == pytest.approx(384.2e3, rel=1e-3)
    k = (1 + math.sin(math.radians(phi))) / (1 - math.sin(math.radians(phi)))
    s3 = np.array([0.0, 1e5, 3e5])
    c_fit, phi_fit = labtests.mohr_coulomb_fit(s3, ucs + k * s3)
    assert c_fit == pytest.approx(c, rel=1e-9) and phi_fit == pytest.approx(phi, rel=1e-9)


def test_modulus_and_poisson_read_at_half_peak():
    eps = np.linspace(0, 1e-3, 101)
    sig = 30e9 * eps - 1e13 * eps ** 2          # softening curve, peak at its end
    e50, nu = labtests._modulus_and_poisson(eps, sig, 0.25 * eps)
    # Tangent at the strain where stress is half the peak.
    e_half = eps[np.argmin(abs(sig - 0.5 * sig[-1]))]
    assert e50 == pytest.approx(30e9 - 2e13 * e_half, rel=0.02)
    assert nu == pytest.approx(0.25)


@pytest.mark.parametrize("bad, words", [
    (dict(kind="shear"), "kind"), (dict(strain_per_step=0.0), "strain_per_step"),
    (dict(kind="tension", confining_stress_Pa=1e6), "tension"),
    (dict(stop_fraction=1.2), "stop_fraction"),
])
def test_bad_loading_raises(bad, words):
    with pytest.raises(ValueError, match=words):
        LoadingSpec(**bad)


@pytest.fixture(scope="module")
def block():
    import os, tempfile
    os.environ.setdefault("ROCKBOLT_CACHE", tempfile.mkdtemp())
    return generate_packing(SpecimenSpec(0.04, 0.08, 0.004, 1.66, seed=2))


def test_compression_tension_and_confinement_physics(block):
    """Small specimen: compressive > tensile strength; confinement raises the peak;
    the modulus is the same in tension and compression (same elastic bonds)."""
    loading = LoadingSpec(strain_per_step=1e-7, max_strain=4e-3)
    ucs = labtests.run_test(block, CPM, loading)
    ten = labtests.run_test(block, CPM, loading.replace(kind="tension"))
    conf = labtests.run_test(block, CPM, loading.replace(
        confining_stress_Pa=0.3 * ucs.peak_stress_Pa, expected_peak_strain=ucs.strain_at_peak))
    assert ucs.peak_stress_Pa > 2.0 * ten.peak_stress_Pa > 0
    assert conf.peak_stress_Pa > 1.2 * ucs.peak_stress_Pa
    assert ten.youngs_modulus_Pa == pytest.approx(ucs.youngs_modulus_Pa, rel=0.15)
    assert 0 < ucs.poissons_ratio < 1
    # The curve has a peak and softens after it (the test stopped post-peak).
    assert ucs.stress_axial_Pa[-1] < 0.85 * ucs.peak_stress_Pa
    assert ucs.particles == block.count and ucs.contacts >= block.count


def test_elastic_modulus_scales_with_contact_young(block):
    """E50 is proportional to CpmMat.young when the contact tensile strength
    young * eps_crack_onset is kept (CPM is then homogeneous in strain)."""
    loading = LoadingSpec(strain_per_step=1e-7, max_strain=4e-3)
    a = labtests.run_test(block, CPM, loading)
    b = labtests.run_test(block, CPM.replace(young_Pa=60e9, eps_crack_onset=0.5e-4),
                          loading.replace(strain_per_step=0.5e-7))
    assert b.youngs_modulus_Pa / a.youngs_modulus_Pa == pytest.approx(2.0, rel=0.03)
    assert b.peak_stress_Pa == pytest.approx(a.peak_stress_Pa, rel=0.03)


def test_quasi_static_peak_ignores_a_one_record_transient():
    """A one-record spike (the platen force ringing after a sudden slip) is not strength:
    the window-averaged peak is that of the smooth curve; window 0 is the raw peak."""
    eps = np.linspace(0, 4e-3, 801)
    sig = 1e6 * np.minimum(eps / 2e-3, 1.0)      # plateau at 1 MPa from 2e-3
    spiky = sig.copy()
    spiky[700] = 1.2e6
    k, peak = labtests.quasi_static_peak(eps, spiky, 0.02 * 2e-3)
    assert peak == pytest.approx(1e6, rel=0.03)
    assert labtests.quasi_static_peak(eps, spiky, 0.0) == (700, pytest.approx(1.2e6))
    # A smooth curve's peak is unchanged by the window.
    assert labtests.quasi_static_peak(eps, sig, 0.02 * 2e-3)[1] == pytest.approx(1e6, rel=1e-3)
    with pytest.raises(ValueError, match="window_strain"):
        labtests.quasi_static_peak(eps, sig, -1.0)
    with pytest.raises(ValueError, match="peak_window"):
        LoadingSpec(peak_window=0.7)


def test_mean_rate_check_reports_the_mean_and_the_worst_packing(monkeypatch):
    """Two packings whose peaks move by -4% and +1% at half the rate: the mean moves by
    1.5%, the worst single packing by 4%; given bases are not rerun."""
    calls = []
    change = {"a": -0.04, "b": 0.01}

    def fake_run_test(packing, cpm, loading):
        calls.append(packing)
        half = loading.strain_per_step < 1e-6
        peak = 1e6 * (1 + (change[packing] if half else 0.0))
        return type("R", (), dict(peak_stress_Pa=peak, wall_s=1.0))()

    monkeypatch.setattr(labtests, "run_test", fake_run_test)
    loading = LoadingSpec(strain_per_step=1.5e-6)
    c = labtests.mean_rate_check(["a", "b"], None, loading)
    assert c["rel_change"] == pytest.approx(0.015)
    assert c["max_single_packing_change"] == pytest.approx(0.04)
    assert c["packings"] == 2 and len(calls) == 4
    labtests.mean_rate_check(["a"], None, loading, bases=[fake_run_test("a", None, loading)])
    assert len(calls) == 6  # one base made here, one half-rate run


def test_mohr_coulomb_fit_refuses_peaks_that_do_not_rise():
    with pytest.raises(ValueError, match="do not rise with the confinement"):
        labtests.mohr_coulomb_fit([0.0, 1e5, 2e5], [3e5, 3.1e5, 3.05e5])


def test_a_test_that_cannot_reach_its_end_stops_with_an_error(block, monkeypatch):
    """Every run is bounded: a test whose platens cannot move (their velocity vectors
    replaced by zero) ends at its step bound with an error, instead of running on."""
    import yade
    from yade import O
    zero = yade.Vector3(0, 0, 0)
    monkeypatch.setattr(yade, "Vector3", lambda *args: zero)
    with pytest.raises(RuntimeError, match="did not reach its end"):
        labtests.run_test(block, CPM, LoadingSpec(strain_per_step=1e-6, max_strain=2e-4))
    O.reset()
