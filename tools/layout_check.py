"""One reduced result of each study, printed in full precision: run before and after a
change that must not change behaviour (issue 9, the layout), and compare the JSON.

Run from the repository root: yade-double -n -j1 -x tools/layout_check.py OUT.json
"""
import json
import os
import sys

sys.path.insert(0, os.getcwd())

import dataclasses  # noqa: E402

import numpy as np  # noqa: E402


def _modules():
    """The package's modules under their current names (new layout first)."""
    try:
        from yade_scripts.lab import direct_shear, pullout, cases
        from yade_scripts.bolts import body, interface, interface_shear, bolted_block
        from yade_scripts.rock import labtests, calibration, specimen, specimen_size, materials
        from yade_scripts.lab import back_analysis
        return dict(pullout=pullout, shear=direct_shear, cases=cases, body=body,
                    interface=interface, interface_shear=interface_shear, labtests=labtests,
                    calibration=calibration, specimen=specimen, specimen_size=specimen_size,
                    materials=materials, back_analysis=back_analysis,
                    bolted_block=bolted_block)
    except ImportError:
        from yade_scripts import (pullout_test, bolt_shear_test, lab_study, bolt, interface,
                                  interface_shear, labtests, specimen, materials,
                                  back_analysis, bolted_block)
        from studies import calibrate, specimen_size
        return dict(pullout=pullout_test, shear=bolt_shear_test, cases=lab_study, body=bolt,
                    interface=interface, interface_shear=interface_shear, labtests=labtests,
                    calibration=calibrate, specimen=specimen, specimen_size=specimen_size,
                    materials=materials, back_analysis=back_analysis,
                    bolted_block=bolted_block)


def main(out):
    from yade import O
    m = _modules()
    res = {}
    Itf, Corr = m["interface"].InterfaceParameters, m["interface"].Corrections
    # pull-out (the suite's reduced case)
    t = m["pullout"].PullOutTest(width_m=0.40, height_m=0.30, mean_diameter_m=0.02,
                                 embedment_m=0.15, plate_clear_radius_m=0.15,
                                 bolt_density_scale=12.0, pull_velocity_m_per_s=0.5,
                                 interface=Itf(9.34e9, 8.6e7, 0.83, 3.45e5, True))
    r = m["pullout"].run_pullout(t)
    res["pullout"] = dict(peak_N=r.peak_N, disp=r.displacement_at_peak_m, steps=r.steps,
                          particles=r.particles, mode=r.failure_mode,
                          balance=r.balance_error)
    # direct shear (the suite's reduced case)
    B = m["body"].BoltBodyParameters
    s = m["shear"].DirectShearTest(
        mean_diameter_m=0.006,
        body=dataclasses.replace(B.paper_lab("shear"), bond_shear_strength_Pa=2e6),
        interface=dataclasses.replace(Itf.paper_lab("shear"), normal_stiffness_N_per_m3=1e9))
    r = m["shear"].run_direct_shear(s)
    res["shear"] = dict(peak_N=r.peak_N, disp=r.displacement_at_peak_m, steps=r.steps,
                        mode=r.failure_mode, balance=r.balance_error)
    # interface invariance: one coarse case, corrections on and off
    for corr in ("on", "off"):
        test = m["interface_shear"].InterfaceShearTest(
            mean_diameter_m=0.375, seed=1, corrections=Corr() if corr == "on" else Corr.none())
        out_ = m["interface_shear"].run_interface_shear(test)
        res[f"interface_{corr}"] = dict(out_["summary"], steps=out_["steps"])
    # calibration: one evaluation of a reduced rock case (10 wide, seed 1, with the biaxials)
    cal = m["calibration"]
    case = dataclasses.replace(cal.CASES["tunnel_rock"], width_particles=10, seeds=(1,))
    cpm = m["materials"].load_material("tunnel_rock").cpm
    cpm_k = cal.apply_knobs(cpm, {"cohesion": 0.1, "friction_angle": -0.05})
    ev = cal.evaluate(case, cpm_k, case.packings(), mohr_coulomb=True)
    res["calibration"] = dict(ev.props, mean_peaks=[list(p) for p in ev.mean_peaks],
                              knobs=dataclasses.asdict(cpm_k))
    # specimen size read-out, back analysis fit, sensitivity resolution (pure functions)
    rows = [dict(width_particles=w, ucs_Pa=mm + d) for w, mm in
            {10: 30e6, 20: 38e6, 30: 39.5e6, 60: 40e6}.items() for d in (-1e6, 0.0, 1e6)]
    res["specimen_size"] = m["specimen_size"].size_summary(rows, [10, 20, 30, 60])
    ba = m["back_analysis"]
    fitted = ba.broyden_fit(lambda p: (2.0 * p["a"] ** 1.1, p["a"] / p["b"] ** 0.9),
                            {"a": 1.0, "b": 1.0},
                            (ba.Target("x", 3.0, 1e-4), ba.Target("y", 0.5, 1e-4)),
                            [[1.0, 0.0], [1.0, -1.0]], max_runs=12)
    res["back_analysis"] = dict(params=fitted[0], outputs=list(map(float, fitted[1])))
    base = m["cases"].base_case("pullout")
    res["sensitivity_case"] = dataclasses.asdict(
        m["cases"].with_parameter(base, "interface_cohesion_Pa", 1.5e5).interface)
    # demo-sized bolted block: 300 steps of the generic scene
    pim, bolts, rock_ids = m["bolted_block"].build_bolted_block(m["bolted_block"].BoltedBlock())
    O.run(300, True)
    c = pim.contacts()
    res["bolted_block"] = dict(dt=O.dt, contacts=len(c["rock_id"]),
                               fn=float(np.sum(c["normal_force_N"])),
                               pos=float(sum(O.bodies[i].state.pos[1] for i in rock_ids)))
    with open(out, "w") as f:
        json.dump(res, f, indent=1, sort_keys=True, default=str)
    print(json.dumps(res, indent=1, default=str))


main(sys.argv[1])
