"""Input checking shared by every public entry point: clear errors that name the argument."""

from __future__ import annotations

import math
from numbers import Real

import numpy as np


def as_pose(value, name: str) -> tuple[float, float, float]:
    """``value`` as an ``(x, y, yaw)`` tuple of finite floats, or a ``TypeError``/``ValueError``."""
    if isinstance(value, (str, bytes)) or not hasattr(value, "__len__"):
        raise TypeError(f"{name} must be a sequence (x, y, yaw) of numbers, got {value!r}")
    if len(value) != 3:
        raise ValueError(f"{name} must have 3 elements (x, y, yaw), got {len(value)}")
    x, y, yaw = value
    if type(x) is float and type(y) is float and type(yaw) is float:  # noqa: E721 - fast path
        if math.isfinite(x + y + yaw):
            return x, y, yaw
    out = []
    for label, v in zip(("x", "y", "yaw"), value, strict=True):
        if not isinstance(v, (Real, np.number)):
            raise TypeError(f"{name}.{label} must be a real number, got {v!r}")
        f = float(v)
        if not math.isfinite(f):
            raise ValueError(f"{name}.{label} must be finite, got {f!r}")
        out.append(f)
    return out[0], out[1], out[2]


def as_radius(value, name: str = "turning_radius") -> float:
    """A finite, positive turning radius in metres."""
    if type(value) is float and 0.0 < value < math.inf:  # noqa: E721 - fast path
        return value
    if not isinstance(value, (Real, np.number)):
        raise TypeError(f"{name} must be a real number, got {value!r}")
    r = float(value)
    if not (math.isfinite(r) and r > 0.0):
        raise ValueError(f"{name} must be finite and positive, got {r!r}")
    return r


def as_pose_array(value, name: str) -> np.ndarray:
    """``value`` as a C-contiguous float64 ``(N, 3)`` array (a single pose gives ``N = 1``)."""
    try:
        arr = np.asarray(value)
    except (TypeError, ValueError) as exc:
        raise TypeError(f"{name} must be an array of poses (x, y, yaw): {exc}") from None
    if arr.dtype == object or not (
        np.issubdtype(arr.dtype, np.floating) or np.issubdtype(arr.dtype, np.integer)
    ):
        raise TypeError(f"{name} must hold real numbers, got dtype {arr.dtype}")
    if arr.ndim == 1:
        arr = arr[None, :]
    if arr.ndim != 2 or arr.shape[1] != 3:
        raise ValueError(f"{name} must have shape (3,) or (N, 3), got {np.shape(value)}")
    arr = np.ascontiguousarray(arr, dtype=np.float64)
    if not np.isfinite(arr).all():
        bad = np.argwhere(~np.isfinite(arr))[0]
        raise ValueError(f"{name}[{bad[0]}] has a non-finite value: {arr[bad[0]].tolist()}")
    return arr
