"""Input checks shared by every parameter dataclass.

Each check raises ``ValueError`` naming the parameter and its unit, so bad input is
reported before any time step runs.
"""
from __future__ import annotations

import math
from typing import Iterable


def _is_number(value) -> bool:
    try:
        return math.isfinite(float(value))
    except (TypeError, ValueError):
        return False


def require_finite(name: str, value, unit: str) -> float:
    if not _is_number(value):
        raise ValueError(f"{name} must be a finite number in {unit}, got {value!r}")
    return float(value)


def require_positive(name: str, value, unit: str) -> float:
    v = require_finite(name, value, unit)
    if not v > 0:
        raise ValueError(f"{name} must be > 0 {unit}, got {value!r}")
    return v


def require_non_negative(name: str, value, unit: str) -> float:
    v = require_finite(name, value, unit)
    if v < 0:
        raise ValueError(f"{name} must be >= 0 {unit}, got {value!r}")
    return v


def require_at_least(name: str, value, minimum: float, unit: str) -> float:
    v = require_finite(name, value, unit)
    if v < minimum:
        raise ValueError(f"{name} must be >= {minimum} {unit}, got {value!r}")
    return v


def require_point(name: str, point: Iterable, unit: str = "m") -> tuple:
    coords = tuple(point)
    if len(coords) not in (2, 3):
        raise ValueError(f"{name} must be a 2D or 3D point in {unit}, got {point!r}")
    return tuple(require_finite(f"{name}[{i}]", c, unit) for i, c in enumerate(coords))
