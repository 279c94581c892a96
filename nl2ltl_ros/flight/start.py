"""Where a plan starts: the robot's odometry when it is fresh and valid, else the configured start.

:func:`choose_start` is the planner node's rule (ROS-free, so it is tested on its own):

1. a start given with the request wins (``request``);
2. a fresh odometry state, inside the map and finite, is used (``odom``);
3. otherwise the configured start, then the world's (``config``), with the reason why the
   odometry was not used (none received, stale, invalid, outside the map, disabled).
"""

from __future__ import annotations

import enum
import math
from dataclasses import dataclass
from typing import Optional, Sequence

import numpy as np


class StartSource(str, enum.Enum):
    ODOM = "odom"
    CONFIG = "config"
    REQUEST = "request"


@dataclass(frozen=True)
class OdomSample:
    """A state read from odometry: ``state (12,)``, its stamp and when it arrived [s, node clock]."""

    state: np.ndarray
    stamp: float
    received: float
    problem: str = ""  # why the message could not be read as a state (wrong frame, zero quaternion)


@dataclass(frozen=True)
class StartChoice:
    state: np.ndarray  # (12,)
    source: StartSource
    reason: str  # empty when the odometry was used or a start came with the request

    def to_payload(self) -> dict:
        """The plan_status fields ``start``, ``start_source``, ``start_reason``."""
        return {"start": [float(v) for v in self.state], "start_source": self.source.value,
                "start_reason": self.reason}


def _state(values: Sequence[float]) -> np.ndarray:
    s = np.asarray(values, float).reshape(-1)
    return np.concatenate([s, np.zeros(9)]) if s.shape == (3,) else s


def requested_start_problem(values: Sequence[float], world) -> str:
    """Why a start sent with the request cannot be used (empty when it can): it must be 3 numbers
    (a position, at rest) or 12 (the state), finite, with the position inside the map."""
    try:
        x = np.asarray(values, float).reshape(-1)
    except (TypeError, ValueError):
        return "start is not a list of numbers"
    if x.shape not in ((3,), (12,)):
        return f"start has {x.size} numbers: give 3 (position) or 12 (state)"
    if not np.all(np.isfinite(x)):
        return "start holds NaN or infinite values"
    if not world.in_bounds(x[:3]):
        return (f"start position {np.round(x[:3], 3).tolist()} is outside the map bounds "
                f"{world.lower.tolist()}..{world.upper.tolist()}")
    return ""


def choose_start(*, odom: Optional[OdomSample], now: float, timeout: float, world,
                 configured: Sequence[float] = (), requested: Optional[Sequence[float]] = None) -> StartChoice:
    """The start state of the next plan and where it came from (see the module docstring)."""
    if requested is not None:
        return StartChoice(_state(requested), StartSource.REQUEST, "")
    fallback = _state(configured if len(configured) else world.start)

    def config(why: str) -> StartChoice:
        return StartChoice(fallback, StartSource.CONFIG, why)

    if not timeout > 0:
        return config("odometry not used (odom_timeout is 0)")
    if odom is None:
        return config("no odometry received on odom")
    if odom.problem:
        return config(f"odometry is invalid: {odom.problem}")
    x = np.asarray(odom.state, float)
    if x.shape != (12,) or not np.all(np.isfinite(x)):
        return config("odometry is invalid: NaN or infinite values")
    stamp = odom.stamp if odom.stamp > 0 else odom.received  # unstamped: by arrival time
    age = now - stamp
    if not math.isfinite(age) or age > timeout:
        return config(f"odometry is stale: {age:.2f} s old (odom_timeout {timeout:g} s)")
    if not world.in_bounds(x[:3]):
        return config(f"odometry position {np.round(x[:3], 3).tolist()} is outside the map bounds "
                      f"{world.lower.tolist()}..{world.upper.tolist()}")
    return StartChoice(x.copy(), StartSource.ODOM, "")
