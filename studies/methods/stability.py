"""Where each bolt method stops working (issue 12, item 3): the stability map.

Every probe starts from the method's back-analysed pull-out case (pullout_methods.fitted_case:
the PIM's data/fitted/pullout.json, the others' data/fitted/methods/pullout_<method>.json)
and changes one thing. Nothing is refitted.

Probes
1. timestep: the largest stable dt / dt_crit. dt_crit is the limit the package checks every
   scene against (common.guards.scene_timestep_limits_s, "combined": the P-wave step of
   every movable sphere with the method's interface springs). The probe block (PROBE_BLOCK:
   the pull-out block cut to 0.30 x 0.25 m, the same particles and bolt) is undamped, its
   head free, and every body of the bolt starts with the axial velocity V0_M_PER_S: an
   elastic pull-out oscillation of the bolt on the interface, far inside its elastic range.
   (A kick on the head alone puts energy in the fastest modes, where the contact geometry's
   nonlinearity makes the energy read scatter by 5-16% with no growth: tried, not used.) dt is set to a factor
   of dt_crit, bypassing the check, and the total energy (kinetic, translational and
   rotational, plus the elastic energy of every spring: YADE's interactions, F^2 / 2k per
   normal and shear spring and M^2 / 2k per bending and twisting one, and the PIM's
   contacts, F^2 / 2 k A) is sampled every SAMPLE_STEPS. Stable: the energy stays within
   1% of its start for the whole run (the drift: the least-squares line through the
   samples, energy_drift; the largest swing about the start is recorded too), which lasts 20 periods of the bolt's mean axial
   velocity or MAX_STEPS, whichever comes first. The pull-out mode's period is about
   20,000 steps at dt_crit / 2, so the runs end at MAX_STEPS after 1.5-6 periods (recorded);
   an unstable step grows from round-off by orders of magnitude within that.
   Factors go up from 0.5 until one is unstable, then two bisections.
2. sliding: the probe block pulled to 5 mean particle diameters (43 mm, 11 times the lab's
   displacement at peak), past any stop rule. Outcome from the load after the peak: plateau
   (the mean load over 4-5 d within 10% of the peak of the mean over 2-3 d), rise or fall,
   prefixed "second rise" when, on 0.5 d window means, the load falls by 0.1 of the peak
   and then climbs again by more than 0.1 of it (``second_rise_over_peak``); and the interface contacts left at the end against those installed (contacts lost when
   their area is below half of what a rigid bolt sliding 5 d would keep, (L - 5 d) / L).
3. interface_stiffness: the full pull-out block (base resolution, seed 1) with k_s from 1e7
   to 1e11 N/m^3 and k_n scaled with it (the fitted k_n / k_s kept): the time step the
   package then sets (half the scene's limit) and the peak and its displacement against
   the lab. For the methods with an interface law of their own: (a), (b), (c).
4. density: the full block with the bolt's density scaling (lab.cases: x12 in every
   pull-out) at 1, 3, 12, 48 and 192: time step, steps, and the peak against the lab.

Not probed: a bolt sheared to 30 mm. The direct shear test has no ``method=``
(lab/direct_shear.py), so only the PIM could be sheared, and its shear tests are the lab
study's.

Run (each is one YADE process, one thread):
    yade-double -n -j1 -x studies/methods/stability.py timestep METHOD
    yade-double -n -j1 -x studies/methods/stability.py sliding METHOD
    yade-double -n -j1 -x studies/methods/stability.py interface_stiffness METHOD K_S
    yade-double -n -j1 -x studies/methods/stability.py density METHOD SCALE
    yade-double -n -j1 -x studies/methods/stability.py collect
Each run writes results/methods/stability/<probe>_<method>[_<value>].json; collect writes
results/methods/stability.csv (method, probe, value, outcome, note) and stability.png.
"""
import dataclasses
import math
import os
import sys
import time

sys.path.insert(0, os.getcwd())  # yade -x: the package is found from the repository root

