"""nav_msgs/Odometry <-> the planner's 12D state, and the odometry a node keeps for its next plan.

State ``x = (p, θ, ṗ, θ̇)``: position, roll/pitch/yaw, world-frame velocity, Euler angle
rates (see :mod:`nl2ltl_ros.planning.dynamics`).  As REP 105 asks, the twist is in the
body frame (``child_frame_id``): ``Rᵀ ṗ`` and body rates ``ω = E(θ) θ̇``
(:mod:`nl2ltl_ros.flight.frames`).  Odometry whose ``child_frame_id`` is empty or equals its
``frame_id`` is read as a twist in the parent frame.
"""

from __future__ import annotations

import threading
from typing import Optional

import numpy as np
from nav_msgs.msg import Odometry
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy

from ..flight.frames import body_rates, euler_rates, quaternion_from_rpy, rotation, rpy_from_quaternion
from ..flight.start import OdomSample
from .convert import from_time, to_time

ODOM_DEPTH = 10


def odom_qos() -> QoSProfile:
    """What the simulator publishes: reliable, volatile, a short queue (a state is soon old)."""
    return QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=ODOM_DEPTH, reliability=ReliabilityPolicy.RELIABLE,
                      durability=DurabilityPolicy.VOLATILE)


def odom_reader_qos() -> QoSProfile:
    """Best effort, so a subscriber matches sensor-data publishers (drivers, bridges) and ours."""
    return QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=ODOM_DEPTH, reliability=ReliabilityPolicy.BEST_EFFORT,
                      durability=DurabilityPolicy.VOLATILE)


class OdomError(ValueError):
    """An Odometry message that is no state of ours."""


def state_to_odometry(state, stamp: float, frame_id: str = "map", child_frame_id: str = "base_link") -> Odometry:
    x = np.asarray(state, float).reshape(12)
    msg = Odometry()
    msg.header.frame_id, msg.child_frame_id = frame_id, child_frame_id
    msg.header.stamp = to_time(stamp)
    p, o = msg.pose.pose.position, msg.pose.pose.orientation
    p.x, p.y, p.z = (float(v) for v in x[:3])
    o.x, o.y, o.z, o.w = quaternion_from_rpy(*x[3:6])
    body = child_frame_id and child_frame_id != frame_id
    lin = rotation(x[3:6]).T @ x[6:9] if body else x[6:9]
    ang = body_rates(x[3:6], x[9:12])
    if not body:
        ang = rotation(x[3:6]) @ ang
    t = msg.twist.twist
    t.linear.x, t.linear.y, t.linear.z = (float(v) for v in lin)
    t.angular.x, t.angular.y, t.angular.z = (float(v) for v in ang)
    return msg


def odometry_to_state(msg: Odometry, frame_id: Optional[str] = "map") -> tuple[np.ndarray, float]:
    """``(state (12,), stamp [s])``; OdomError for another frame or a zero quaternion.

    NaNs pass through: the caller decides (the planner falls back to its configured start)."""
    if frame_id and msg.header.frame_id and msg.header.frame_id != frame_id:
        raise OdomError(f"frame {msg.header.frame_id!r}, expected {frame_id!r} (no tf lookup here)")
    p, o, t = msg.pose.pose.position, msg.pose.pose.orientation, msg.twist.twist
    try:
        rpy = np.array(rpy_from_quaternion(o.x, o.y, o.z, o.w)) if np.isfinite([o.x, o.y, o.z, o.w]).all() \
            else np.full(3, np.nan)
    except ValueError as e:
        raise OdomError(str(e)) from None
    lin = np.array([t.linear.x, t.linear.y, t.linear.z], float)
    ang = np.array([t.angular.x, t.angular.y, t.angular.z], float)
    body = msg.child_frame_id and msg.child_frame_id != msg.header.frame_id
    if np.isfinite(rpy).all():
        rot = rotation(rpy)
        vel = rot @ lin if body else lin
        try:
            rates = euler_rates(rpy, ang if body else rot.T @ ang)
        except ValueError as e:
            raise OdomError(str(e)) from None
    else:
        vel, rates = lin, np.full(3, np.nan)
    state = np.concatenate([[p.x, p.y, p.z], rpy, vel, rates]).astype(float)
    return state, from_time(msg.header.stamp)


class OdomCache:
    """Subscribes ``odom`` on ``node`` and keeps the latest sample (thread-safe) for the next plan."""

    def __init__(self, node, *, topic: str = "odom", frame_id: str = "map", callback_group=None) -> None:
        self._node, self._frame = node, frame_id
        self._lock = threading.Lock()
        self._latest: Optional[OdomSample] = None
        self.count = 0
        self.subscription = node.create_subscription(Odometry, topic, self._on_odom, odom_reader_qos(),
                                                     callback_group=callback_group)

    def _now(self) -> float:
        return self._node.get_clock().now().nanoseconds * 1e-9

    def _on_odom(self, msg: Odometry) -> None:
        try:
            state, stamp = odometry_to_state(msg, self._frame)
            sample = OdomSample(state, stamp, self._now())
        except OdomError as e:
            sample = OdomSample(np.full(12, np.nan), from_time(msg.header.stamp), self._now(), str(e))
        with self._lock:
            self._latest = sample
            self.count += 1

    @property
    def latest(self) -> Optional[OdomSample]:
        with self._lock:
            return self._latest

    def now(self) -> float:
        return self._now()
