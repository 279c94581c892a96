"""Run a built :class:`~.encoding.Model` through CasADi's MILP interfaces.

``highs`` and ``cbc`` ship with CasADi; ``gurobi`` needs a licensed Gurobi
library (CasADi loads ``libgurobi<GUROBI_VERSION>.so``).  The time limit is
handed to the solver; :class:`SolveOutcome` reports whether it ran out and
whether an incumbent (a feasible plan) exists at that point.  An incumbent
that is not proven optimal is *polished*: the binaries are fixed and the LP
re-solved, giving the least-effort trajectory for that discrete schedule.
"""

from __future__ import annotations

import enum
import threading
import time
from dataclasses import dataclass, field

import casadi as ca
import numpy as np

from .config import PlannerConfig
from .encoding import Model


class Outcome(enum.Enum):
    OPTIMAL = "optimal"
    FEASIBLE = "feasible"  # incumbent at a time or solution limit
    INFEASIBLE = "infeasible"
    TIMEOUT = "timeout"  # no incumbent at the time limit (or no time left to run)
    FAILED = "failed"  # the solver could not run or returned nonsense
    BUILD_FAILED = "build_failed"  # the model could not be built


@dataclass
class SolveOutcome:
    """The one result type of a solve attempt (the planner maps it to a :class:`PlanStatus`)."""

    outcome: Outcome
    message: str
    solve_time: float
    X: np.ndarray = field(default_factory=lambda: np.zeros((12, 0)))
    U: np.ndarray = field(default_factory=lambda: np.zeros((6, 0)))
    lam: np.ndarray = field(default_factory=lambda: np.zeros(0))
    objective: float = float("nan")
    dual_bound: float = float("nan")  # the solver's proven bound on this model's optimum
    sizes: dict = field(default_factory=dict)  # num_binaries, num_variables, num_constraints of the model


def solver_options(cfg: PlannerConfig, time_limit: float, solution_limit: int = 0,
                   target: float = float("nan")) -> dict:
    """CasADi options for ``cfg.solver``; ``target``: stop at the first plan whose objective is at most
    this (HiGHS ``objective_target``, Gurobi ``BestObjStop``; CBC has none and runs on)."""
    t = max(float(time_limit), 0.05)
    has_target = np.isfinite(target)
    base = {"error_on_fail": False}
    if cfg.solver == "highs":
        h = {"time_limit": t, "mip_rel_gap": float(cfg.mip_gap), "output_flag": False,
             "threads": int(cfg.threads), "random_seed": 0}
        if solution_limit > 0:
            h["mip_max_improving_sols"] = int(solution_limit)
        if cfg.max_nodes > 0:
            h["mip_max_nodes"] = int(cfg.max_nodes)
        if has_target:
            h["objective_target"] = float(target)
        base["highs"] = h
    elif cfg.solver == "cbc":
        base["cbc"] = {"MaximumSeconds": t, "AllowableFractionGap": float(cfg.mip_gap), "logLevel": 0}
    elif cfg.solver == "gurobi":
        g = {"TimeLimit": t, "MIPGap": float(cfg.mip_gap), "OutputFlag": 0, "Threads": int(cfg.threads)}
        if solution_limit > 0:
            g["SolutionLimit"] = int(solution_limit)
        if cfg.max_nodes > 0:
            g["NodeLimit"] = float(cfg.max_nodes)
        if has_target:
            g["BestObjStop"] = float(target)
        base["gurobi"] = g
    return base


_PLUGIN_LOCK = threading.Lock()
_LOADED: set = set()


def _load_plugin(name: str) -> None:
    """Load CasADi's solver plugin once, under a lock (first loads are not thread-safe)."""
    with _PLUGIN_LOCK:
        if name not in _LOADED:
            ca.load_conic(name)
            _LOADED.add(name)