import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402

from studies.methods.pullout_methods import base_diameter_m, fitted_case  # noqa: E402
from yade_scripts.bolts.methods import BoltMethod  # noqa: E402
from yade_scripts.common.atomic_write import save_figure, write_csv, write_json  # noqa: E402
from yade_scripts.common.provenance import REPO, provenance  # noqa: E402
from yade_scripts.lab import cases as lab_cases  # noqa: E402
from yade_scripts.lab import pullout  # noqa: E402
from yade_scripts.lab.control import DisplacementControl  # noqa: E402

OUT = REPO / "results" / "methods"
RUNS = OUT / "stability"
COLUMNS = ["method", "probe", "value", "outcome", "note"]

PROBE_BLOCK = dict(width_m=0.30, height_m=0.25, plate_clear_radius_m=0.10)
"""The probe block (m): the pull-out block cut down; the embedment (0.2 m) and bolt kept."""
V0_M_PER_S = 0.05
"""Initial axial velocity of the bolt (m/s): microns of interface slip, far inside the fitted
interface's elastic range c / k_s (4 mm)."""
SAMPLE_STEPS = 100
MAX_STEPS = 60_000
PERIODS = 20
DRIFT_LIMIT = 0.01
FACTORS = (0.5, 1.0, 1.5, 2.0, 3.0, 4.0)
BISECTIONS = 2
SLIDING_DIAMETERS = 5.0
STIFFNESSES_N_PER_M3 = (1e7, 1e8, 1e9, 1e10, 1e11)
DENSITY_SCALES = (1.0, 3.0, 12.0, 48.0, 192.0)
STIFFNESS_METHODS = (BoltMethod.PIM, BoltMethod.PIM_PLAIN, BoltMethod.JCFPM_SMOOTH_JOINT)


# ---- energy ------------------------------------------------------------------------------
def _sq(v) -> float:
    return float(v[0] * v[0] + v[1] * v[1] + v[2] * v[2])


def spring_energy_J(coupling) -> float:
    """Elastic energy (J) of every spring of the scene: YADE's real interactions (normal,
    shear, and for cohesive-frictional bonds bending and twisting) and, in a PIM scene, the
    interface contacts (per contact k A with the interface's k_n, k_s per area)."""
    from yade import O
    energy = 0.0
    for i in O.interactions:
        if not i.isReal:
            continue
        p = i.phys
        kn, ks = getattr(p, "kn", 0.0), getattr(p, "ks", 0.0)
        if kn > 0:
            energy += 0.5 * _sq(p.normalForce) / kn
        if ks > 0:
            energy += 0.5 * _sq(p.shearForce) / ks
        kr, ktw = getattr(p, "kr", 0.0), getattr(p, "ktw", 0.0)
        if kr > 0:
            energy += 0.5 * _sq(p.moment_bending) / kr
        if ktw > 0:
            energy += 0.5 * _sq(p.moment_twist) / ktw
    if hasattr(coupling, "system"):  # the PIM's contacts live in the C++ law, not in YADE
        c = coupling.contacts()
        if len(c["area_m2"]):
            par = coupling.parameters
            kn_a = par.normal_stiffness_N_per_m3 * c["area_m2"]
            ks_a = par.shear_stiffness_N_per_m3 * c["area_m2"]
            fs2 = (np.asarray(c["shear_force_N"]) ** 2).sum(axis=1)
            energy += float(np.sum(0.5 * c["normal_force_N"] ** 2 / kn_a + 0.5 * fs2 / ks_a))
    return energy


