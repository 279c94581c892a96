"""The planner facade: formula (text or AST) + start → verified :class:`PlanResult`.

Pipeline: parse → check atoms against the world (ERROR, no model built) →
check the start → geometric pre-checks (:mod:`.precheck`, INFEASIBLE with a
proof) → build the lasso MILP (:mod:`.encoding`) → solve within what is left of
``time_limit`` (:mod:`.solve`) → verify independently (:mod:`.verify`).  A plan
that fails verification is returned as ERROR with the violations, never as a
success.  Each call builds its own model, so one :class:`Planner` may serve
calls from several threads.
"""

from __future__ import annotations

import time
from typing import Optional, Sequence, Union

import numpy as np

from ..ltl.ast import Formula, atoms
from ..ltl.errors import LTLSyntaxError
from ..ltl.infix import parse_infix, print_infix
from .config import PlannerConfig
from .dynamics import POS, VEL, start_state
from .precheck import unsatisfiable_reason
from .refine import coarse_config, restrict_to_schedule
from .results import PlanResult, PlanStatus
from .verify import verify_plan
from .world import World, load_world


def model_time(t_call: float, sizes: dict) -> float:
    """Wall time since the call started, less the time already spent solving."""
    return time.perf_counter() - t_call - sizes.get("build_time", 0.0) - sizes.get("solve_time", 0.0)


