"""The vehicle: a rectangle around the rear-axle midpoint, and its turning radius."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True, slots=True)
class Vehicle:
    """A car-like vehicle; all lengths in metres.

    The pose is the midpoint of the rear axle. The body spans ``[-rear_overhang,
    wheelbase + front_overhang]`` along the heading and ``+-width/2`` across it.
    ``turning_radius`` is the minimum turning radius of the rear-axle midpoint.
    """

    wheelbase: float
    front_overhang: float
    rear_overhang: float
    width: float
    turning_radius: float

    def __post_init__(self) -> None:
        for name in ("wheelbase", "front_overhang", "rear_overhang", "width", "turning_radius"):
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, (int, float)):
                raise TypeError(f"vehicle.{name} must be a number, got {value!r}")
            if not math.isfinite(value) or value < 0 or (value == 0 and name in (
                    "wheelbase", "width", "turning_radius")):
                raise ValueError(f"vehicle.{name} must be finite and positive, got {value!r}")

    @classmethod
    def from_max_steer(cls, wheelbase: float, front_overhang: float, rear_overhang: float,
                       width: float, max_steer: float) -> Vehicle:
        """A vehicle whose turning radius is ``wheelbase / tan(max_steer)`` (radians)."""
        if not (0.0 < max_steer < math.pi / 2):
            raise ValueError(f"max_steer must be in (0, pi/2) radians, got {max_steer!r}")
        return cls(wheelbase, front_overhang, rear_overhang, width,
                   wheelbase / math.tan(max_steer))

    @property
    def length(self) -> float:
        """Overall length in metres."""
        return self.rear_overhang + self.wheelbase + self.front_overhang

    @property
    def centre_offset(self) -> float:
        """Distance (metres) from the rear-axle midpoint forward to the rectangle's centre."""
        return 0.5 * (self.wheelbase + self.front_overhang - self.rear_overhang)

    @property
    def half_diagonal(self) -> float:
        """Half the rectangle's diagonal (metres)."""
        return 0.5 * math.hypot(self.length, self.width)

    @property
    def reach(self) -> float:
        """The farthest distance (metres) of a body point from the rear-axle midpoint."""
        far = max(self.wheelbase + self.front_overhang, self.rear_overhang)
        return math.hypot(far, 0.5 * self.width)

    def footprints(self, poses, padding: float = 0.0) -> np.ndarray:
        """Body corners for ``(N, 3)`` poses: an ``(N, 4, 2)`` array, counter-clockwise.

        ``padding`` (metres) grows the rectangle on every side.
        """
        poses = np.atleast_2d(np.asarray(poses, dtype=float))
        front = self.wheelbase + self.front_overhang + padding
        rear = self.rear_overhang + padding
        half = 0.5 * self.width + padding
        local = np.array([[-rear, -half], [front, -half], [front, half], [-rear, half]])
        c = np.cos(poses[:, 2])[:, None]
        s = np.sin(poses[:, 2])[:, None]
        x = poses[:, 0:1] + c * local[:, 0] - s * local[:, 1]
        y = poses[:, 1:2] + s * local[:, 0] + c * local[:, 1]
        return np.stack([x, y], axis=-1)

    def to_dict(self) -> dict:
        return {"wheelbase": self.wheelbase, "front_overhang": self.front_overhang,
                "rear_overhang": self.rear_overhang, "width": self.width,
                "turning_radius": self.turning_radius}
