"""PlanResult → nav_msgs/Path and World → visualization_msgs/MarkerArray (and back, for tests)."""

from __future__ import annotations

import math

import numpy as np
from builtin_interfaces.msg import Duration, Time
from geometry_msgs.msg import PoseStamped
from nav_msgs.msg import Path
from visualization_msgs.msg import Marker, MarkerArray

from ..flight.frames import quaternion_from_rpy  # one attitude convention for plan, sim and odom


def to_time(seconds: float) -> Time:
    sec = int(math.floor(seconds))
    return Time(sec=sec, nanosec=int(round((seconds - sec) * 1e9)) % 1_000_000_000)


def from_time(t) -> float:
    return t.sec + t.nanosec * 1e-9


def plan_to_path(result, t0: float, frame_id: str = "map") -> Path:
    """Knots ``k = 0..T`` at stamps ``t0 + times[k]``, orientation from (roll, pitch, yaw)."""
    path = Path()
    path.header.frame_id = frame_id
    path.header.stamp = to_time(t0)
    for t, s in zip(np.asarray(result.times, float), np.asarray(result.states, float)):
        ps = PoseStamped()
        ps.header.frame_id = frame_id
        ps.header.stamp = to_time(t0 + float(t))
        ps.pose.position.x, ps.pose.position.y, ps.pose.position.z = (float(v) for v in s[:3])
        q = quaternion_from_rpy(float(s[3]), float(s[4]), float(s[5]))
        o = ps.pose.orientation
        o.x, o.y, o.z, o.w = q
        path.poses.append(ps)
    return path


def path_positions(path: Path) -> np.ndarray:
    """``(N, 3)`` positions of a Path."""
    return np.array([[p.pose.position.x, p.pose.position.y, p.pose.position.z] for p in path.poses],
                    float).reshape(-1, 3)


def _rgba(color, alpha: float):
    from std_msgs.msg import ColorRGBA

    r, g, b = (c / 255.0 for c in (color or (128, 128, 128))[:3])
    return ColorRGBA(r=r, g=g, b=b, a=alpha)


def world_markers(world, frame_id: str = "map", stamp: Time = None) -> MarkerArray:
    """A translucent CUBE and a text label per AP region, dark cubes for obstacles, after a
    DELETEALL, so a viewer that kept an older world's markers shows only these."""
    out = MarkerArray()
    clear = Marker(action=Marker.DELETEALL)
    clear.header.frame_id = frame_id
    clear.header.stamp = stamp or Time()
    out.markers.append(clear)
    items = [("regions", r, 0.25) for r in world.regions.values()]
    items += [("obstacles", o, 0.8) for o in world.obstacles]
    for i, (ns, region, alpha) in enumerate(items):
        lo, hi = region.box
        cube = Marker(ns=ns, id=i, type=Marker.CUBE, action=Marker.ADD, frame_locked=True)
        cube.header.frame_id = frame_id
        cube.header.stamp = stamp or Time()
        cube.pose.position.x, cube.pose.position.y, cube.pose.position.z = (float(v) for v in (lo + hi) / 2)
        cube.pose.orientation.w = 1.0
        cube.scale.x, cube.scale.y, cube.scale.z = (float(v) for v in hi - lo)
        cube.color = _rgba(region.color if ns == "regions" else (60, 60, 60), alpha)
        cube.lifetime = Duration()
        label = Marker(ns=f"{ns}_labels", id=i, type=Marker.TEXT_VIEW_FACING, action=Marker.ADD, text=region.name)
        label.header = cube.header
        label.pose.position.x, label.pose.position.y = cube.pose.position.x, cube.pose.position.y
        label.pose.position.z = float(hi[2]) + 0.2
        label.pose.orientation.w = 1.0
        label.scale.z = 0.4
        label.color = _rgba((255, 255, 255), 1.0)
        out.markers.extend([cube, label])
    return out
