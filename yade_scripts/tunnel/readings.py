"""Readings of a stored tunnel case (its results/tunnel/cases/<case>.json) that reports and
tools share: the release curve at a stage of the release, the bolt model it ran, and the
unsupported case that a bolted one is compared with.

Why a module of its own: the run (``tunnel.run``, ``tunnel.study``) does not import it, so
a report can grow here without changing the code that every stored case records.
"""
from __future__ import annotations

from . import run, study


def release_at(data: dict, lam: float) -> dict:
    """The release curve's first record at or beyond lambda (-): {lambda, iter,
    crown_inward_m, mean_inward_m}. The curve is recorded on its own grid, so this is the
    stage reached, not an interpolation."""
    if not 0.0 <= lam <= 1.0:
        raise ValueError(f"lambda must be in [0, 1] (-), got {lam}")
    for record in data["release_curve"]:
        if record["lambda"] >= lam - 1e-9:
            return record
    raise ValueError(f"case {data.get('name')!r}: its release curve ends at lambda "
                     f"{data['release_curve'][-1]['lambda']:.3f}, before {lam}")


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
    size (m; 0 = the material's) and lambda at installation (-). The release pauses at
    lambda_install for the stage's equilibrium (about 600 steps at 0.3 in the basic case),
    where ``run.lambda_install`` says: an unsupported case at 0.3, whatever its row says, so a case installed at 0.9 reads 1.6% below it at lambda 0.6, before any
    bolt exists. A bolted case installed elsewhere than 0.3 has no unsupported case on its
    path yet: its key matches none."""
    return (float(row["overburden_m"]), int(row["seed"]),
            float(row.get("release_time_s", study.DEFAULT_RELEASE_TIME_S)),
            float(row.get("mean_diameter_m", 0.0) or 0.0),
            float(run.lambda_install(study.case_from_row(row))))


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