def total_energy_J(coupling) -> tuple:
    """(kinetic, elastic, total) energy (J) in the form the leapfrog (central-difference)
    scheme conserves exactly for linear springs: the elastic energy at positions x_n (the
    forces of a step are those of its start) with 0.5 v_{n-1/2} M v_{n+1/2}, the velocities
    either side of them. Plain 0.5 m v^2 at half steps would be off by (omega dt)^2 / 4 in
    a mode, 25% in one at half its critical step. Runs one step."""
    from yade import O
    before = [(b.state.vel, b.state.angVel) for b in O.bodies]
    O.run(1, True)
    masses, v0, v1 = [], [], []
    for b, (lin, ang) in zip(O.bodies, before):
        s = b.state
        masses.append((s.mass, s.mass, s.mass, *s.inertia))
        v0.append((*lin, *ang))
        v1.append((*s.vel, *s.angVel))
    kinetic = paired_kinetic_energy_J(masses, v0, v1)
    elastic = spring_energy_J(coupling)
    return kinetic, elastic, kinetic + elastic


def paired_kinetic_energy_J(masses, v_before, v_after) -> float:
    """0.5 sum m v_before . v_after (J) over rows of (m, m, m, I_x, I_y, I_z) and velocities
    (v_x, v_y, v_z, w_x, w_y, w_z): the kinetic half of the leapfrog's conserved energy."""
    return float(0.5 * np.sum(np.asarray(masses) * np.asarray(v_before) * np.asarray(v_after)))


def energy_drift(energies) -> float:
    """The total energy's secular drift over a run (-): the least-squares line through the
    samples, its rise or fall over the run, over the first sample's energy (inf if any
    sample is not finite). A line, because the energy read swings with the oscillation's
    phase where a contact law is not exactly F^2 / 2k (up to 1.1% in the bonded element's
    bonds, returning to its start every period): a swing is not a drift."""
    e = np.asarray(energies, float)
    if not np.all(np.isfinite(e)) or e[0] <= 0:
        return math.inf
    if len(e) < 2:
        return 0.0
    x = np.arange(len(e), dtype=float)
    slope = np.polyfit(x, e, 1)[0]
    return float(abs(slope) * (len(e) - 1) / e[0])


def energy_swing(energies) -> float:
    """Largest |E - E0| / E0 over a run's samples (-): drift and phase swing together."""
    e = np.asarray(energies, float)
    if not np.all(np.isfinite(e)) or e[0] <= 0:
        return math.inf
    return float(np.max(np.abs(e - e[0])) / e[0])


def zero_crossings(signal) -> int:
    s = np.sign(np.asarray(signal, float))
    s = s[s != 0]
    return int(np.sum(s[1:] != s[:-1]))


# ---- probes ------------------------------------------------------------------------------
def probe_case(method: BoltMethod):
    return fitted_case(method).replace(**PROBE_BLOCK)


def run_timestep(method: BoltMethod, factor: float) -> dict:
    """One undamped oscillation at dt = factor x dt_crit (module docstring, probe 1)."""
    from yade import O
    from yade_scripts.common.guards import scene_timestep_limits_s
    started = time.time()
    test = probe_case(method).replace(damping=0.0)
    O.reset()
    parts = pullout.build(test)
    coupling, bolt = parts["pim"], parts["bolt"]
    free_dofs = O.bodies[bolt.ball_ids[0]].state.blockedDOFs
    for i in parts["heads"]:  # the head is held for a pull; here it is free
        O.bodies[i].state.blockedDOFs = free_dofs
    limits = scene_timestep_limits_s(coupling)
    O.dt = factor * limits["combined"]
    ids = list(bolt.ball_ids)
    for i in ids:
        O.bodies[i].state.vel = (0.0, V0_M_PER_S, 0.0)
    samples = []

    def sample():
        k, e, total = total_energy_J(coupling)
        v = float(np.mean([O.bodies[i].state.vel[1] for i in ids]))
        samples.append((O.iter, k, e, total, v))

    sample()
    while True:
        O.run(SAMPLE_STEPS, True)
        sample()
        swing = energy_swing([s[3] for s in samples])
        periods = 0.5 * zero_crossings([s[4] for s in samples])
        if swing > 1.0 or not math.isfinite(swing) or parts["watch"].reason:
            break
        if periods >= PERIODS or O.iter >= MAX_STEPS:
            break
    drift = energy_drift([s[3] for s in samples])
    swing = energy_swing([s[3] for s in samples])
    return {"probe": "timestep", "method": method.value, "value": factor,
            "stable": bool(drift < DRIFT_LIMIT and swing < 1.0), "energy_drift": drift,
            "energy_swing": swing,
            "steps": O.iter, "periods": periods, "dt_s": O.dt,
            "dt_crit_s": limits["combined"], "limits_s": limits,
            "particles": len(parts["rock"]), "interface_contacts": len(coupling.contacts()["area_m2"]),
            "samples": np.array(samples).tolist(), "wall_s": time.time() - started,
            "_test": test}


