"""Where a plan starts: the robot's odometry when it is fresh and valid, else the configured start.

:func:`choose_start` is the planner node's rule (ROS-free, so it is tested on its own):

1. a start given with the request wins (``request``);
2. a fresh odometry state (stamped, not in the future), finite, inside the map and within the
   planner's limits, is used (``odom``);
3. otherwise the configured start, then the world's (``config``), with the reason why the
   odometry was not used (none received, stale, unstamped, stamped in the future, invalid,
   outside the map or the limits, disabled).

:func:`start_problem` is the one validator of start states (a request's, odometry's, the
``start`` parameter): which bound a state breaks, or nothing.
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


#: how far in the future [s] a stamp may lie (clocks of two processes or machines): later ones are refused
MAX_CLOCK_SKEW_S = 0.5
#: largest magnitude of any number of a start state: far beyond any map or limit, far below float overflow
MAX_START_MAGNITUDE = 1e9
#: limits closer than this (relative, plus the same absolute) count as at the limit (solver round-off)
LIMIT_TOL = 1e-6

_AXES = ("x", "y", "z")
_PARTS = ((slice(6, 9), ("velocity x", "velocity y", "velocity z"), "m/s", "max_velocity"),
          (slice(3, 6), ("roll", "pitch", "yaw"), "rad", "max_attitude"),
          (slice(9, 12), ("roll rate", "pitch rate", "yaw rate"), "rad/s", "max_attitude_rate"))


def _num(v) -> str:
    """A number for a message: never ``inf`` for a finite one, never an OverflowError."""
    try:
        return f"{float(v):g}"
    except OverflowError:
        return "a number over 1e308"


def _state(values: Sequence[float]) -> np.ndarray:
    s = np.asarray(values, float).reshape(-1)
    return np.concatenate([s, np.zeros(9)]) if s.shape == (3,) else s


def start_numbers_problem(values, what: str = "start") -> str:
    """Why ``values`` is no start state as numbers (empty when it is one): 3 (a position, at rest)
    or 12 (the state) real numbers, finite and at most :data:`MAX_START_MAGNITUDE` in size.

    Checked element by element before any conversion, so a 401-digit integer from JSON is
    refused here instead of raising OverflowError in ``float()``.  (What the translator can check
    without the world; :func:`start_problem` adds the map and the limits.)"""
    if isinstance(values, np.ndarray):
        values = values.reshape(-1).tolist()
    if isinstance(values, (str, bytes)) or not isinstance(values, (list, tuple)):
        return f"{what} is not a list of numbers"
    if not all(isinstance(v, (int, float, np.integer, np.floating)) and not isinstance(v, (bool, np.bool_))
               for v in values):
        return f"{what} is not a list of numbers"
    if len(values) not in (3, 12):
        return f"{what} has {len(values)} numbers: give 3 (position) or 12 (state)"
    for i, v in enumerate(values):
        if isinstance(v, (float, np.floating)) and not math.isfinite(v):
            return f"{what} holds NaN or infinite values"
    for i, v in enumerate(values):
        if abs(v) > MAX_START_MAGNITUDE:  # exact for Python ints of any size
            return f"{what}[{i}] = {_num(v)} is too large (numbers of a start state are at most 1e9 in size)"
    return ""


def start_problem(values, world, limits=None, what: str = "start") -> str:
    """The one validator of start states (a request's, odometry's, the configured one): empty when
    ``values`` can start a plan, else which bound it breaks.

    Numbers first (:func:`start_numbers_problem`), then the position inside the map bounds
    (naming the coordinate and the bound) and outside every obstacle, then, when ``limits`` (a
    PlannerConfig or anything with ``max_velocity``, ``max_attitude``, ``max_attitude_rate``) is
    given, each velocity, attitude and attitude rate within its per-axis limit: "start state
    outside the limits: ...", since the planner could only answer such a start "infeasible"."""
    problem = start_numbers_problem(values, what)
    if problem:
        return problem
    x = _state(np.asarray(values, float).reshape(-1) if not isinstance(values, (list, tuple))
               else [float(v) for v in values])
    p = x[:3]
    lo, hi = np.asarray(world.lower, float), np.asarray(world.upper, float)
    for i in range(3):
        if not lo[i] <= p[i] <= hi[i]:
            side, bound = ("below", "min") if p[i] < lo[i] else ("above", "max")
            return (f"{what} position {[round(float(v), 3) for v in p]} is outside the map bounds "
                    f"{lo.tolist()}..{hi.tolist()}: {_AXES[i]} = {_num(p[i])} is {side} the map's "
                    f"{bound} {_AXES[i]} {_num(lo[i] if bound == 'min' else hi[i])}")
    hit = world.in_obstacle(p) if hasattr(world, "in_obstacle") else None
    if hit:
        return f"{what} position {[round(float(v), 3) for v in p]} is inside obstacle {hit}"
    if limits is None:
        return ""
    for part, labels, unit, field in _PARTS:
        limit = getattr(limits, field, None)
        if limit is None:
            continue
        limit = float(limit)
        for label, v in zip(labels, x[part]):
            if abs(v) > limit * (1 + LIMIT_TOL) + LIMIT_TOL:
                return f"{what} state outside the limits: {label} {_num(v)} {unit} exceeds {field} {_num(limit)}"
    return ""


def requested_start_problem(values: Sequence[float], world, limits=None) -> str:
    """Why a start sent with the request cannot be used (empty when it can): :func:`start_problem`."""
    return start_problem(values, world, limits)


def odom_stamp_problem(stamp: float, now: float, timeout: float) -> str:
    """Why odometry stamped ``stamp`` cannot start a plan at ``now`` (empty when it is fresh): an
    unstamped (zero) or negative stamp has no age, a stamp more than :data:`MAX_CLOCK_SKEW_S`
    ahead of the clock is no measurement of now (a sample stamped 2038 would otherwise never go
    stale), and one older than ``timeout`` is stale."""
    if not math.isfinite(stamp) or stamp <= 0:
        return f"odometry is unstamped (stamp {stamp:g}): its age is unknown"
    age = now - stamp
    if not math.isfinite(age):
        return "odometry is stale: its age is unknown"
    if age < -MAX_CLOCK_SKEW_S:
        return (f"odometry is stamped {-age:.2f} s in the future (clock skew over {MAX_CLOCK_SKEW_S:g} s): "
                "not trusted")
    if age > timeout:
        return f"odometry is stale: {age:.2f} s old (odom_timeout {timeout:g} s)"
    return ""


def choose_start(*, odom: Optional[OdomSample], now: float, timeout: float, world,
                 configured: Sequence[float] = (), requested: Optional[Sequence[float]] = None,
                 limits=None) -> StartChoice:
    """The start state of the next plan and where it came from (see the module docstring).

    ``limits``: the planner's (its config): odometry breaking them is not used, by the same
    validator as a requested start (:func:`start_problem`)."""
    if requested is not None:
        return StartChoice(_state([float(v) for v in requested]), StartSource.REQUEST, "")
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
    stale = odom_stamp_problem(float(odom.stamp), now, timeout)
    if stale:
        return config(stale)
    problem = start_problem(x, world, limits, what="odometry")
    if problem:
        return config(problem)
    return StartChoice(x.copy(), StartSource.ODOM, "")
