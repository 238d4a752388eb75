"""Read the paper's parameter tables (data/paper/*.csv)."""
from __future__ import annotations

import csv
from pathlib import Path

from .provenance import note_input

DATA_DIR = Path(__file__).resolve().parents[2] / "data" / "paper"


def table_column(filename: str, column: str) -> dict:
    """{(group, parameter): value} of one value column of a parameter table."""
    path = DATA_DIR / filename
    note_input(path)
    with path.open(newline="") as f:
        rows = list(csv.DictReader(f))
    if column not in rows[0]:
        raise ValueError(f"{path.name} has no column {column!r}; columns: {list(rows[0])}")
    return {(r["group"], r["parameter"]): float(r[column]) for r in rows}


def lab_parameters(test: str) -> dict:
    """Table 1 values of test 'pullout' or 'shear'."""
    return table_column("table1_lab_parameters.csv", test)


def tunnel_parameters() -> dict:
    """Table 2 values of the tunnel study."""
    return table_column("table2_tunnel_parameters.csv", "value")