def timestep_scan(method: BoltMethod):
    """Factors up from FACTORS[0] to the first unstable one, then BISECTIONS bisections."""
    stable, unstable = None, None
    for f in FACTORS:
        r = run_timestep(method, f)
        save(r)
        if r["stable"]:
            stable = f
        else:
            unstable = f
            break
    if stable is None or unstable is None:
        return
    for _ in range(BISECTIONS):
        f = 0.5 * (stable + unstable)
        r = run_timestep(method, f)
        save(r)
        stable, unstable = (f, unstable) if r["stable"] else (stable, f)


@dataclasses.dataclass(frozen=True)
class SlidingPullOut(pullout.PullOutTest):
    """A pull-out that runs to its maximum displacement whatever the load does."""

    def control(self) -> DisplacementControl:
        c = super().control()
        return dataclasses.replace(c, stop_fraction=1e-12,
                                   min_displacement_m=self.max_displacement_m)


def run_sliding(method: BoltMethod) -> dict:
    from yade import O
    d = base_diameter_m()
    case = probe_case(method)
    test = SlidingPullOut(**{f.name: getattr(case, f.name)
                             for f in dataclasses.fields(pullout.PullOutTest)})
    test = test.replace(max_displacement_m=SLIDING_DIAMETERS * d)
    O.reset()
    parts = pullout.build(test)
    O.run(1, True)  # the PIM finds its contacts in its first step
    c0 = parts["pim"].contacts()  # the installed interface, before anything moves
    installed = c0["arc_length_m"] <= test.embedment_m
    area0, n0 = float(c0["area_m2"][installed].sum()), int(installed.sum())
    O.reset()
    result = pullout.run_pullout(test)
    c1 = result.contacts
    embedded = c1["arc_length_m"] <= test.embedment_m + test.max_displacement_m
    disp, load = lab_cases.load_curve(result)
    out = sliding_outcome(disp / (d * 1e3), load)
    area1 = float(c1["area_m2"][embedded].sum())
    ideal = (test.embedment_m - test.max_displacement_m) / test.embedment_m
    out.update(area_end_over_installed=area1 / area0 if area0 > 0 else math.nan,
               rigid_bolt_area_fraction=ideal)
    if area0 > 0 and area1 / area0 < 0.5 * ideal:
        out["outcome"] += ", contacts lost"
    return {"probe": "sliding", "method": method.value, "value": SLIDING_DIAMETERS,
            **out, "contacts_installed": n0, "contacts_end": int(embedded.sum()),
            "failure_mode": result.failure_mode, "particles": result.particles,
            "steps": result.steps, "dt_s": result.dt_s,
            "curve": {"disp_over_d": (disp / (d * 1e3)).tolist(), "load_kN_per_m": load.tolist()},
            "wall_s": result.wall_s, "_test": test}