class Planner:
    """``Planner(config, world=None).plan(formula, start=None) -> PlanResult``."""

    def __init__(self, config: Optional[PlannerConfig] = None, world: Optional[World] = None):
        self.config = config or PlannerConfig()
        self.world = world if world is not None else load_world(self.config.world)

    def plan(self, formula: Union[Formula, str], start: Optional[Sequence[float]] = None,
             horizon: Optional[int] = None) -> PlanResult:
        """Plan for ``formula`` from ``start`` ((3,) position or (12,) state; default: config, then world)."""
        t_call = time.perf_counter()
        cfg = self.config if horizon is None else self.config.replace(horizon=int(horizon))
        text = formula if isinstance(formula, str) else None

        def result(status: PlanStatus, reason: str, **kw) -> PlanResult:
            return PlanResult(status, reason, formula=text or "", horizon=cfg.horizon, dt=cfg.dt, **kw)

        if isinstance(formula, str):
            try:
                formula = parse_infix(formula)
                if atoms(formula) - set(self.world.regions):
                    try:  # Spot's compact ``Fred_room``: split it against the world's APs
                        formula = parse_infix(text, known_atoms=self.world.regions)
                    except LTLSyntaxError:
                        pass  # reported below as an unknown atomic proposition
            except LTLSyntaxError as e:
                return result(PlanStatus.ERROR, f"malformed formula: {e.message} at position {e.position}")
        try:
            text = text or print_infix(formula)
            unknown = sorted(atoms(formula) - set(self.world.regions))
        except Exception as e:  # noqa: BLE001 - not a formula object
            return result(PlanStatus.ERROR, f"not a formula: {e}")
        if unknown:
            return result(PlanStatus.ERROR, f"unknown atomic proposition(s) {', '.join(unknown)}: world "
                        f"{self.world.name} has {', '.join(self.world.atoms)}")
        try:
            x0 = start_state(start if start is not None else (cfg.start or self.world.start))
        except ValueError as e:
            return result(PlanStatus.ERROR, f"bad start: {e}")
        problem = self._start_problem(x0, cfg)
        if problem:
            return result(PlanStatus.ERROR, problem)
        reason = unsatisfiable_reason(formula, self.world, x0[POS])
        if reason:
            return result(PlanStatus.INFEASIBLE, reason)
        from .solve import Outcome

        sizes: dict = {}
        out, hover, refined, note = None, True, False, ""
        ccfg = coarse_config(cfg, formula)
        if ccfg is not None:  # coarse-to-fine (see .refine); any failure falls through to the full MILP
            t_c = time.perf_counter()
            coarse = Planner(ccfg, self.world).plan(formula, start=x0)
            sizes["solve_time"] = time.perf_counter() - t_c  # the coarse plan counts as solving
            if coarse.ok:
                hover = coarse.loop_index == ccfg.horizon - 1
                step = self._solve(formula, cfg, x0, hover, t_call, sizes, coarse)
                if isinstance(step, PlanResult):
                    return step
                if step.outcome in (Outcome.OPTIMAL, Outcome.FEASIBLE):
                    out, refined = step, True
                else:
                    note = f" (the coarse-to-fine shortcut found none: {step.outcome.value})"
            else:
                note = f" (coarse plan: {coarse.status.value})"
        if out is None:
            loops = {"auto": (True, False), "hover": (True,), "free": (False,)}[cfg.loop]
            for hover in loops:
                out = self._solve(formula, cfg, x0, hover, t_call, sizes)
                if isinstance(out, PlanResult):
                    return out
                if out.outcome is not Outcome.INFEASIBLE:
                    break
        loop_kind = "hover at the end" if hover else "loop chosen by the solver"
        if out.outcome is Outcome.INFEASIBLE:
            return result(PlanStatus.INFEASIBLE, f"no trajectory of {cfg.horizon} steps x {cfg.dt:g} s satisfies it "
                          f"(regions closed, outside counting {cfg.margin:g} m away) within the speed and "
                          f"acceleration limits ({cfg.solver} proved the MILP infeasible){note}", **sizes)
        if out.outcome is Outcome.TIMEOUT:
            return result(PlanStatus.TIMEOUT, f"no plan found within the time limit of {cfg.time_limit:g} s{note}",
                          **sizes)
        if out.outcome is Outcome.FAILED:
            return result(PlanStatus.ERROR, out.message, **sizes)
        states, inputs = out.X.T.copy(), out.U.T.copy()
        loop = int(np.argmax(out.lam))
        violations = verify_plan(formula, self.world, cfg, states, inputs, loop, x0)
        plan = dict(times=np.arange(cfg.horizon + 1) * cfg.dt, states=states, inputs=inputs, loop_index=loop,
                    objective=out.objective, violations=violations, verified=not violations, **sizes)
        if violations:
            return result(PlanStatus.ERROR, "the solver's plan failed verification: " + "; ".join(violations), **plan)
        if refined:
            status, why = self._certify(formula, cfg, x0, hover, out.objective)
        else:
            status = PlanStatus.OPTIMAL if out.outcome is Outcome.OPTIMAL else PlanStatus.FEASIBLE
            why = (f"optimal within the {cfg.mip_gap:g} MIP gap" if status is PlanStatus.OPTIMAL
                   else f"best plan at the solver's limit, not proven optimal: {out.message}")
        return result(status, f"plan found and verified ({why}; {loop_kind})", **plan)

    def _solve(self, formula: Formula, cfg: PlannerConfig, x0: np.ndarray, hover: bool, t_call: float,
               sizes: dict, coarse: Optional[PlanResult] = None):
        """Build and solve one MILP (restricted to ``coarse``'s schedule when given); updates ``sizes``.

        Returns the solver's outcome, or a finished PlanResult (ERROR/TIMEOUT) when it cannot run."""
        from .encoding import build  # casadi only from here on
        from .solve import solve

        def fail(status: PlanStatus, reason: str) -> PlanResult:
            return PlanResult(status, reason, formula=print_infix(formula), horizon=cfg.horizon, dt=cfg.dt, **sizes)

        try:
            model = build(formula, self.world, cfg, x0, hover=hover)
            if coarse is not None:
                restrict_to_schedule(model, coarse, self.world, cfg)
        except Exception as e:  # noqa: BLE001
            return fail(PlanStatus.ERROR, f"could not build the MILP: {e}")
        sizes.update(build_time=sizes.get("build_time", 0.0) + model_time(t_call, sizes),
                     num_binaries=model.num_binaries, num_variables=int(model.opti.nx),
                     num_constraints=int(model.opti.ng), solve_time=sizes.get("solve_time", 0.0))
        left = cfg.time_limit - (time.perf_counter() - t_call)
        if left <= 0:
            return fail(PlanStatus.TIMEOUT, f"time limit {cfg.time_limit:g} s spent building the model")
        out = solve(model, cfg, left)
        sizes["solve_time"] += out.solve_time
        return out

    def _certify(self, formula: Formula, cfg: PlannerConfig, x0: np.ndarray, hover: bool,
                 objective: float) -> tuple[PlanStatus, str]:
        """Status of a coarse-to-fine plan: OPTIMAL only when a valid lower bound proves the gap."""
        lb = 0.0
        if hover and not np.any(x0[6:]):
            from .bounds import effort_lower_bound

            lb = effort_lower_bound(formula, self.world, x0[:3], cfg.horizon, cfg.dt)
        if lb > 0 and objective <= lb * (1 + cfg.mip_gap):
            return PlanStatus.OPTIMAL, (f"coarse-to-fine schedule; within {100 * (objective / lb - 1):.0f}% of a "
                                        f"proven lower bound, inside the {cfg.mip_gap:g} MIP gap")
        gap = f", {100 * (objective / lb - 1):.0f}% above a proven lower bound" if lb > 0 else ""
        return PlanStatus.FEASIBLE, f"coarse-to-fine schedule, not proven optimal{gap}"

    def _start_problem(self, x0: np.ndarray, cfg: PlannerConfig) -> str:
        p = x0[POS]
        if not self.world.in_bounds(p):
            return f"start {p.tolist()} is outside the map bounds {self.world.lower.tolist()}..{self.world.upper.tolist()}"
        hit = self.world.in_obstacle(p)
        if hit:
            return f"start {p.tolist()} is inside obstacle {hit}"
        if np.abs(x0[VEL]).max() > cfg.max_velocity or np.abs(x0[3:6]).max() > cfg.max_attitude:
            return "start velocity or attitude exceeds the configured limits"
        return ""
