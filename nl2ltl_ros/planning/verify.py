"""Independent check of a plan: dynamics, bounds, obstacles and the formula.

Nothing here uses the MILP encoding.  Given knots ``states (T+1, 12)``,
``inputs (T, 6)`` and the loop index ``l``:

* dynamics: ``x_0`` = start, ``x_{k+1} = A x_k + B u_k``, ``x_T = x_l``;
* limits on v, θ, θ̇, u at the knots and on the densely re-sampled path
  (``S`` samples per step from the closed-form ZOH solution), map bounds and
  obstacles on the dense path;
* regions are closed (``world.BOUNDARY_TOL``): a sample on a face two regions share is in both;
* the formula on the **knot trace** ``w_k = valuation(p_k)``, ``k = 0..T-1``,
  with lasso semantics (loop start ``l``), by :func:`nl2ltl_ros.ltl.trace.evaluate`;
* the formula on the **dense trace** (``T·S`` samples, loop start ``l·S``).  For
  formulas without ``X`` (stutter-invariant), a dense trace that agrees with
  the knots satisfies φ exactly when the knot trace does; a failure means the
  continuous path visits valuations between knots that break φ (corner
  cutting through a region to avoid, leaving a ``G`` region).  ``X`` counts
  steps, so formulas with ``X`` are checked on the knots only.
"""

from __future__ import annotations

import numpy as np

from ..ltl.ast import Formula, Unary, subformulas
from ..ltl.grammar import Op
from ..ltl.trace import evaluate
from .config import PlannerConfig
from .dynamics import ATT, DOUBLE_INTEGRATOR, POS, RATE, VEL
from .world import World

TOL = 1e-5


def _first_bad(values: np.ndarray, limit: float) -> int:
    bad = np.flatnonzero(np.abs(values).max(axis=-1) > limit * (1 + TOL) + TOL)
    return int(bad[0]) if len(bad) else -1


def verify_plan(formula: Formula, world: World, cfg: PlannerConfig, states: np.ndarray,
                inputs: np.ndarray, loop_index: int, x0: np.ndarray, dynamics=DOUBLE_INTEGRATOR) -> list[str]:
    """All violations found (empty list = the plan is correct) under the motion model ``dynamics``."""
    out: list[str] = []
    states, inputs = np.asarray(states, float), np.asarray(inputs, float)
    T = inputs.shape[0]
    if states.shape != (T + 1, 12) or inputs.shape != (T, 6) or not 0 <= loop_index < T:
        return [f"malformed plan: states {states.shape}, inputs {inputs.shape}, loop {loop_index}"]
    dt = cfg.dt
    a, b = dynamics.discretize(dt)
    scale = 1.0 + np.abs(states).max()
    if np.abs(states[0] - x0).max() > TOL * scale:
        out.append("dynamics: the plan does not start at the start state")
    resid = np.abs(states[1:] - (states[:-1] @ a.T + inputs @ b.T)).max(axis=1)
    if resid.max() > 1e-4 * scale:
        out.append(f"dynamics: x_(k+1) != A x_k + B u_k at step {int(np.argmax(resid))} "
                   f"(residual {resid.max():.2e})")
    if np.abs(states[T] - states[loop_index]).max() > 1e-4 * scale:
        out.append(f"lasso: x_T != x_l for l={loop_index}")
    times, dense = dynamics.sample(states, inputs, dt, cfg.dense_samples)
    for name, sl, lim, arr in (("velocity", VEL, cfg.max_velocity, dense),
                               ("attitude", ATT, cfg.max_attitude, dense),
                               ("attitude rate", RATE, cfg.max_attitude_rate, dense),
                               ("acceleration", slice(0, 3), cfg.max_acceleration, inputs),
                               ("angular acceleration", slice(3, 6), cfg.max_attitude_accel, inputs)):
        k = _first_bad(arr[:, sl], lim)
        if k >= 0:
            at = f"t={times[k]:.2f} s" if arr is dense else f"step {k}"
            out.append(f"limits: {name} above {lim:g} at {at}")
    pos = dense[:, POS]
    outside = np.flatnonzero(np.any(pos < world.lower - TOL, axis=1) | np.any(pos > world.upper + TOL, axis=1))
    if len(outside):
        out.append(f"bounds: the path leaves the map at t={times[outside[0]]:.2f} s")
    for o in world.obstacles:
        hit = np.flatnonzero(o.contains(pos, -TOL))
        if len(hit):
            out.append(f"obstacle: the path enters {o.name} at t={times[hit[0]]:.2f} s")
    knots = world.valuations(states[:T, POS])
    if not evaluate(formula, knots, loop_start=loop_index):
        out.append("formula: false on the knot trace (lasso)")
    elif not any(isinstance(g, Unary) and g.op is Op.NEXT for g in subformulas(formula)):
        dense_vals = world.valuations(pos)
        if not evaluate(formula, dense_vals, loop_start=loop_index * cfg.dense_samples):
            seen = set(knots)
            odd = [i for i, v in enumerate(dense_vals) if v not in seen]
            when = f"; e.g. at t={times[odd[0]]:.2f} s the path is in {{{', '.join(sorted(dense_vals[odd[0]]))}}}" if odd else ""
            out.append("formula: false on the dense re-sampling between knots (corner cutting)" + when)
    return out


def plan_robustness(formula: Formula, world: World, cfg: PlannerConfig, states: np.ndarray, inputs: np.ndarray,
                    loop_index: int, dynamics=DOUBLE_INTEGRATOR) -> float:
    """The plan's space robustness [m] for ``formula`` (:func:`~.robust.space_robustness`): STL
    robustness of the signed distances to the atoms' regions on the dense path (the knots for
    ``X``); every steady offset of the whole plan shorter than it keeps the formula true there."""
    from .robust import space_robustness

    return space_robustness(formula, world, states, inputs, loop_index, cfg.dt, cfg.dense_samples, dynamics)
