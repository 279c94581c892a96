"""The double integrator's part of the MILP (CasADi): knots, inputs, limits, lasso, objective.

:class:`~.dynamics.DoubleIntegrator` hands this to :func:`~.encoding.build`; the encoder
sees only a :class:`Trajectory`: the knot states and inputs, the L1 effort, the loop
selector λ, and three ``(3, T)`` point sets ``P`` (knot ``k``), ``P1`` (Bézier mid point
``p_k + dt/2·v_k``) and ``P2`` (knot ``k+1``) whose convex hull holds the continuous
path of step ``k`` (see :mod:`.dynamics`).
"""

from __future__ import annotations

from dataclasses import dataclass

import casadi as ca
import numpy as np


@dataclass
class Trajectory:
    """MILP variables of a motion model: ``X (12, T+1)``, ``U (6, T)``, ``lam (T,)``, hull points."""

    X: ca.MX
    U: ca.MX
    lam: ca.MX
    objective: ca.MX
    P: ca.MX
    P1: ca.MX
    P2: ca.MX


def double_integrator_milp(opti: ca.Opti, x0: np.ndarray, T: int, cfg, lower: np.ndarray, upper: np.ndarray,
                           hover: bool, binary) -> Trajectory:
    """Knots, inputs, limits, lasso and the L1 objective of the 12D double integrator.

    The attitude channel is decoupled from position and from every AP, so when the
    start is level and at rest (θ = θ̇ = 0) the optimum keeps it at 0 and only the
    translational 6D part enters the MILP (attitude rows are constant zeros).
    Otherwise all 12 states are optimised.  ``binary(n)`` makes the λ binaries.
    """
    o, c = opti, cfg
    full = bool(np.any(x0[3:6]) or np.any(x0[9:12]))
    ch = [0, 1, 2, 3, 4, 5] if full else [0, 1, 2]  # configuration coordinates optimised
    nq = len(ch)
    Q, DQ, W = o.variable(nq, T + 1), o.variable(nq, T + 1), o.variable(nq, T)
    zeros = lambda n: ca.DM.zeros(3, n)  # noqa: E731
    if full:
        X, U = ca.vertcat(Q, DQ), W
    else:
        X = ca.vertcat(Q, zeros(T + 1), DQ, zeros(T + 1))
        U = ca.vertcat(W, zeros(T))
    q0 = np.concatenate([x0[ch], x0[[6 + i for i in ch]]])
    o.subject_to(ca.vertcat(Q[:, 0], DQ[:, 0]) == q0)
    o.subject_to(ca.vec(Q[:, 1:]) == ca.vec(Q[:, :T] + c.dt * DQ[:, :T] + 0.5 * c.dt ** 2 * W))
    o.subject_to(ca.vec(DQ[:, 1:]) == ca.vec(DQ[:, :T] + c.dt * W))
    P, V = Q[0:3, :], DQ[0:3, :]
    P1 = P[:, :T] + 0.5 * c.dt * V[:, :T]
    lo, hi = ca.repmat(ca.DM(lower), 1, T), ca.repmat(ca.DM(upper), 1, T)
    o.subject_to(o.bounded(ca.vec(lo), ca.vec(P[:, 1:]), ca.vec(hi)))
    o.subject_to(o.bounded(ca.vec(lo), ca.vec(P1), ca.vec(hi)))
    o.subject_to(o.bounded(-c.max_velocity, ca.vec(V[:, 1:]), c.max_velocity))
    o.subject_to(o.bounded(-c.max_acceleration, ca.vec(W[0:3, :]), c.max_acceleration))
    ranges = [np.asarray(upper) - np.asarray(lower)]
    vel_ranges = [[2 * c.max_velocity] * 3]
    if full:
        th, om = Q[3:6, :], DQ[3:6, :]
        o.subject_to(o.bounded(-c.max_attitude, ca.vec(th[:, 1:]), c.max_attitude))
        o.subject_to(o.bounded(-c.max_attitude, ca.vec(th[:, :T] + 0.5 * c.dt * om[:, :T]), c.max_attitude))
        o.subject_to(o.bounded(-c.max_attitude_rate, ca.vec(om[:, 1:]), c.max_attitude_rate))
        o.subject_to(o.bounded(-c.max_attitude_accel, ca.vec(W[3:6, :]), c.max_attitude_accel))
        ranges.append([2 * c.max_attitude] * 3)
        vel_ranges.append([2 * c.max_attitude_rate] * 3)
    Z = ca.vertcat(Q, DQ)
    if hover:
        lam = ca.DM.zeros(T)
        lam[T - 1] = 1
        o.subject_to(Z[:, T] == Z[:, T - 1])
    else:
        lam = binary(T)
        o.subject_to(ca.sum1(lam) == 1)
        mx = np.concatenate(ranges + vel_ranges)
        gap = ca.repmat(Z[:, T], 1, T) - Z[:, :T]
        slack = ca.mtimes(ca.DM(mx), (1 - lam).T)
        o.subject_to(ca.vec(gap) <= ca.vec(slack))
        o.subject_to(ca.vec(gap) >= -ca.vec(slack))
    S = o.variable(nq, T)
    o.subject_to(ca.vec(S) >= ca.vec(W))
    o.subject_to(ca.vec(S) >= -ca.vec(W))
    objective = c.dt * ca.sum1(ca.sum2(S))
    return Trajectory(X, U, lam, objective, P[:, :T], P1, P[:, 1:])
