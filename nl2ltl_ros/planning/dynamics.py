"""12D double-integrator quadrotor model and its exact discretisation.

State ``x ∈ R^12`` (shape ``(12,)``), control ``u ∈ R^6`` (shape ``(6,)``)::

    x = [p (3), θ (3), ṗ (3), θ̇ (3)]     p position [m], θ roll/pitch/yaw [rad]
    u = [p̈ (3), θ̈ (3)]                   linear and angular accelerations

Continuous time ``ẋ = A_c x + B_c u`` with ``A_c = [[0, I6], [0, 0]]`` and
``B_c = [[0], [I6]]``.  Under a zero-order hold (``u`` constant on each step of
length ``dt``) the exact discretisation ``A = e^{A_c dt}``,
``B = ∫_0^dt e^{A_c s} ds B_c`` is, because ``A_c² = 0``::

    A = [[I6, dt·I6], [0, I6]]          B = [[dt²/2·I6], [dt·I6]]

so ``x_{k+1} = A x_k + B u_k``.  Inside a step, at ``τ ∈ [0, dt]``,
``q(τ) = q_k + τ q̇_k + τ²/2 u_k`` (``q`` = the 6 configuration coordinates):
a quadratic Bézier curve with control points ``q_k``, ``q_k + dt/2·q̇_k``,
``q_{k+1}``.  The whole step therefore lies in the convex hull of those three
points, which the encoding uses to bound the continuous trajectory exactly.
"""

from __future__ import annotations

import numpy as np

NX, NU, NQ = 12, 6, 6
POS = slice(0, 3)
ATT = slice(3, 6)
VEL = slice(6, 9)
RATE = slice(9, 12)
CONFIG = slice(0, 6)
DCONFIG = slice(6, 12)


def continuous_matrices() -> tuple[np.ndarray, np.ndarray]:
    """``(A_c (12, 12), B_c (12, 6))`` of ``ẋ = A_c x + B_c u``."""
    a = np.zeros((NX, NX))
    a[:NQ, NQ:] = np.eye(NQ)
    b = np.zeros((NX, NU))
    b[NQ:, :] = np.eye(NQ)
    return a, b


def discretize(dt: float) -> tuple[np.ndarray, np.ndarray]:
    """Exact zero-order-hold ``(A (12, 12), B (12, 6))`` for step ``dt`` [s]."""
    if not dt > 0:
        raise ValueError(f"dt must be > 0, got {dt}")
    a = np.eye(NX)
    a[:NQ, NQ:] = dt * np.eye(NQ)
    b = np.zeros((NX, NU))
    b[:NQ, :] = 0.5 * dt * dt * np.eye(NQ)
    b[NQ:, :] = dt * np.eye(NQ)
    return a, b


def start_state(start) -> np.ndarray:
    """A 12D state from a position ``(3,)`` (at rest, level) or a full ``(12,)`` state."""
    s = np.asarray(start, dtype=float).reshape(-1)
    if s.shape == (3,):
        x = np.zeros(NX)
        x[POS] = s
        return x
    if s.shape == (NX,):
        return s.copy()
    raise ValueError(f"a start is 3 (position) or 12 (state) numbers, got {s.size}")


def rollout(x0: np.ndarray, inputs: np.ndarray, dt: float) -> np.ndarray:
    """Knot states ``(T+1, 12)`` from ``x0 (12,)`` and ``inputs (T, 6)``."""
    a, b = discretize(dt)
    xs = [np.asarray(x0, dtype=float)]
    for u in np.asarray(inputs, dtype=float).reshape(-1, NU):
        xs.append(a @ xs[-1] + b @ u)
    return np.array(xs)


def sample(states: np.ndarray, inputs: np.ndarray, dt: float, per_step: int) -> tuple[np.ndarray, np.ndarray]:
    """Dense re-sampling of the continuous ZOH trajectory.

    ``states (T+1, 12)``, ``inputs (T, 6)`` → ``(τ (T·S,), x(τ) (T·S, 12))`` with
    ``S = per_step`` samples per step at ``τ = k·dt + j·dt/S``, ``j = 0..S-1``
    (the knot itself first), from the closed form of each step.
    """
    states = np.asarray(states, dtype=float)
    inputs = np.asarray(inputs, dtype=float)
    steps = inputs.shape[0]
    taus = np.arange(per_step) * (dt / per_step)  # (S,)
    xk = states[:steps, None, :]  # (T, 1, 12)
    uk = inputs[:, None, :]  # (T, 1, 6)
    t = taus[None, :, None]  # (1, S, 1)
    q = xk[..., :NQ] + t * xk[..., NQ:] + 0.5 * t * t * uk
    dq = xk[..., NQ:] + t * uk
    dense = np.concatenate([q, dq], axis=-1).reshape(steps * per_step, NX)
    times = (np.arange(steps)[:, None] * dt + taus[None, :]).reshape(-1)
    return times, dense


class DoubleIntegrator:
    """The motion model the planner injects into the encoder and the verifier.

    A model gives (numpy) ``discretize``/``rollout``/``sample`` for checking plans and
    ``milp(opti, x0, T, cfg, lower, upper, hover, binary)`` → :class:`~.motion.Trajectory`
    for the MILP: knots, inputs, objective, lasso, and per step the points whose convex
    hull holds the continuous position path (here the quadratic Bézier control points).
    The region constraints only use that hull, so another model with the same guarantee
    plugs in without touching :mod:`.encoding` (as stlpy takes its ``LinearSystem``).
    """

    nx, nu = NX, NU

    def discretize(self, dt: float) -> tuple[np.ndarray, np.ndarray]:
        return discretize(dt)

    def rollout(self, x0: np.ndarray, inputs: np.ndarray, dt: float) -> np.ndarray:
        return rollout(x0, inputs, dt)

    def sample(self, states: np.ndarray, inputs: np.ndarray, dt: float, per_step: int):
        return sample(states, inputs, dt, per_step)

    def milp(self, opti, x0: np.ndarray, T: int, cfg, lower: np.ndarray, upper: np.ndarray, hover: bool, binary):
        from .motion import double_integrator_milp  # casadi only from here on

        return double_integrator_milp(opti, x0, T, cfg, lower, upper, hover, binary)


DOUBLE_INTEGRATOR = DoubleIntegrator()
