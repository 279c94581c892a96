"""Coarse-to-fine: let a short-horizon plan choose *when*, then solve the full MILP near it.

Why: the full MILP's LP bound is weak (see :mod:`.bounds`), and most of its
time goes into *finding* a good discrete schedule (which step is in which
region), not into the trajectory.  A plan over the same duration with ``r``
times fewer, ``r`` times longer steps (``T_c = T / r`` knots of ``r·dt``) has
``r`` times fewer binaries and solves an order of magnitude faster; its
schedule is close to the fine one's.  So (``coarse_factor = r``):

1. plan at ``(T_c, r·dt)`` (verified like any plan);
2. :func:`resample` it: each coarse input held for ``r`` fine steps is the same
   zero-order-hold path with the same effort, so once the fine verifier accepts it,
   it is a fine plan that cost no solver time (the *seed*);
3. *snap*: the fine MILP with every binary allowed only where the seed has it at
   that very fine step (:func:`restrict_to_schedule` with ``width = 0``), and, away from
   the seed's switches (``snap_hold`` steps), held where the seed has it
   (:func:`hold_schedule`): an almost fixed schedule whose switch times may still move,
   solved in a fraction of a second, whose trajectory now uses the finer steps
   (typically 10-25% less effort than the seed);
4. *local search*: the fine MILP with the binaries allowed within ``± refine_window``
   fine steps of the best plan's schedule, repeated around each better plan until
   one is certified, none is better, ``refine_passes`` passes are done, or the share of
   the time limit is spent.

Effort, not time, ends each stage on most tasks: the coarse MILP stops after
``coarse_max_nodes`` branch-and-bound nodes and every fine pass after ``pass_max_nodes``
(1: the root node, whose heuristics find the pass's plans; proving them costs seconds), so
the plan is the same on any CPU and load; the time shares are only the backstop.

The window constraints, for a plan ``p^c`` with ``T_c`` knots and half-width ``w``
(``ρ = T / T_c``; in steps 3-4 the plan is already fine, ``ρ = 1``)::

       z^a_k ≤ max{ [p^c_j ∈ a] : |k − ρ j| ≤ w }              (being inside a)
       f^a_{i,k} ≤ max{ [a_i·p^c_j ≥ b_i] : |k − ρ j| ≤ w }     (leaving a by face i;
                                                                  obstacles alike)
       s^c_k ≤ max{ [p^c_j ∈ cell c] : |k − ρ j| ≤ w }           (free cells, box obstacles)
       λ_k ≤ [|k − ρ l^c| ≤ w]                                   (loop start)

Continuous variables (the trajectory itself) are untouched, so each fine solve
still optimises the motion; only the combinatorics shrink.  Formulas with ``X``
skip all this: they count steps, and a coarse step is ``r`` fine ones.  Every
restricted MILP only adds constraints, so its plans are plans of the full problem,
and only a better plan replaces the best one: the passes can cost time, never a
plan.  When ``T`` is not a multiple of ``T_c`` (no seed), the fine MILP is
restricted to ``± r`` steps around the coarse knots instead; if that finds no plan,
or the coarse plan fails, the planner solves the unrestricted MILP with the time
that is left.

Optimality: the restricted optimum is not the full one's.  The planner calls
it OPTIMAL only when :func:`~.bounds.effort_lower_bound` certifies the
objective within ``mip_gap`` of a bound that holds for the full problem;
otherwise FEASIBLE, with the certified gap (when there is a bound) in the reason.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Optional

import numpy as np

from ..ltl.ast import Formula, Unary, subformulas
from ..ltl.grammar import Op
from .bounds import region_box, visit_targets
from .cells import cells_holding
from .config import PlannerConfig
from .precheck import conjuncts
from .results import PlanResult
from .world import BOUNDARY_TOL, World

if TYPE_CHECKING:
    from .encoding import Model

MIN_COARSE_STEPS = 5


def coarse_config(cfg: PlannerConfig, formula: Formula) -> Optional[PlannerConfig]:
    """Settings of the coarse plan (same duration), or None when coarse-to-fine is off or pointless.

    Formulas with ``X`` count steps, and a coarse step is not a fine one, so they go straight to
    the full MILP."""
    r = int(cfg.coarse_factor)
    if r <= 1 or cfg.horizon // r < MIN_COARSE_STEPS:
        return None
    if any(isinstance(g, Unary) and g.op is Op.NEXT for g in subformulas(formula)):
        return None
    tc = int(cfg.horizon) // r
    return cfg.replace(horizon=tc, dt=cfg.dt * cfg.horizon / tc, coarse_factor=0, max_nodes=cfg.coarse_max_nodes,
                       time_limit=max(cfg.time_limit * cfg.coarse_time_share, 0.1))


def coarse_configs(cfg: PlannerConfig, formula: Formula, world: World) -> list:
    """The coarse plans to try in turn, as ``(settings, retry)`` (``retry``: a timeout gets a
    second, longer try before the next one).

    Without obstacles, with ``coarser_first``: first ``2·coarse_factor`` (e.g. 5 steps of 4 s for
    T = 40) when that still has ``MIN_COARSE_STEPS`` steps.  Its MILP is small enough to be
    solved close to optimal within its share even on a loaded machine, where the ``coarse_factor``
    MILP often stops at a poor first incumbent, and its visiting order is what the fine passes
    cannot change; when it finds none (too few steps to fit the visits, or no time), the
    ``coarse_factor`` plan follows.  That first try only plans paths that end hovering: a free
    loop's period and phase in steps that long are more than the fine passes' windows can
    repair; formulas whose ``G F`` targets have no common point (so no plan can hover) skip it,
    and so do formulas that avoid a region all along (``G ¬χ``, an obstacle in effect) and
    chains of as many ordered visits as the try has steps after the start.  With obstacles ``coarse_factor`` and then half of it,
    since a path through doorways spends a step per free cell it crosses (see :mod:`.cells`)
    and a coarse plan of few long steps often cannot fit."""
    first = coarse_config(cfg, formula)
    if first is None:
        return []
    out = [(first, True)]
    if world.obstacles and cfg.coarse_factor // 2 > 1:
        second = coarse_config(cfg.replace(coarse_factor=cfg.coarse_factor // 2), formula)
        if second is not None:  # twice the steps, twice the time share
            out.append((second.replace(time_limit=2 * second.time_limit), True))
    elif not world.obstacles and cfg.coarser_first and cfg.loop != "free" and _may_hover(formula, world) \
            and not _avoids_always(formula):
        coarser = coarse_config(cfg.replace(coarse_factor=2 * cfg.coarse_factor), formula)
        if coarser is not None and _longest_chain(formula) < coarser.horizon - 1:
            # hover only: a free loop's period and phase in steps this long are too coarse to repair
            out.insert(0, (coarser.replace(loop="hover"), False))
    return out


def _longest_chain(formula: Formula) -> int:
    """The most visits some conjunct orders (``F (a & F (b & …))``, responses): a plan of ``n``
    steps has ``n − 1`` knots after the start, too few to accelerate between that many visits."""
    return max((len(c) for c in visit_targets(formula)[0]), default=0)


def _avoids_always(formula: Formula) -> bool:
    """Whether a conjunct is ``G ¬χ``: a region avoided all along acts like an obstacle, and steps
    of 4 s pass it with detours the fine passes cannot straighten (as with walls, see above)."""
    return any(isinstance(c, Unary) and c.op is Op.GLOBALLY and isinstance(c.operand, Unary)
               and c.operand.op is Op.NOT for c in conjuncts(formula))


def _may_hover(formula: Formula, world: World) -> bool:
    """False when no plan can end hovering: the boxes of the targets its loop must visit again and
    again (``G F`` operands, response cycles; :func:`~.bounds.visit_targets`) have no common point."""
    boxes = [region_box(t, world) for t in visit_targets(formula)[1]]
    if len(boxes) < 2 or any(b is None for b in boxes):
        return True
    return bool(np.all(np.max([b[0] for b in boxes], axis=0) <= np.min([b[1] for b in boxes], axis=0)))


def as_plan(out, cfg: PlannerConfig) -> PlanResult:
    """A solve outcome (``X (12, T+1)``, ``U``, ``lam``) as the fine plan whose schedule the next
    windowed MILP follows."""
    from .results import PlanStatus

    return PlanResult(PlanStatus.FEASIBLE, "", states=out.X.T, inputs=out.U.T,
                      loop_index=int(np.argmax(out.lam)), horizon=cfg.horizon)


def resample(coarse: PlanResult, cfg: PlannerConfig, dynamics) -> Optional[tuple[np.ndarray, np.ndarray, int]]:
    """The coarse plan as a fine one: ``(states (T+1, 12), inputs (T, 6), loop)``, or None when
    ``T`` is not a multiple of the coarse horizon.

    Each coarse input is held for ``ρ = T / T_c`` fine steps; under the exact zero-order hold
    that is the same continuous path with the same L1 effort, so a verified coarse plan is
    (after the fine verifier agrees) a fine plan at no solver cost.  The loop starts at fine
    step ``ρ·l_c``; a hovering coarse plan (its last step at rest) hovers at ``T - 1``."""
    T, Tc = int(cfg.horizon), int(coarse.horizon)
    if Tc <= 0 or T % Tc or np.asarray(coarse.inputs).shape[0] != Tc:
        return None
    rho = T // Tc
    inputs = np.repeat(np.asarray(coarse.inputs, float), rho, axis=0)
    states = dynamics.rollout(np.asarray(coarse.states, float)[0], inputs, cfg.dt)
    loop = T - 1 if coarse.loop_index == Tc - 1 else rho * int(coarse.loop_index)
    return states, inputs, loop


def _windows(flags: np.ndarray, T: int, rho: float, width: int) -> np.ndarray:
    """flags (T_c, …) of coarse knots → (…, T) fine allowances: 1 where a flagged knot is within ±width."""
    out = np.zeros(flags.shape[1:] + (T,))
    for j, row in enumerate(flags):
        centre = int(round(rho * j))
        lo, hi = max(0, centre - width), min(T, centre + width + 1)
        out[..., lo:hi] = np.maximum(out[..., lo:hi], np.asarray(row, float)[..., None])
    return out


def _held(flags: np.ndarray, hold: int) -> np.ndarray:
    """flags (…, T) → 1 where the flag holds on every step within ±hold (clipped to the horizon)."""
    flags = np.asarray(flags, bool)
    out = np.zeros(flags.shape)
    T = flags.shape[-1]
    for k in range(T):
        out[..., k] = np.all(flags[..., max(0, k - hold):k + hold + 1], axis=-1)
    return out


def hold_schedule(model: "Model", plan: PlanResult, world: World, cfg: PlannerConfig, hold: int) -> None:
    """Keep the fine ``plan``'s region memberships fixed away from its switches: a knot inside a
    region on every step within ``±hold`` stays inside (``z_k = 1``), and one outside by a face on
    every such step stays outside by it (its first such face, ``f_{i,k} = 1``).

    Why: with only the snap's upper bounds (``z ≤`` the plan's membership) the root LP may
    drop any membership, and HiGHS spends most of a snap's time in root cuts and a sub-MIP
    before its first plan; a plan's effort mostly moves where it enters and leaves regions, so the
    snap keeps that freedom only within ``hold`` steps of each switch.  Constraints only: its plans are
    plans of the full problem; the caller snaps again without it when this leaves none."""
    import casadi as ca

    T = int(cfg.horizon)
    P = np.asarray(plan.states)[:T, :3]
    o = model.opti
    for name, z in (model.knot_atoms or {}).items():
        if isinstance(z, ca.DM) or not z.is_symbolic():
            continue
        o.subject_to(z >= ca.DM(_held(world.regions[name].contains(P, BOUNDARY_TOL), hold)))
    for name, (rows, fb) in (model.knot_faces or {}).items():
        r = world.regions[name]
        held = _held((P @ r.A[rows].T >= r.b[rows][None, :] + cfg.margin + 1e-6).T, hold)  # (faces, T)
        first = np.zeros_like(held)
        for k in np.flatnonzero(held.any(axis=0)):
            first[np.argmax(held[:, k]), k] = 1.0  # one face per knot: a negative atom allows no more
        o.subject_to(ca.vec(fb) >= ca.vec(ca.DM(first)))


def restrict_to_schedule(model: "Model", coarse: PlanResult, world: World, cfg: PlannerConfig,
                         width: Optional[int] = None) -> None:
    """Add the window constraints of the module docstring to ``model`` (``width``: the window's
    half-width in fine steps, default ``ρ``; 0 keeps each fine step to what ``coarse`` did there,
    for a plan already at the fine steps)."""
    import casadi as ca

    T, Tc = int(cfg.horizon), int(coarse.horizon)
    rho = T / Tc
    width = max(1, int(round(rho))) if width is None else int(width)
    P = np.asarray(coarse.states)[:Tc, :3]  # the coarse trace positions (knots 0..T_c-1)
    o = model.opti
    for name, z in (model.knot_atoms or {}).items():
        if isinstance(z, ca.DM) or not z.is_symbolic():  # constant, or 1 - Σ faces (restricted below)
            continue
        allow = _windows(world.regions[name].contains(P, BOUNDARY_TOL)[:, None], T, rho, width)[0]
        o.subject_to(z <= ca.DM(allow))
    for name, (rows, fb) in (model.knot_faces or {}).items():
        r = world.regions[name]
        separates = P @ r.A[rows].T >= r.b[rows][None, :] - 1e-6  # (T_c, faces)
        allow = _windows(separates, T, rho, width)  # (faces, T)
        o.subject_to(ca.vec(fb) <= ca.vec(ca.DM(allow)))
    for r, rows, fb in model.obstacle_faces or []:  # pass each obstacle on the side the coarse plan did
        separates = P @ r.A[rows].T >= r.b[rows][None, :] - 1e-6
        o.subject_to(ca.vec(fb) <= ca.vec(ca.DM(_windows(separates, T, rho, width))))
    if model.free_cells is not None:  # stay in the free cells the coarse knots were in
        lo, hi, s = model.free_cells
        o.subject_to(ca.vec(s) <= ca.vec(ca.DM(_windows(cells_holding(lo, hi, P), T, rho, width))))
    if not model.hover:
        loop = np.zeros((Tc, 1))
        loop[min(max(coarse.loop_index, 0), Tc - 1)] = 1
        allow = _windows(loop, T, rho, width)[0]
        o.subject_to(model.lam <= ca.DM(allow))
