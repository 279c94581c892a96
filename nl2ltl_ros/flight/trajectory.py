"""Follow a plan by its time stamps: the plan's own double-integrator motion, then a hold.

A Path carries the knots of a plan, configurations ``q_k = (p_k, θ_k) (6,)`` at stamps
``t_k``, but no velocities.  Under the planner's zero-order hold (see
:mod:`nl2ltl_ros.planning.dynamics`) each step is ``q(τ) = q_k + τ q̇_k + τ²/2 u_k``, so
the start velocity ``q̇_0`` fixes the rest::

    u_k = 2 (q_{k+1} − q_k − Δ_k q̇_k) / Δ_k²,     q̇_{k+1} = q̇_k + Δ_k u_k

With the plan's own start velocity this reproduces the planned trajectory exactly, between
knots too, so the simulated motion is dynamically feasible and passes through every knot
on time.  After the last stamp the drone holds the last pose at rest.
"""

from __future__ import annotations

import threading
from dataclasses import dataclass
from typing import Optional

import numpy as np

NX, NQ = 12, 6


class TrajectoryError(ValueError):
    """Knots that cannot be followed (too few, stamps not increasing, not finite)."""


@dataclass(frozen=True)
class Trajectory:
    """Knots ``times (N,)`` [s, absolute], ``q (N, 6)``, ``dq (N, 6)`` and accelerations ``u (N-1, 6)``."""

    times: np.ndarray
    q: np.ndarray
    dq: np.ndarray
    u: np.ndarray

    @classmethod
    def from_knots(cls, times, configs, start_velocity=None) -> "Trajectory":
        """Knots of a plan (``configs (N, 6)``: position + roll/pitch/yaw) from rest or ``start_velocity (6,)``."""
        t = np.asarray(times, float).reshape(-1)
        q = np.asarray(configs, float).reshape(-1, NQ)
        if len(t) != len(q) or len(t) < 2:
            raise TrajectoryError(f"a trajectory needs at least 2 knots with stamps, got {len(q)} knots, "
                                  f"{len(t)} stamps")
        if not (np.all(np.isfinite(t)) and np.all(np.isfinite(q))):
            raise TrajectoryError("knots or stamps are not finite")
        steps = np.diff(t)
        if np.any(steps <= 0):
            raise TrajectoryError(f"stamps must increase; step {int(np.argmin(steps))} is {steps.min():.3g} s")
        q = q.copy()
        q[:, 3:6] = np.unwrap(q[:, 3:6], axis=0)  # a yaw crossing ±π is a small turn, not a spin
        dq = np.zeros_like(q)
        dq[0] = np.zeros(NQ) if start_velocity is None else np.asarray(start_velocity, float).reshape(NQ)
        u = np.zeros((len(t) - 1, NQ))
        for k, h in enumerate(steps):
            u[k] = 2.0 * (q[k + 1] - q[k] - h * dq[k]) / (h * h)
            dq[k + 1] = dq[k] + h * u[k]
        return cls(t, q, dq, u)

    @property
    def start_time(self) -> float:
        return float(self.times[0])

    @property
    def end_time(self) -> float:
        return float(self.times[-1])

    def state_at(self, t: float) -> np.ndarray:
        """The 12D state ``(p, θ, ṗ, θ̇)`` at time ``t``: knot 0 before, the motion between, a hold after."""
        x = np.zeros(NX)
        if t >= self.times[-1]:
            x[:NQ] = self.q[-1]  # hold: last pose, at rest
            return x
        if t <= self.times[0]:
            x[:NQ], x[NQ:] = self.q[0], self.dq[0]
            return x
        k = int(np.searchsorted(self.times, t, side="right") - 1)
        tau = t - self.times[k]
        x[:NQ] = self.q[k] + tau * self.dq[k] + 0.5 * tau * tau * self.u[k]
        x[NQ:] = self.dq[k] + tau * self.u[k]
        return x


class SimDrone:
    """A drone that follows the latest trajectory by its stamps and holds where the last one ended.

    Thread-safe: a ROS timer reads :meth:`state` while a subscription calls :meth:`follow`.
    """

    def __init__(self, start) -> None:
        s = np.asarray(start, float).reshape(-1)
        if s.shape == (3,):
            s = np.concatenate([s, np.zeros(NX - 3)])
        if s.shape != (NX,) or not np.all(np.isfinite(s)):
            raise ValueError(f"a start is 3 (position) or 12 (state) finite numbers, got {s.size}")
        self._hold = s.copy()
        self._hold[NQ:] = 0.0  # the sim starts at rest
        self._traj: Optional[Trajectory] = None
        self._before: Optional[Trajectory] = None  # still flown until the new one's first stamp
        self._lock = threading.Lock()
        self.followed = 0

    def state(self, t: float) -> np.ndarray:
        with self._lock:
            return self._state(t)

    def _state(self, t: float) -> np.ndarray:
        if self._traj is not None and t >= self._traj.start_time:
            return self._traj.state_at(t)
        if self._before is not None:
            return self._before.state_at(t)
        return self._hold.copy()

    def follow(self, times, configs) -> Trajectory:
        """Take over new knots; the start velocity is the drone's own at the first stamp.

        A plan made from this drone's odometry starts where the drone is, so the motion is
        continuous; a plan from elsewhere (the configured start) makes the drone jump to it
        at its first stamp, as a simulator may.
        """
        with self._lock:
            t0 = float(np.asarray(times, float).reshape(-1)[0]) if len(times) else 0.0
            v0 = self._state(t0)[NQ:]
            traj = Trajectory.from_knots(times, configs, v0)
            if self._traj is not None:
                self._before = self._traj
            self._traj = traj
            self.followed += 1
            return traj

    def knots_between(self, t_a: float, t_b: float) -> list[float]:
        """Stamps of the followed knots in the open interval ``(t_a, t_b)``: the sim reports the
        state at each of them too, so the flown trace holds every instant the planner verified."""
        with self._lock:
            traj = self._traj
        if traj is None:
            return []
        ts = traj.times
        return [float(t) for t in ts[(ts > t_a) & (ts < t_b)]]

    @property
    def trajectory(self) -> Optional[Trajectory]:
        with self._lock:
            return self._traj
