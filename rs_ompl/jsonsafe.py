"""Strict JSON for every file rs_ompl writes: NaN and infinities become ``null``."""

from __future__ import annotations

import json
import math


def json_safe(value):
    """``value`` with NaN and infinities replaced by None (strict JSON has neither)."""
    if isinstance(value, float) and not math.isfinite(value):
        return None
    if isinstance(value, (list, tuple)):
        return [json_safe(v) for v in value]
    if isinstance(value, dict):
        return {k: json_safe(v) for k, v in value.items()}
    return value


def dumps(value, **kwargs) -> str:
    """``json.dumps`` of :func:`json_safe` ``(value)``; raises rather than write ``NaN``."""
    return json.dumps(json_safe(value), allow_nan=False, **kwargs)
