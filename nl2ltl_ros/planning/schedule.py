"""A first schedule for obstacle worlds: a discrete search over the free cells and the automaton.

Why: with walls the fine MILP has about 1000 cell binaries, and neither it nor the coarse MILPs
of :mod:`.refine` find a first plan of a multi-floor task within the default limit, although
such plans exist.  Which cells and regions to pass, in which order, is a graph search; the MILP
is then only asked for the trajectory near that schedule (``restrict_to_schedule``).

Graph (:mod:`.waypoints`).  Waypoints in the free cells (overlap and cell centres, region
points, points beside the regions the formula negates), joined when one convex cell holds both,
so a straight move between them is free; a move costs its rest-to-rest time; each move's word
(the letters it crosses) is exact, since regions are convex.

Search.  Dijkstra over ``(waypoint, automaton state)`` (:mod:`.automaton`, stutter-closed reads of
each segment's word), by time.  Hover: the first ``(w, q)`` popped with ``σ(w)^ω`` accepted from
``q`` ends the path (the plan hovers there).  Lasso (the formula needs a cycle): for the cheapest
accepting product edges ``(u, q) → (v, q')`` a second Dijkstra from ``(v, q')`` back to
``(u, q)`` closes the cycle; the cheapest prefix + cycle wins.

Then (:mod:`.timeline`): the path is shortened within the cells, its region visits moving inside
their regions (kept only when the automaton still accepts its words), timed by per-axis
rest-to-rest runs, rests ``dt`` at its region visits, and its positions at the fine knots ``k·dt``
(a hovering path stretched or compressed to ``FILL`` of ``T·dt``, a lasso scaled to close at
``T``) are a plan at the fine steps for
:func:`~.refine.restrict_to_schedule`, whose window lets every switch move by
``± schedule_window`` steps.  Nothing here is a proof: the MILP and the verifier decide; no
schedule (None) or no restricted plan falls through to the coarse MILPs.
"""

from __future__ import annotations

import heapq
import math
import time
from typing import Optional

import numpy as np

from ..ltl.ast import Formula, atoms
from .analysis import polarity
from .automaton import AutomatonTooLarge, buchi
from .cells import free_cells
from .config import PlannerConfig
from .results import PlanResult
from .timeline import duration, smooth, stamp
from .waypoints import ScheduleGraph, letter_of, segment_word, travel_time
from .world import BOUNDARY_TOL, World

LASSO_CANDIDATES = 12  # accepting product edges tried as the closing edge of a cycle
MAX_STRETCH = 1.5  # a path estimated longer than this many horizons is given up
# more atoms: Spot's automaton can grow past what a search (and its uninterruptible translation) is worth
# (8 responses over 16 atoms: 31 s and 1152 states; the suite's largest task has 7 atoms)
MAX_ATOMS = 8


def _dijkstra(g: ScheduleGraph, aut, sources: dict, cost: np.ndarray, stop=None):
    """Shortest times over ``(waypoint, state)`` from ``sources {node: time}``; ``stop(node)`` ends
    the search at the first node popped that it accepts.  → ``(dist, parent, accepting edges, stopped)``."""
    dist, parent, acc_edges = dict(sources), {n: None for n in sources}, []
    heap = [(t, n) for n, t in sources.items()]
    heapq.heapify(heap)
    done = set()
    while heap:
        t, node = heapq.heappop(heap)
        if node in done:
            continue
        done.add(node)
        if stop is not None and stop(node):
            return dist, parent, acc_edges, node
        i, q = node
        for j in np.flatnonzero(g.adj[i]):
            j = int(j)
            c = t + cost[i, j]
            for q2, acc in aut.read(q, g.word(i, j)):
                nxt = (j, q2)
                if acc:
                    acc_edges.append((t + cost[i, j], node, nxt))
                if c < dist.get(nxt, math.inf) - 1e-9:
                    dist[nxt], parent[nxt] = c, node
                    heapq.heappush(heap, (c, nxt))
    return dist, parent, acc_edges, None


def _path(parent: dict, node) -> list:
    out = []
    while node is not None:
        out.append(node[0])
        node = parent[node]
    return out[::-1]


def search(formula: Formula, world: World, cfg: PlannerConfig, start: np.ndarray, loop: str = "auto"):
    """``(waypoints (m, 3), loop point index or None, visit flags (m,))`` of the fastest schedule
    found, or None (visits: the start and the region points, which the path must not cut).

    ``loop``: ``hover`` (end at rest), ``free`` (a lasso), ``auto`` (hover, else a lasso)."""
    cells = free_cells(world, cfg.margin)
    if cells is None or len(atoms(formula)) > MAX_ATOMS:
        return None
    try:
        aut = buchi(formula)
    except AutomatonTooLarge:
        return None
    negated = {n for n, signs in polarity(formula).items() if -1 in signs}
    g = ScheduleGraph(world, atoms(formula), *cells, start, avoid=negated)
    v, a = float(cfg.max_velocity), float(cfg.max_acceleration)
    cost = travel_time(g.P[None, :, :] - g.P[:, None, :], v, a)
    sources = {(0, q): 0.0 for q in aut.start(g.letters[0])}
    if not sources:
        return None
    if loop in ("auto", "hover"):
        _, parent, _, end = _dijkstra(g, aut, sources, cost, stop=lambda n: aut.hover_ok(n[1], g.letters[n[0]]))
        if end is not None:
            path = _path(parent, end)
            return g.P[path], None, g.visit[path]
        if loop == "hover":
            return None
    dist, parent, acc_edges, _ = _dijkstra(g, aut, sources, cost)
    best, tried = None, set()
    for t_e, u, w in sorted(acc_edges, key=lambda e: e[0]):
        if len(tried) >= LASSO_CANDIDATES or (best is not None and t_e >= best[0]):
            break
        if (u, w) in tried:
            continue
        tried.add((u, w))
        back, bparent, _, hit = _dijkstra(g, aut, {w: 0.0}, cost, stop=lambda n, u=u: n == u)
        if hit is not None and (best is None or t_e + back[hit] < best[0]):
            best = (t_e + back[hit], _path(parent, u), _path(bparent, hit))
    if best is None:
        return None
    prefix, cycle = best[1], best[2]
    return g.P[prefix + cycle], len(prefix) - 1, g.visit[prefix + cycle]