def sliding_outcome(disp_over_d, load) -> dict:
    """plateau / rise / fall from the load after the peak (module docstring, probe 2)."""
    u, p = np.asarray(disp_over_d, float), np.asarray(load, float)
    peak = float(p.max())
    mid = p[(u >= 2.0) & (u <= 3.0)]
    end = p[(u >= 4.0) & (u <= 5.0)]
    if not len(mid) or not len(end) or peak <= 0:
        return {"outcome": "not reached", "peak_kN_per_m": peak}
    change = (end.mean() - mid.mean()) / peak
    outcome = "plateau" if abs(change) <= 0.1 else ("rise" if change > 0 else "fall")
    # A load that falls and climbs again is a spurious resistance whatever the 2-3 d and
    # 4-5 d means say (they can straddle the climb; ``second_rise_over_peak``).
    rise = second_rise_over_peak(u, p)
    if rise > 0.1:
        outcome = "second rise, then " + outcome
    return {"outcome": outcome, "peak_kN_per_m": peak, "second_rise_over_peak": rise,
            "mean_2_3d_over_peak": mid.mean() / peak,
            "mean_4_5d_over_peak": end.mean() / peak, "max_after_2d_over_peak": float(
                p[u >= 2.0].max() / peak)}


def second_rise_over_peak(disp_over_d, load, window_d: float = 0.5) -> float:
    """Largest climb of the load after a fall, over the peak: on the means over ``window_d``
    windows (in mean particle diameters) from the start, the largest rise from window j
    to a later window k where the load had fallen by at least 0.1 of the peak from an
    earlier window i to j (0 if it never falls and climbs again). Windows, not records,
    so a spike (the bonded methods' ringing) is neither a peak nor a climb."""
    u, p = np.asarray(disp_over_d, float), np.asarray(load, float)
    peak = float(p.max())
    if peak <= 0:
        return 0.0
    edges = np.arange(0.0, u.max() + window_d, window_d)
    means = [float(p[(u >= a) & (u < b)].mean()) for a, b in zip(edges[:-1], edges[1:])
             if ((u >= a) & (u < b)).any()]
    climb = 0.0
    for j in range(1, len(means)):
        fell = max(means[:j]) - means[j] >= 0.1 * peak
        if fell and j + 1 < len(means):
            climb = max(climb, max(means[j + 1:]) - means[j])
    return float(climb / peak)


def run_lab_variant(probe: str, method: BoltMethod, value: float) -> dict:
    """The full pull-out block with one change (probes 3 and 4)."""
    case = fitted_case(method)
    if probe == "interface_stiffness":
        if method not in STIFFNESS_METHODS:
            raise ValueError(f"method {method.value!r} has no interface stiffness of its own "
                             f"(probe 3 is for {[m.value for m in STIFFNESS_METHODS]})")
        ratio = case.interface.normal_stiffness_N_per_m3 / case.interface.shear_stiffness_N_per_m3
        case = case.replace(interface=dataclasses.replace(
            case.interface, shear_stiffness_N_per_m3=value,
            normal_stiffness_N_per_m3=value * ratio))
    elif probe == "density":
        case = case.replace(bolt_density_scale=value)
    else:
        raise ValueError(f"probe must be interface_stiffness or density, got {probe!r}")
    from yade import O
    O.reset()
    result = lab_cases.run(case)
    peak_kN, disp_mm = lab_cases.lab_targets("pullout")
    peak, disp = lab_cases.measured(result)
    return {"probe": probe, "method": method.value, "value": value,
            "peak_kN_per_m": peak, "disp_at_peak_mm": disp,
            "peak_error": peak / peak_kN - 1, "disp_error": disp / disp_mm - 1,
            "failure_mode": result.failure_mode, "dt_s": result.dt_s,
            "steps": result.steps, "particles": result.particles, "wall_s": result.wall_s,
            "curve": dict(zip(("disp_mm", "load_kN_per_m"),
                              (a.tolist() for a in lab_cases.load_curve(result)))),
            "_test": case}


def run_name(probe: str, method: str, value=None) -> str:
    return f"{probe}_{method}" + ("" if value is None else f"_{value:g}")


