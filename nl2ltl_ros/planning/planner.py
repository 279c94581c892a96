"""The planner facade: formula (text or AST) + start → verified :class:`PlanResult`.

Stages, each a method and each timed in :class:`~.results.Timing`:

1. ``_parse``: text → formula, atoms checked against the world (ERROR, no model built);
2. ``_start_state``: the start checked (ERROR);
3. geometric pre-checks (:mod:`.precheck`): INFEASIBLE with a proof;
4. ``_search``: in obstacle worlds first the fine MILP near a schedule found by a graph search
   over the free cells (:mod:`.schedule`); then the coarse-to-fine shortcut (:mod:`.refine`: a
   coarse plan, resampled to the fine steps, then snapped and improved by local search with fine MILPs near its
   schedule; with obstacles a second, finer coarse plan when the first fails), else the full lasso MILP
   (:mod:`.encoding`) for each allowed loop kind, within what is left of ``time_limit``;
   it ends in one :class:`~.solve.SolveOutcome`;
5. :func:`.certify.finish`: the outcome's status, independent verification
   (:mod:`.verify`) and the certified gap.  A plan that fails verification is returned as
   ERROR with the violations, never as a success.

Each call builds its own model, so one :class:`Planner` may serve calls from several threads.
"""

from __future__ import annotations

import dataclasses
import math
import time
from typing import Optional, Sequence, Union

import numpy as np

from ..ltl.ast import Formula, atoms
from ..ltl.errors import LTLSyntaxError
from ..ltl.infix import parse_infix, print_infix
from ..ltl.spot_bridge import parse_spot
from .certify import Attempt, certified_target, effort_bound, finish
from .config import PlannerConfig
from .dynamics import DOUBLE_INTEGRATOR, POS, VEL, start_state
from .precheck import unsatisfiable_reason
from .refine import as_plan, coarse_configs, hold_schedule, resample, restrict_to_schedule
from .results import ErrorKind, PlanResult, PlanStatus, Timing
from .schedule import scheduled
from .robust import robust_problem
from .verify import plan_robustness, verify_plan
from .world import World, load_world


# A coarse plan with no incumbent in its share (a loaded machine) tries once more, without its node limit,
# until this share of the time limit has passed since the coarse stage began: its MILP has a quarter of the
# full one's binaries, so it is the better bet than the full MILP with that time.
COARSE_RETRY_END = 0.6
MIN_PASS = 0.1  # s; a local-search pass started with less left only builds a model it cannot solve
# MIP gap of the snap and local-search passes: with the effort bound as a cut, the 0.2 gap lets HiGHS stop
# at any plan within 20% of that bound, often no better than the plan the pass started from (5%: a plan
# that close to the bound is certified anyway)
PASS_GAP = 0.05
# shares of the time left for the tries at the margins robustness, robustness / 2 and 0 (Planner._robust), as
# deadlines only (each try's stages keep their shares of the time left, so its plan is the one a plain call
# finds): most plans take a fraction of the first share; an unmet margin is mostly proven by the pre-checks in ms
ROBUST_SHARES = (0.7, 0.5, 1.0)


class PlanError(Exception):
    """A request the planner cannot take, with its :class:`ErrorKind`."""

    def __init__(self, kind: ErrorKind, message: str):
        super().__init__(message)
        self.kind, self.message = kind, message