def accepts(aut, names, regions, points: np.ndarray, loop: Optional[int]) -> bool:
    """Whether the automaton accepts the path's words: ending hovering at its last point
    (``loop`` None), or closing the cycle from waypoint ``loop`` to the end through an accepting
    transition (the last point is the loop point)."""
    def letter(p):
        return letter_of(names, regions, p)

    words = [segment_word(names, regions, p, q) for p, q in zip(points[:-1], points[1:])]
    states = {(q, False) for q in aut.start(letter(points[0]))}
    at_loop = states if loop == 0 else set()
    for k, w in enumerate(words):
        states = {(t, acc or a) for q, acc in states for t, a in aut.read(q, w)}
        if loop is not None and k + 1 == loop:
            at_loop = {(q, False) for q, _ in states}
    if loop is None:
        return any(aut.hover_ok(q, letter(points[-1])) for q, _ in states)
    closed = {(q, False) for q, _ in at_loop}
    for w in words[loop:]:
        closed = {(t, acc or a) for q, acc in closed for t, a in aut.read(q, w)}
    return any(acc and (q, False) in at_loop for q, acc in closed)


def first_schedule(formula: Formula, world: World, cfg: PlannerConfig, x0: np.ndarray,
                   found_s: Optional[list] = None) -> Optional[PlanResult]:
    """The schedule as a plan at the fine steps (:func:`~.timeline.stamp`), or None (no free cells,
    none found, too long).  The path is shortened (:func:`~.timeline.smooth`) when the automaton
    still accepts it.  ``found_s``: gets the found path's duration at the limits [s] when it was too long."""
    x0 = np.asarray(x0, float)
    found = search(formula, world, cfg, x0[:3], cfg.loop)
    if found is None:
        return None
    points, loop, visit = found
    visit = visit.copy()
    lo, hi = free_cells(world, cfg.margin)
    names = sorted(atoms(formula))
    regions = [world.regions[n] for n in names]
    def letter(p):
        return letter_of(names, regions, p)

    for k in range(1, len(points)):  # a waypoint that touches a region its moves do not cross
        around = [letter(0.5 * (points[k] + points[j])) for j in (k - 1, k + 1) if j < len(points)]
        visit[k] |= any(not letter(points[k]) <= m for m in around)
    fixed = {0} | (set() if loop is None else {loop, len(points) - 1})  # visits move, inside their regions
    short = smooth(points, lo, hi, fixed, lambda p: [r.box for r in regions if r.contains(p, BOUNDARY_TOL)])
    if accepts(buchi(formula), names, regions, short, loop):
        points = short
    dwell = (set(np.flatnonzero(visit).tolist()) | fixed) - {0}
    plan = stamp(points, loop, cfg, x0, MAX_STRETCH, dwell=dwell)
    if plan is None and found_s is not None:  # too long: its estimate, for the user's note
        found_s.append(duration(points, cfg, dwell))
    return plan


def scheduled(planner, formula: Formula, cfg: PlannerConfig, x0: np.ndarray, times: tuple, timing):
    """The planner's first stage in obstacle worlds: the fine MILP restricted to :func:`first_schedule`
    within ``± schedule_window`` steps, with no node limit, until its first plan or ``COARSE_RETRY_END``
    of the time limit, then the planner's local search → :class:`~.certify.Attempt`; else a note
    why not (the coarse plans follow with what is left).  ``times``: ``(stage start, end of the
    shortcut's shares, deadline)``."""
    from .certify import Attempt, certified_target, effort_bound
    from .planner import COARSE_RETRY_END

    t_stage, shortcut_end, deadline = times
    found_s: list = []
    with timing.stage("coarse"):
        sched = first_schedule(formula, planner.world, cfg, x0, found_s)
    if sched is None:
        horizon_s = cfg.horizon * cfg.dt
        if found_s and found_s[0] > horizon_s:  # say so: the user can lengthen the horizon, we cannot
            return (f" (the free-cell schedule takes about {found_s[0]:.0f} s at the speed and acceleration "
                    f"limits (an estimate), more than the {horizon_s:g} s horizon: a longer horizon or dt "
                    f"may plan it)")
        return ""
    hover = sched.loop_index == cfg.horizon - 1
    target = certified_target(effort_bound(formula, planner.world, cfg, x0, hover), cfg)
    first = min(deadline, t_stage + COARSE_RETRY_END * cfg.time_limit)
    out = planner._solve(formula, cfg.replace(pass_max_nodes=0, max_improving_solutions=1), x0, hover, first,
                         timing, sched, width=cfg.schedule_window, target=target)
    if not planner._better(formula, cfg, x0, out, math.inf, timing):
        return f" (the free-cell schedule found none: {out.outcome.value})"
    share = min(deadline, max(shortcut_end, time.perf_counter() + 0.5 * cfg.refine_time_share * cfg.time_limit))
    return Attempt(planner._improve(formula, cfg, x0, hover, out, share, timing, target), hover, refined=True)
