"""Readings of a stored tunnel case (its results/tunnel/cases/<case>.json) that reports and
tools share: the release curve at a stage of the release, the bolt model it ran, and the
unsupported case that a bolted one is compared with.

Why a module of its own: the run (``tunnel.run``, ``tunnel.study``) does not import it, so
a report can grow here without changing the code that every stored case records.
"""
from __future__ import annotations

from . import study


def release_at(data: dict, lam: float) -> dict:
    """The release curve at lambda (-): {lambda, iter, crown_inward_m, mean_inward_m},
    linear in lambda between the two records around it (a record at lambda itself, within
    round-off, is returned as it is: at a pause, the record before it).

    Why interpolate: the curve is recorded every ``record_every_steps`` steps, so its
    lambdas depend on the time step, and the bolts lower the step by about a fifth. The
    first record at or past 0.6 was at lambda 0.610 in the basic case of seed 1 and at
    0.618 in its unsupported reference, and near 0.6 the crown moves about 0.8 m per unit
    lambda: read so, every bolted case looked 0.4-3.4 points (mean 1.4) further below its
    reference than it was at 0.6, and 1.7 points on average at 0.9 (measured over the
    stored cases on 2026-12-24). Records are 0.017-0.021 apart in lambda; "iter" is
    interpolated as well (a float)."""
    if not 0.0 <= lam <= 1.0:
        raise ValueError(f"lambda must be in [0, 1] (-), got {lam}")
    curve = data["release_curve"]
    for k, record in enumerate(curve):
        if record["lambda"] >= lam - 1e-9:
            break
    else:
        raise ValueError(f"case {data.get('name')!r}: its release curve ends at lambda "
                         f"{curve[-1]['lambda']:.3f}, before {lam}")
    if record["lambda"] <= lam + 1e-9 or k == 0:
        return record
    before = curve[k - 1]
    w = (lam - before["lambda"]) / (record["lambda"] - before["lambda"])
    out = {key: before[key] + w * (record[key] - before[key])
           for key in ("iter", "crown_inward_m", "mean_inward_m")}
    out["lambda"] = lam
    return out


def release_against(data: dict, ref: dict | None, lambdas) -> dict:
    """A case's crown and perimeter-mean inward displacement at each lambda (m) and their
    change against a reference case's (-; NaN without one): {crown_inward_at_<lam>_m,
    crown_inward_change_at_<lam>, mean_inward_at_<lam>_m, mean_inward_change_at_<lam>}."""
    out = {}
    for lam in lambdas:
        for q in ("crown_inward_m", "mean_inward_m"):
            v = release_at(data, lam)[q]
            out[f"{q[:-2]}_at_{lam:g}_m"] = v
            out[f"{q[:-2]}_change_at_{lam:g}"] = (v / release_at(ref, lam)[q] - 1.0
                                                  if ref is not None else float("nan"))
    return out


def bolt_model(data: dict) -> str:
    """A case's bolt model: "rigid" or "bonded", "" unsupported. Cases from before the
    rigid bolt landed (6c787c9) record none: they ran the bonded chain."""
    s = data["summary"]
    if not s.get("n_bolts"):
        return ""
    return s.get("bolt_model") or "bonded"


def reference_key(row: dict) -> tuple:
    """What a bolted row shares with the unsupported case it is compared with: the
    overburden (m), the packing seed, the release time (s per unit lambda), the particle
    size (m; 0 = the material's), the time step's safety factor (-) and the lambda at
    which the release pauses (-; ``TunnelCase.pause_lambda``). The release pauses there for the
    stage's equilibrium (about 600 steps at 0.3 in the basic case), and that pause alone
    moves the crown: an unsupported case paused at 0.3 reads 1.6% below one paused at 0.9
    at lambda 0.6 (measured before 2026-12-23's fix, when every unsupported case paused at
    0.3). So an unsupported row pauses at its own lambda_install, and pairs with the
    bolted rows installed there."""
    return (float(row["overburden_m"]), int(row["seed"]),
            float(row.get("release_time_s", study.DEFAULT_RELEASE_TIME_S)),
            float(row.get("mean_diameter_m", 0.0) or 0.0),
            study.row_timestep_safety(row),
            float(study.case_from_row(row).pause_lambda()))


def against_closed_form(data: dict, material) -> list:
    """The ground reaction curve of a stored hydrostatic case against the Mohr-Coulomb
    closed form of ``material`` (``closed_form.from_material``) at the same support
    pressure (1 - lambda) p0: one {lambda, dem_mean_inward_m, closed_form_m,
    dem_over_closed_form} per recorded stage (m, m, -)."""
    from . import closed_form
    p = data["parameters"]
    p0 = p["hydrostatic_stress_Pa"]
    if p0 is None:
        raise ValueError(f"case {data.get('name')!r} is not hydrostatic: no closed form")
    ground = closed_form.from_material(material, p0, 0.5 * p["geometry"]["tunnel_diameter_m"])
    out = []
    for pt in data["grc_points"]:
        analytic = ground.convergence_m((1 - pt["lambda"]) * p0)
        out.append({"lambda": pt["lambda"], "dem_mean_inward_m": pt["mean_inward_m"],
                    "closed_form_m": analytic,
                    "dem_over_closed_form": pt["mean_inward_m"] / analytic})
    return out


def stored_cases(rows) -> list:
    """(row, stored case) for each table row whose case has run, each case once (the basic
    case stands in several rows)."""
    seen, out = set(), []
    for r in rows:
        name = study.case_name(r)
        data = None if name in seen else study.load_result(name)
        if data is not None:
            seen.add(name)
            out.append((r, data))
    return out