def _run(model: Model, cfg: PlannerConfig, time_limit: float, solution_limit: int, target: float = float("nan")):
    """One solver call → (outcome, status text, stats, value getter or None)."""
    opti = model.opti
    try:
        _load_plugin(cfg.solver)
        opti.solver(cfg.solver, solver_options(cfg, time_limit, solution_limit, target))
    except Exception as e:  # noqa: BLE001 - plugin load failures, licence errors
        return Outcome.FAILED, f"{cfg.solver} unavailable: {str(e).strip().splitlines()[-1]}", {}, None
    try:
        sol = opti.solve()
        value = sol.value
    except Exception:  # noqa: BLE001 - CasADi raises on any non-optimal return
        value = opti.debug.value
    try:
        stats = opti.stats()
    except Exception:  # noqa: BLE001
        stats = {}
    status = str(stats.get("return_status", "")).strip()
    if stats.get("secondary_return_status"):  # cbc: 'finished' + 'stopped on gap' / 'stopped on time'
        status = f"{status} ({stats['secondary_return_status']})"
    low = status.lower()
    has_primal = str(stats.get("primal_solution_status", "")).lower() == "feasible"
    if not has_primal and "primal_solution_status" not in stats and value is not None:
        has_primal = _satisfies_constraints(model, value)  # cbc reports no solution status
    if ("infeasible" in low or "not feasible" in low) and "unbounded" not in low:
        return Outcome.INFEASIBLE, status, stats, None
    if low == "optimal" or (stats.get("success") and "limit" not in low) or "stopped on gap" in low \
            or low == "finished (optimal)":
        return Outcome.OPTIMAL, status, stats, value
    if "limit" in low or "stopped on time" in low or "target" in low:  # target: a good-enough plan
        return (Outcome.FEASIBLE, status, stats, value) if has_primal else (Outcome.TIMEOUT, status, stats, None)
    return Outcome.FAILED, f"{cfg.solver}: {status or 'unknown solver status'}", stats, None


def _satisfies_constraints(model: Model, value, tol: float = 1e-5) -> bool:
    """Whether the point a solver returned meets every constraint and integrality (its own claim aside)."""
    try:
        opti = model.opti
        g = np.asarray(value(opti.g), float).ravel()
        lo, hi = np.asarray(value(opti.lbg), float).ravel(), np.asarray(value(opti.ubg), float).ravel()
        ints = [np.asarray(value(v), float).ravel() for v in model.discrete]
    except Exception:  # noqa: BLE001 - no point to evaluate
        return False
    scale = 1.0 + np.abs(g)
    if g.size and (np.any(g < lo - tol * scale) or np.any(g > hi + tol * scale) or not np.all(np.isfinite(g))):
        return False
    return all(np.all(np.abs(z - np.round(z)) <= 1e-4) for z in ints)


def solve(model: Model, cfg: PlannerConfig, time_limit: float, target: float = float("nan")) -> SolveOutcome:
    """Solve ``model`` within ``time_limit`` seconds (never raises for solver trouble); ``target``:
    a plan this good ends the search (a plan the caller can already certify)."""
    t0 = time.perf_counter()
    outcome, status, stats, value = _run(model, cfg, time_limit, int(cfg.max_improving_solutions), target)
    bound = float(stats.get("mip_dual_bound", float("nan")) or float("nan"))
    if value is None:
        return SolveOutcome(outcome, status, time.perf_counter() - t0)
    vals = [np.round(np.asarray(value(v), float)) for v in model.discrete]
    if outcome is Outcome.FEASIBLE and cfg.polish:
        left = time_limit - (time.perf_counter() - t0)
        if left > 0.05:
            for v, fixed in zip(model.discrete, vals):
                model.opti.subject_to(ca.vec(v) == ca.vec(ca.DM(fixed)))
            o2, s2, _, v2 = _run(model, cfg, left, 0)
            if o2 is Outcome.OPTIMAL:
                value, status = v2, f"{status}; polished"
    X = np.atleast_2d(np.asarray(value(model.X), float))
    U = np.atleast_2d(np.asarray(value(model.U), float))
    lam = np.asarray(value(model.lam), float).reshape(-1)
    obj = float(value(model.objective))
    return SolveOutcome(outcome, status, time.perf_counter() - t0, X, U, lam, obj, bound)
