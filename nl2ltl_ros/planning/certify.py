"""The planner's last stage: a solve outcome → :class:`~.results.PlanResult`.

The outcome's status is mapped to a :class:`~.results.PlanStatus`, the plan is verified
independently (:mod:`.verify`; a plan that fails is returned as ERROR with the violations, never
as a success), and a proven lower bound gives the certified gap.  A coarse-to-fine plan is
OPTIMAL only when that bound proves it within ``mip_gap`` (:func:`certify`).
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass

import numpy as np

from ..ltl.ast import Formula
from .config import PlannerConfig
from .results import ErrorKind, PlanResult, PlanStatus, Timing
from .verify import verify_plan
from .world import World


@dataclass
class Attempt:
    """What the search ended with: the outcome, the loop kind, whether it came from the shortcut."""

    out: "object"  # solve.SolveOutcome (casadi is imported only when a model is built)
    hover: bool
    refined: bool = False
    note: str = ""


def finish(formula: Formula, world: World, dynamics, cfg: PlannerConfig, x0: np.ndarray, attempt: Attempt,
           timing: Timing, result, t_call: float) -> PlanResult:
    """Status from the outcome, verification, certified gap (``result``: the planner's
    ``PlanResult`` factory, which adds the call's formula, horizon and timing)."""
    from .solve import Outcome

    out, hover, note = attempt.out, attempt.hover, attempt.note
    sizes = out.sizes
    if out.outcome is Outcome.INFEASIBLE:
        return result(PlanStatus.INFEASIBLE, f"no trajectory of {cfg.horizon} steps x {cfg.dt:g} s satisfies it "
                      f"(regions closed, outside counting {cfg.margin:g} m away) within the speed and "
                      f"acceleration limits ({cfg.solver} proved the MILP infeasible){note}", **sizes)
    if out.outcome is Outcome.TIMEOUT:
        return result(PlanStatus.TIMEOUT, f"no plan found within the time limit of {cfg.time_limit:g} s: "
                      f"{out.message} (time: {timing.where(time.perf_counter() - t_call)}){note}", **sizes)
    if out.outcome in (Outcome.FAILED, Outcome.BUILD_FAILED):
        kind = ErrorKind.BUILD_FAILED if out.outcome is Outcome.BUILD_FAILED else ErrorKind.SOLVER_FAILED
        return result(PlanStatus.ERROR, out.message, error_kind=kind, **sizes)
    states, inputs = out.X.T.copy(), out.U.T.copy()
    loop = int(np.argmax(out.lam))
    with timing.stage("verify"):
        violations = verify_plan(formula, world, cfg, states, inputs, loop, x0, dynamics)
    plan = dict(times=np.arange(cfg.horizon + 1) * cfg.dt, states=states, inputs=inputs, loop_index=loop,
                objective=out.objective, violations=violations, verified=not violations, **sizes)
    if violations:
        return result(PlanStatus.ERROR, "the solver's plan failed verification: " + "; ".join(violations),
                      error_kind=ErrorKind.VERIFICATION_FAILED, **plan)
    lb = lower_bound(formula, world, cfg, x0, hover, out)
    loop_kind = "hover at the end" if hover else "loop chosen by the solver"
    if attempt.refined:
        status, why = certify(out.objective, lb, cfg)
    else:
        status = PlanStatus.OPTIMAL if out.outcome is Outcome.OPTIMAL else PlanStatus.FEASIBLE
        why = (f"optimal within the {cfg.mip_gap:g} MIP gap" if status is PlanStatus.OPTIMAL
               else f"best plan at the solver's limit, not proven optimal: {out.message}")
    return result(status, f"plan found and verified ({why}; {loop_kind})", lower_bound=lb, **plan)


def lower_bound(formula: Formula, world: World, cfg: PlannerConfig, x0: np.ndarray, hover: bool, out) -> float:
    """The best proven bound: the solver's (full models only) or the geometric effort bound.

    Both bound the problem the plan solves: with ``loop: auto`` that is the hover problem when
    the plan hovers (hover is tried first), else the free-loop one."""
    lb = out.dual_bound if math.isfinite(out.dual_bound) else 0.0
    lb = max(lb, np.nan_to_num(effort_bound(formula, world, cfg, x0, hover)))
    return lb if lb > 0 else math.nan


def effort_bound(formula: Formula, world: World, cfg: PlannerConfig, x0: np.ndarray, hover: bool) -> float:
    """The geometric effort bound (:func:`~.bounds.effort_lower_bound`) from a start at rest, else NaN."""
    if np.any(x0[6:9]):
        return math.nan
    from .bounds import effort_lower_bound

    lb = effort_lower_bound(formula, world, x0[:3], cfg.horizon, cfg.dt, hover=hover)
    return lb if lb > 0 else math.nan


def certified_target(lb: float, cfg: PlannerConfig) -> float:
    """The objective at and below which :func:`certify` calls a plan OPTIMAL (NaN without a bound): a
    restricted pass may stop at the first plan this good."""
    return lb * (1 + cfg.mip_gap) * (1 - 1e-9) if lb > 0 else math.nan


def certify(objective: float, lb: float, cfg: PlannerConfig) -> tuple[PlanStatus, str]:
    """Status of a coarse-to-fine plan: OPTIMAL only when a valid lower bound proves the gap."""
    if lb > 0 and objective <= lb * (1 + cfg.mip_gap):
        return PlanStatus.OPTIMAL, (f"coarse-to-fine schedule; within {100 * (objective / lb - 1):.0f}% of a "
                                    f"proven lower bound, inside the {cfg.mip_gap:g} MIP gap")
    gap = f", {100 * (objective / lb - 1):.0f}% above a proven lower bound" if lb > 0 else ""
    return PlanStatus.FEASIBLE, f"coarse-to-fine schedule, not proven optimal{gap}"