class Planner:
    """``Planner(config, world=None, dynamics=None).plan(formula, start=None) -> PlanResult``.

    ``dynamics`` is the motion model handed to the encoder and the verifier (default the
    12D double integrator, :class:`~.dynamics.DoubleIntegrator`)."""

    def __init__(self, config: Optional[PlannerConfig] = None, world: Optional[World] = None, dynamics=None):
        self.config = config or PlannerConfig()
        self.world = world if world is not None else load_world(self.config.world)
        self.dynamics = dynamics or DOUBLE_INTEGRATOR

    def plan(self, formula: Union[Formula, str], start: Optional[Sequence[float]] = None,
             horizon: Optional[int] = None, deadline: Optional[float] = None) -> PlanResult:
        """Plan for ``formula`` (infix text or AST) from ``start``.

        ``start``: a ``(3,)`` position (the drone at rest and level there) or a full ``(12,)``
        state ``[p (3), θ (3), ṗ (3), θ̇ (3)]`` in the world frame, e.g. from odometry; a
        moving start is planned from its velocity.  None: ``config.start``, then the world's.
        ``horizon`` overrides ``config.horizon`` for this call; ``deadline`` (``time.perf_counter()``
        seconds) ends the search earlier than ``time_limit`` while the stages keep their shares of
        ``time_limit`` (the robust tries, :meth:`_robust`)."""
        t_call = time.perf_counter()
        cfg = self.config if horizon is None else self.config.replace(horizon=int(horizon))
        timing = Timing()
        text = formula if isinstance(formula, str) else ""

        def result(status: PlanStatus, reason: str, **kw) -> PlanResult:
            timing.total = time.perf_counter() - t_call
            return PlanResult(status, reason, formula=text, horizon=cfg.horizon, dt=cfg.dt, timing=timing,
                              solve_time=timing.solve + timing.coarse, build_time=timing.build, **kw)

        try:
            with timing.stage("parse"):
                formula, text = self._parse(formula)
                x0 = self._start_state(start, cfg)
        except PlanError as e:
            return result(PlanStatus.ERROR, e.message, error_kind=e.kind)
        with timing.stage("precheck"):
            proof = unsatisfiable_reason(formula, self.world, x0[POS])
        if proof:
            return result(PlanStatus.INFEASIBLE, proof)
        if cfg.robustness > 0 and (atoms(formula) or self.world.obstacles):
            return self._robust(formula, text, cfg, x0, timing, t_call)
        end = t_call + cfg.time_limit if deadline is None else min(deadline, t_call + cfg.time_limit)
        attempt = self._search(formula, cfg, x0, end, timing)
        out = finish(formula, self.world, self.dynamics, cfg, x0, attempt, timing, result, t_call)
        if out.ok:
            out.robustness = plan_robustness(formula, self.world, cfg, out.states, out.inputs, out.loop_index,
                                             self.dynamics)
        return out

    def _robust(self, formula: Formula, text: str, cfg: PlannerConfig, x0: np.ndarray, timing: Timing,
                t_call: float) -> PlanResult:
        """Plan with the margin ``cfg.robustness`` (the problem rewritten by :func:`~.robust.robust_problem`:
        regions needed shrunk, regions avoided and obstacles grown), else with half of it, else with
        none, each try with ``ROBUST_SHARES`` of the time left (after a timeout straight to none); the
        reason says which margin was met and why a larger one was not.  The plan is checked against the original formula and world too."""
        deadline = t_call + cfg.time_limit
        levels = (float(cfg.robustness), 0.5 * float(cfg.robustness), 0.0)
        missed: list = []
        last = None
        for i, rho in enumerate(levels):
            left = deadline - time.perf_counter()
            if last is not None and left < MIN_PASS:
                break
            if last is not None and last.status is PlanStatus.TIMEOUT and rho > 0:
                continue  # a hard problem, not a margin proven unmet: what is left goes to the plain one
            if rho > 0:
                f2, w2, notes = robust_problem(formula, self.world, rho, x0, cfg.margin)
            else:
                f2, w2, notes = formula, self.world, []
            inner = Planner(cfg.replace(robustness=0.0, time_limit=max(0.1, left)), w2, self.dynamics)
            r = inner.plan(f2, start=x0, deadline=time.perf_counter() + max(0.1, left * ROBUST_SHARES[i]))
            for stage in ("coarse", "build", "solve", "verify", "precheck"):
                setattr(timing, stage, getattr(timing, stage) + getattr(r.timing, stage))
            last = r
            if r.ok:
                with timing.stage("verify"):
                    bad = verify_plan(formula, self.world, cfg, r.states, r.inputs, r.loop_index, x0, self.dynamics)
                if bad:  # cannot happen by monotonicity, unless round-off: the next margin decides
                    missed.append(f"{rho:g} m: its plan failed the original check ({bad[0]})")
                    continue
                reason = r.reason
                if missed:
                    reason += (f"; robustness {cfg.robustness:g} m could not be met ({'; '.join(missed)}): planned "
                               + (f"with a {rho:g} m margin" if rho > 0 else "without a margin"))
                elif rho > 0:
                    reason += f"; robust by {rho:g} m"
                if notes:
                    reason += " (" + "; ".join(notes) + ")"
                rob = plan_robustness(formula, self.world, cfg, r.states, r.inputs, r.loop_index, self.dynamics)
                timing.total = time.perf_counter() - t_call
                return dataclasses.replace(r, formula=text, reason=reason, timing=timing, robustness=rob,
                                           solve_time=timing.solve + timing.coarse, build_time=timing.build)
            why = r.reason if len(r.reason) <= 160 else r.reason[:157] + "..."
            missed.append(f"{rho:g} m: {r.status.value}: {why}")
        timing.total = time.perf_counter() - t_call
        tried = "; ".join(missed[:-1])
        reason = last.reason + (f" (with a margin: {tried})" if tried else "")
        return dataclasses.replace(last, formula=text, reason=reason, timing=timing,
                                   solve_time=timing.solve + timing.coarse, build_time=timing.build)

    # -- stages -----------------------------------------------------------------------------
    def _parse(self, formula: Union[Formula, str]) -> tuple[Formula, str]:
        if isinstance(formula, str):
            text = formula
            try:
                try:
                    formula = parse_infix(text)
                except LTLSyntaxError:  # Spot syntax too (W, M, R, <->, xor rewritten), as planner_node reads
                    formula = parse_spot(text)  # its ltl topic; what neither reads raises our positioned error
                if atoms(formula) - set(self.world.regions):
                    try:  # Spot's compact ``Fred_room``: split it against the world's APs
                        formula = parse_infix(text, known_atoms=self.world.regions)
                    except LTLSyntaxError:
                        pass  # reported below as an unknown atomic proposition
            except LTLSyntaxError as e:
                raise PlanError(ErrorKind.MALFORMED_FORMULA,
                                f"malformed formula: {e.message} at position {e.position}") from None
            except ValueError as e:  # too large once rewritten, or a Spot operator outside LTL
                raise PlanError(ErrorKind.MALFORMED_FORMULA, f"unsupported formula: {e}") from None
        try:
            text = print_infix(formula) if not isinstance(formula, str) else formula
            unknown = sorted(atoms(formula) - set(self.world.regions))
        except Exception as e:  # noqa: BLE001 - not a formula object
            raise PlanError(ErrorKind.NOT_A_FORMULA, f"not a formula: {e}") from None
        if unknown:
            raise PlanError(ErrorKind.UNKNOWN_ATOM, f"unknown atomic proposition(s) {', '.join(unknown)}: world "
                            f"{self.world.name} has {', '.join(self.world.atoms)}")
        return formula, text

    def _start_state(self, start, cfg: PlannerConfig) -> np.ndarray:
        try:
            x0 = start_state(start if start is not None else (cfg.start or self.world.start))
        except ValueError as e:
            raise PlanError(ErrorKind.BAD_START, f"bad start: {e}") from None
        p = x0[POS]
        if not self.world.in_bounds(p):
            raise PlanError(ErrorKind.BAD_START, f"bad start: {p.tolist()} is outside the map bounds "
                            f"{self.world.lower.tolist()}..{self.world.upper.tolist()}")
        hit = self.world.in_obstacle(p)
        if hit:
            raise PlanError(ErrorKind.BAD_START, f"bad start: {p.tolist()} is inside obstacle {hit}")
        if np.abs(x0[VEL]).max() > cfg.max_velocity or np.abs(x0[3:6]).max() > cfg.max_attitude:
            raise PlanError(ErrorKind.BAD_START, "bad start: velocity or attitude exceeds the configured limits")
        return x0

    def _search(self, formula: Formula, cfg: PlannerConfig, x0: np.ndarray, deadline: float,
                timing: Timing) -> Attempt:
        """Coarse-to-fine first (any failure falls through), then the full MILP per loop kind."""
        from .solve import Outcome

        note = first = ""  # first: what the free-cell schedule said, kept in front of the later notes
        shortcut_end = time.perf_counter() + (cfg.coarse_time_share + cfg.refine_time_share) * cfg.time_limit
        t_stage = time.perf_counter()
        configs = coarse_configs(cfg, formula, self.world)
        if cfg.schedule_window > 0 and configs:  # X-free, shortcut on
            found = scheduled(self, formula, cfg, x0, (t_stage, shortcut_end, deadline), timing)
            if isinstance(found, Attempt):
                return found
            first = found
        for ccfg, retry in configs:
            if deadline - time.perf_counter() < MIN_PASS:
                break
            with timing.stage("coarse"):
                ccfg = ccfg.replace(time_limit=max(0.1, min(ccfg.time_limit, deadline - time.perf_counter())))
                coarse = Planner(ccfg, self.world, self.dynamics).plan(formula, start=x0)
                now = time.perf_counter()
                if retry and coarse.status is PlanStatus.TIMEOUT and now < deadline - MIN_PASS:
                    # no incumbent within its nodes or share (a loaded machine): once more, time decides
                    longer = max(ccfg.time_limit, COARSE_RETRY_END * cfg.time_limit - (now - t_stage))
                    longer = ccfg.replace(time_limit=max(0.1, min(longer, deadline - now)), max_nodes=0)
                    coarse = Planner(longer, self.world, self.dynamics).plan(formula, start=x0)
            if not coarse.ok:
                note = f" (coarse plan: {coarse.status.value})"
                continue
            hover = coarse.loop_index == ccfg.horizon - 1
            # the fine passes get their share, and what the coarse plan left of its own, but at least half
            share = min(deadline, max(shortcut_end, time.perf_counter() + 0.5 * cfg.refine_time_share * cfg.time_limit))
            target = certified_target(effort_bound(formula, self.world, cfg, x0, hover), cfg)
            best = self._seed(formula, cfg, x0, hover, coarse, share, timing, target)
            if best is not None:
                return Attempt(self._improve(formula, cfg, x0, hover, best, share, timing, target), hover,
                               refined=True)
            out = self._solve(formula, cfg, x0, hover, share, timing, coarse, target=target)
            if out.outcome in (Outcome.OPTIMAL, Outcome.FEASIBLE, Outcome.BUILD_FAILED):
                return Attempt(out, hover, refined=out.outcome is not Outcome.BUILD_FAILED)
            note = f" (the coarse-to-fine shortcut found none: {out.outcome.value})"
            break
        loops = {"auto": (True, False), "hover": (True,), "free": (False,)}[cfg.loop]
        for hover in loops:
            out = self._solve(formula, cfg, x0, hover, deadline, timing)
            if out.outcome is not Outcome.INFEASIBLE:
                break
        return Attempt(out, hover, note=first + note)

    def _seed(self, formula: Formula, cfg: PlannerConfig, x0: np.ndarray, hover: bool, coarse: PlanResult,
              deadline: float, timing: Timing, target: float):
        """The best fine plan near ``coarse`` that costs almost no search, or None: the coarse plan
        resampled to the fine steps (:func:`~.refine.resample`, kept when the fine verifier accepts
        it), then the fine MILP held to that plan's schedule step by step (window 0), which
        re-optimises the trajectory with the finer steps."""
        from .solve import Outcome, SolveOutcome

        plan = resample(coarse, cfg, self.dynamics)
        if plan is None:
            return None
        states, inputs, loop = plan
        with timing.stage("verify"):
            if verify_plan(formula, self.world, cfg, states, inputs, loop, x0, self.dynamics):
                return None
        lam = np.zeros(cfg.horizon)
        lam[loop] = 1.0
        seed = SolveOutcome(Outcome.FEASIBLE, "the coarse plan, resampled", 0.0, states.T.copy(), inputs.T.copy(),
                            lam, float(np.abs(inputs).sum() * cfg.dt), sizes=dict(num_binaries=coarse.num_binaries,
                            num_variables=coarse.num_variables, num_constraints=coarse.num_constraints))
        snap = self._solve(formula, cfg, x0, hover, deadline, timing, as_plan(seed, cfg), width=0, target=target,
                           hold=cfg.snap_hold)
        if snap.outcome is Outcome.INFEASIBLE and cfg.snap_hold:  # the held memberships left no plan
            snap = self._solve(formula, cfg, x0, hover, deadline, timing, as_plan(seed, cfg), width=0, target=target)
        if self._better(formula, cfg, x0, snap, seed.objective, timing):
            return snap
        return seed

    def _improve(self, formula: Formula, cfg: PlannerConfig, x0: np.ndarray, hover: bool, best, deadline: float,
                 timing: Timing, target: float):
        """Local search: the fine MILP within ``refine_window`` steps of the best plan's schedule,
        again around each better plan, until one is certified, none is better, ``refine_passes``
        passes are done, or ``deadline``."""
        for _ in range(cfg.refine_passes):
            if best.objective <= target or time.perf_counter() >= deadline - MIN_PASS:  # certified, or no time
                break
            out = self._solve(formula, cfg, x0, hover, deadline, timing, as_plan(best, cfg),
                              width=cfg.refine_window, target=target)
            if not self._better(formula, cfg, x0, out, best.objective * (1 - 1e-3), timing):
                break
            best = out
        return best

    def _better(self, formula: Formula, cfg: PlannerConfig, x0: np.ndarray, out, than: float, timing: Timing) -> bool:
        """Whether a pass's plan may replace the best one: a plan, cheaper than ``than``, that the
        verifier accepts.  For an atom the formula uses with both signs the MILP assumes that a step
        crossing the region's boundary crosses first (``encoding._Builder.expand``), while the
        verifier samples the flown curve; where the two part (seen: a step that overshoots into one
        of two regions sharing a corner), the verified plan the pass started from stays the answer
        instead of an error."""
        from .solve import Outcome

        if out.outcome not in (Outcome.OPTIMAL, Outcome.FEASIBLE) or not out.objective < than:
            return False
        with timing.stage("verify"):
            return not verify_plan(formula, self.world, cfg, out.X.T, out.U.T, int(np.argmax(out.lam)), x0,
                                   self.dynamics)

    def _solve(self, formula: Formula, cfg: PlannerConfig, x0: np.ndarray, hover: bool, deadline: float,
               timing: Timing, coarse: Optional[PlanResult] = None, width: Optional[int] = None,
               target: float = math.nan, hold: int = 0):
        """Build and solve one MILP (restricted to ``coarse``'s schedule when given) → SolveOutcome;
        ``target``: the objective that certifies a plan (:func:`~.certify.certified_target`), where a
        restricted pass stops instead of closing its own, weaker gap; ``hold``: keep ``coarse``'s memberships
        away from its switches too (:func:`~.refine.hold_schedule`)."""
        from .encoding import build  # casadi only from here on
        from .solve import Outcome, SolveOutcome, solve

        if deadline - time.perf_counter() <= 0:
            return SolveOutcome(Outcome.TIMEOUT, "no time left to build the MILP", 0.0)
        try:
            with timing.stage("build"):
                model = build(formula, self.world, cfg, x0, hover=hover, dynamics=self.dynamics)
                if coarse is not None:
                    restrict_to_schedule(model, coarse, self.world, cfg, width)
                    if hold:
                        hold_schedule(model, coarse, self.world, cfg, hold)
        except Exception as e:  # noqa: BLE001
            return SolveOutcome(Outcome.BUILD_FAILED, f"could not build the MILP: {e}", 0.0)
        sizes = dict(num_binaries=model.num_binaries, num_variables=int(model.opti.nx),
                     num_constraints=int(model.opti.ng))
        left = deadline - time.perf_counter()
        if left <= 0:
            return SolveOutcome(Outcome.TIMEOUT, "the time limit ran out while building the MILP", 0.0, sizes=sizes)
        with timing.stage("solve"):
            # a restricted pass must beat the best plan, not its own weak bound by mip_gap; a windowed one
            # stops after pass_max_nodes (the root's heuristics find its plans; proving them costs seconds)
            if coarse is not None:
                cfg = cfg.replace(mip_gap=min(cfg.mip_gap, PASS_GAP),
                                  max_nodes=cfg.pass_max_nodes if width is not None else cfg.max_nodes)
            out = solve(model, cfg, left, target)  # only the restricted passes are given one
        out.sizes = sizes
        if coarse is not None:
            out.dual_bound = math.nan  # a bound of the restricted model, not of the problem
        return out