def save(r: dict):
    test = r.pop("_test")
    name = run_name(r["probe"], r["method"], r["value"] if r["probe"] != "sliding" else None)
    write_json(RUNS / f"{name}.json", {**r, **provenance(lab_cases.case_parameters(test),
                                                           seed=test.seed,
                                                           wall_time_s=r["wall_s"])})
    print(f"[{name}] " + ", ".join(f"{k}={v}" for k, v in r.items()
                                   if k not in ("samples", "curve", "limits_s")), flush=True)


# ---- collect -----------------------------------------------------------------------------
def rows_of(runs: list) -> list:
    """stability.csv's rows: one per probe and method (timestep: the scan's answer), one per
    value for probes 3 and 4."""
    rows = []
    by = {}
    for r in runs:
        by.setdefault((r["probe"], r["method"]), []).append(r)
    for (probe, method), rs in sorted(by.items()):
        if probe == "timestep":
            rs = sorted(rs, key=lambda r: r["value"])
            ok = [r["value"] for r in rs if r["stable"]]
            bad = [r["value"] for r in rs if not r["stable"]]
            largest = max(ok) if ok else math.nan
            first_bad = min((v for v in bad if v > largest), default=math.nan) if ok else (
                min(bad) if bad else math.nan)
            drifts = "; ".join(f"{r['value']:g}: {r['energy_drift']:.2g}"
                               + (f" (swing {r['energy_swing']:.2g})" if "energy_swing" in r else "")
                               for r in rs)
            r0 = rs[0]
            outcome = (f"stable to {largest:g}" if ok else "unstable at every factor") + (
                f", unstable at {first_bad:g}" if math.isfinite(first_bad) else
                ", no unstable factor found")
            rows.append({"method": method, "probe": probe, "value": largest, "outcome": outcome,
                         "note": f"dt_crit {r0['dt_crit_s']:.3g} s ("
                                 + ", ".join(f"{k} {v:.3g}" for k, v in r0["limits_s"].items())
                                 + f"); energy drift by factor: {drifts}; "
                                 f"{min(r['periods'] for r in rs if r['stable']) if ok else 0:g} "
                                 f"periods or more in {max(r['steps'] for r in rs)} steps at most"})
        elif probe == "sliding":
            # The outcome is read again from the stored curve, so a change of the rule
            # (sliding_outcome) applies to runs made before it.
            r = {**rs[0], **sliding_outcome(rs[0]["curve"]["disp_over_d"],
                                            rs[0]["curve"]["load_kN_per_m"])}
            if "contacts lost" in rs[0]["outcome"]:
                r["outcome"] += ", contacts lost"
            rows.append({"method": method, "probe": probe, "value": r["value"],
                         "outcome": r["outcome"],
                         "note": f"peak {r['peak_kN_per_m']:.1f} kN/m; load over the peak "
                                 f"{r.get('mean_2_3d_over_peak', math.nan):.3f} at 2-3 d, "
                                 f"{r.get('mean_4_5d_over_peak', math.nan):.3f} at 4-5 d; "
                                 f"largest climb after the fall "
                                 f"{r.get('second_rise_over_peak', math.nan):.3f}; "
                                 f"contact area at the end / installed "
                                 f"{r['area_end_over_installed']:.3f} (rigid bolt "
                                 f"{r['rigid_bolt_area_fraction']:.3f}); "
                                 f"{r['contacts_installed']} -> {r['contacts_end']} contacts; "
                                 f"failure {r['failure_mode']}"})
        else:
            for r in sorted(rs, key=lambda r: r["value"]):
                outcome = ("within 10% / 25%" if abs(r["peak_error"]) <= 0.10
                           and abs(r["disp_error"]) <= 0.25 else "outside 10% / 25%")
                rows.append({"method": method, "probe": probe, "value": r["value"],
                             "outcome": outcome,
                             "note": f"peak {r['peak_kN_per_m']:.1f} kN/m "
                                     f"({100 * r['peak_error']:+.1f}%) at "
                                     f"{r['disp_at_peak_mm']:.2f} mm "
                                     f"({100 * r['disp_error']:+.1f}%); dt {r['dt_s']:.3g} s, "
                                     f"{r['steps']} steps, {r['wall_s']:.0f} s; "
                                     f"failure {r['failure_mode']}"})
    return rows


