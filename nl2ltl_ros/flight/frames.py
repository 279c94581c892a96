"""Attitude conventions shared by the plan, the simulator and nav_msgs/Odometry.

The planner's state holds roll/pitch/yaw ``θ = (φ, θ, ψ)`` (ZYX: ``R = Rz(ψ) Ry(θ) Rx(φ)``)
and their time derivatives.  nav_msgs/Odometry holds a quaternion and a twist that REP 105
expresses in the body frame (``child_frame_id``): body linear velocity ``Rᵀ ṗ`` and body
angular rates ``ω = E(θ) θ̇``.  These functions convert between the two, so a state sent as
odometry and read back is the same state.
"""

from __future__ import annotations

import math
from typing import Sequence

import numpy as np


def quaternion_from_rpy(roll: float, pitch: float, yaw: float) -> tuple[float, float, float, float]:
    """(x, y, z, w) of the ZYX (yaw-pitch-roll) rotation."""
    cr, sr = math.cos(roll / 2), math.sin(roll / 2)
    cp, sp = math.cos(pitch / 2), math.sin(pitch / 2)
    cy, sy = math.cos(yaw / 2), math.sin(yaw / 2)
    return (sr * cp * cy - cr * sp * sy, cr * sp * cy + sr * cp * sy,
            cr * cp * sy - sr * sp * cy, cr * cp * cy + sr * sp * sy)


def rpy_from_quaternion(x: float, y: float, z: float, w: float) -> tuple[float, float, float]:
    """(roll, pitch, yaw) of a quaternion (normalised first; ValueError if it is zero).

    Divided by its largest component before the norm is taken, so no square overflows
    (``(1e160, 0, 0, 0)`` is a 180° roll, not level) or underflows."""
    big = max(abs(x), abs(y), abs(z), abs(w))
    if not big > 1e-9 or not math.isfinite(big):
        raise ValueError("the orientation quaternion is zero" if not big > 1e-9 else
                         "the orientation quaternion is not finite")
    x, y, z, w = x / big, y / big, z / big, w / big
    n = math.sqrt(x * x + y * y + z * z + w * w)  # in [1, 2]
    x, y, z, w = x / n, y / n, z / n, w / n
    roll = math.atan2(2 * (w * x + y * z), 1 - 2 * (x * x + y * y))
    pitch = math.asin(max(-1.0, min(1.0, 2 * (w * y - z * x))))
    yaw = math.atan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z))
    return roll, pitch, yaw


def rotation(rpy: Sequence[float]) -> np.ndarray:
    """``R (3, 3)``: body → world for ZYX roll/pitch/yaw."""
    r, p, y = rpy
    cr, sr, cp, sp, cy, sy = math.cos(r), math.sin(r), math.cos(p), math.sin(p), math.cos(y), math.sin(y)
    return np.array([[cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
                     [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
                     [-sp, cp * sr, cp * cr]])


def _rate_matrix(rpy: Sequence[float]) -> np.ndarray:
    """``E(θ)`` with ``ω_body = E θ̇`` (ZYX Euler angles)."""
    r, p, _ = rpy
    cr, sr, cp, sp = math.cos(r), math.sin(r), math.cos(p), math.sin(p)
    return np.array([[1.0, 0.0, -sp], [0.0, cr, sr * cp], [0.0, -sr, cr * cp]])


def body_rates(rpy: Sequence[float], rpy_dot: Sequence[float]) -> np.ndarray:
    """Body angular velocity ``ω (3,)`` from Euler angles and their rates."""
    return _rate_matrix(rpy) @ np.asarray(rpy_dot, float)


def euler_rates(rpy: Sequence[float], omega_body: Sequence[float]) -> np.ndarray:
    """Euler angle rates ``θ̇ (3,)`` from body angular velocity (ValueError at pitch ±90°)."""
    if abs(math.cos(rpy[1])) < 1e-6:
        raise ValueError("pitch at ±90°: Euler angle rates are undefined (gimbal lock)")
    return np.linalg.solve(_rate_matrix(rpy), np.asarray(omega_body, float))