def collect():
    import json
    runs = [json.loads(p.read_text()) for p in sorted(RUNS.glob("*.json"))]
    if not runs:
        raise FileNotFoundError(f"no runs in {RUNS}")
    table = pd.DataFrame(rows_of(runs), columns=COLUMNS)
    write_csv(OUT / "stability.csv", table)
    figure(runs)
    return table


def figure(runs):
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(2, 2, figsize=(12, 8.5))
    colours = {m.value: f"C{i}" for i, m in enumerate(BoltMethod)}
    ax = axes[0, 0]
    for m in colours:
        rs = sorted((r for r in runs if r["probe"] == "timestep" and r["method"] == m),
                    key=lambda r: r["value"])
        if rs:
            ax.semilogy([r["value"] for r in rs],
                        [min(max(r["energy_drift"], 1e-8), 1e3) for r in rs], "o-",
                        color=colours[m], label=m)
    ax.axhline(DRIFT_LIMIT, color="k", lw=0.8, ls="--", label="1% drift")
    ax.set(xlabel="dt / dt_crit (the package's limit)", ylabel="total energy drift (-)",
           title="1. time step: undamped oscillation")
    ax.legend(fontsize=7)
    ax = axes[0, 1]
    for r in runs:
        if r["probe"] == "sliding":
            c = r["curve"]
            ax.plot(c["disp_over_d"], c["load_kN_per_m"], color=colours[r["method"]],
                    lw=0.9, label=f"{r['method']}: {r['outcome']}")
    ax.set(xlabel="head displacement / mean particle diameter", ylabel="load (kN/m)",
           title="2. sliding to 5 d (probe block)", yscale="symlog")
    ax.legend(fontsize=7)
    for ax, probe, xlabel in ((axes[1, 0], "interface_stiffness", "interface k_s (N/m^3)"),
                              (axes[1, 1], "density", "bolt density scale (-)")):
        twin = ax.twinx()
        for m in colours:
            rs = sorted((r for r in runs if r["probe"] == probe and r["method"] == m),
                        key=lambda r: r["value"])
            if rs:
                v = [r["value"] for r in rs]
                ax.semilogx(v, [100 * r["peak_error"] for r in rs], "o-", color=colours[m],
                            label=f"{m}: peak error")
                twin.loglog(v, [r["dt_s"] for r in rs], "x:", color=colours[m],
                            label=f"{m}: dt")
        ax.axhspan(-10, 10, color="0.9", zorder=0)
        ax.set(xlabel=xlabel, ylabel="peak error against the lab (%)",
               title=f"{'3' if probe == 'interface_stiffness' else '4'}. {probe} (full block)")
        twin.set_ylabel("time step (s)")
        ax.legend(fontsize=6, loc="upper left")
        twin.legend(fontsize=6, loc="lower right")
    fig.tight_layout()
    save_figure(fig, OUT / "stability.png")


def main(argv):
    if not argv:
        raise SystemExit(__doc__)
    probe = argv[0]
    if probe == "collect":
        print(collect().to_string(), flush=True)
    elif probe == "timestep":
        timestep_scan(BoltMethod.of(argv[1]))
    elif probe == "timestep-one":  # a single factor, for a check by hand
        save(run_timestep(BoltMethod.of(argv[1]), float(argv[2])))
    elif probe == "sliding":
        save(run_sliding(BoltMethod.of(argv[1])))
    elif probe in ("interface_stiffness", "density"):
        save(run_lab_variant(probe, BoltMethod.of(argv[1]), float(argv[2])))
    else:
        raise SystemExit(f"unknown probe {probe!r}: timestep, sliding, interface_stiffness, "
                         f"density or collect")


if __name__ == "__main__":
    main(sys.argv[1:])
