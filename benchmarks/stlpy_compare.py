"""Our lasso MILP vs stlpy's standard MICP encoding, on one solver (HiGHS).

Same dynamics (the 12D ZOH double integrator, y = position), same regions
(config/worlds/drone.yaml boxes; closed, as in our MILP and verifier: inside is
``lo ≤ p ≤ hi``, outside only ``ε`` = margin away, so stlpy's inside predicates are
shifted by ``ε`` against its robustness constraint ``ρ ≥ ε``), same
limits, same L1 effort objective, same horizon; the formula as bounded STL
over the T knots of our trace (``F`` → ``F[0,T-1]``, ``G`` → ``G[0,T-1]``,
``U`` → ``U[0,T-1]``, ``F(a ∧ F b)`` → ``F[0,h](a ∧ F[0,h] b)`` with
``h = (T-1)//2``), plus a terminal rest (``v = 0, u = 0`` at the last knot),
which is what our ``hover`` lasso imposes.  stlpy builds its model with
gurobipy (the pip licence is size-limited for *solving*, not for building);
the model is written as MPS and solved with ``highspy``.  Ours is solved
through CasADi's bundled HiGHS.  Both get the same time limit, MIP gap and
one thread.  Differences left: our encoding also bounds the path *between*
knots (Bézier mid points) and uses the effort lower-bound cut
(nl2ltl_ros/planning/bounds.py); stlpy unrolls the STL tree (one binary per
predicate and step, U quadratic in T) with M = 1000.

Ours keeps its continuous semantics (``G``/``U`` hold between knots too); stlpy's STL
holds at the knots only.  Needs the ``bench`` extra (stlpy, gurobipy, highspy).

    nice python benchmarks/stlpy_compare.py --horizons 20 40 --time-limit 20
"""

from __future__ import annotations

import argparse
import json
import os
import tempfile
import time
from pathlib import Path

import numpy as np
from tqdm import tqdm

from nl2ltl_ros.ltl.ast import Atom, Binary, Unary
from nl2ltl_ros.ltl.grammar import Op
from nl2ltl_ros.ltl.infix import parse_infix
from nl2ltl_ros.planning import Planner, PlannerConfig, load_world
from nl2ltl_ros.planning.dynamics import discretize, start_state

PROBLEMS = [
    "F ( blue_room )", "F ( orange_room )", "F ( landmark_3 )",
    "F ( blue_room & F ( green_room ) )", "F ( landmark_1 & F ( red_room ) )", "F ( yellow_room & F ( purple_room ) )",
    "F ( blue_room ) & G ( first_floor )", "F ( red_room ) & G ( first_floor )", "F ( landmark_1 ) & G ( first_floor )",
    "F ( purple_room & ~ landmark_3 )", "F ( second_floor & ~ green_room )", "F ( red_room & ~ landmark_1 )",
    "~ ( landmark_1 ) U ( orange_room )", "~ ( red_room ) U ( blue_room )", "~ ( green_room ) U ( yellow_room )",
]


def stl_formula(f, world, T, eps):
    from stlpy.STL import LinearPredicate

    # stlpy's robustness constraint (rho >= eps on every predicate) would make inside eps-robust
    # too; our regions are closed (inside: lo <= p <= hi), outside only eps away.  So the inside
    # predicates are shifted by eps: (p - lo + eps) >= eps  <=>  p >= lo.
    def inside(name):
        lo, hi = world.regions[name].box
        preds = []
        for i in range(3):
            e = np.zeros(3)
            e[i] = 1.0
            preds += [LinearPredicate(e, lo[i] - eps), LinearPredicate(-e, -hi[i] - eps)]
        out = preds[0]
        for p in preds[1:]:
            out = out & p
        return out

    def outside(name):
        lo, hi = world.regions[name].box
        preds = []
        for i in range(3):
            e = np.zeros(3)
            e[i] = 1.0
            preds += [LinearPredicate(-e, -lo[i]), LinearPredicate(e, hi[i])]
        out = preds[0]
        for p in preds[1:]:
            out = out | p
        return out

    def prop(g):
        if isinstance(g, Atom):
            return inside(g.name)
        if isinstance(g, Unary) and g.op is Op.NOT and isinstance(g.operand, Atom):
            return outside(g.operand.name)
        if isinstance(g, Binary) and g.op is Op.AND:
            return prop(g.left) & prop(g.right)
        raise ValueError(f"not supported here: {g!r}")

    h = (T - 1) // 2

    def tr(g, end):
        if isinstance(g, Unary) and g.op is Op.FINALLY:
            inner = g.operand
            nested = isinstance(inner, Binary) and isinstance(inner.right, Unary) and inner.right.op is Op.FINALLY
            if nested:
                return (prop(inner.left) & tr(inner.right, h)).eventually(0, h)
            return prop(inner).eventually(0, end)
        if isinstance(g, Unary) and g.op is Op.GLOBALLY:
            return prop(g.operand).always(0, end)
        if isinstance(g, Binary) and g.op is Op.UNTIL:
            return prop(g.left).until(prop(g.right), 0, end)
        if isinstance(g, Binary) and g.op is Op.AND:
            return tr(g.left, end) & tr(g.right, end)
        return prop(g)

    return tr(f, T - 1)


def stlpy_model(text, world, cfg, path):
    """Build stlpy's MICP for ``text`` and write it to ``path`` (MPS). Returns (build s, binaries)."""
    import gurobipy as gp
    from stlpy.solvers import GurobiMICPSolver
    from stlpy.systems import LinearSystem

    T = cfg.horizon
    a, b = discretize(cfg.dt)
    c = np.zeros((3, 12))
    c[:, :3] = np.eye(3)
    sys_ = LinearSystem(a, b, c, np.zeros((3, 6)))
    t0 = time.perf_counter()
    spec = stl_formula(parse_infix(text), world, T, cfg.margin)
    s = GurobiMICPSolver(spec, sys_, start_state(world.start), T - 1, robustness_cost=False, verbose=False)  # T knots
    s.model.setParam("OutputFlag", 0)
    s.AddRobustnessConstraint(cfg.margin)
    big = 1e3
    lo = np.r_[world.lower, [-cfg.max_attitude] * 3, [-cfg.max_velocity] * 3, [-cfg.max_attitude_rate] * 3]
    hi = np.r_[world.upper, [cfg.max_attitude] * 3, [cfg.max_velocity] * 3, [cfg.max_attitude_rate] * 3]
    s.AddStateBounds(lo, hi)
    umax = np.r_[[cfg.max_acceleration] * 3, [cfg.max_attitude_accel] * 3]
    s.AddControlBounds(-umax, umax)
    s.model.addConstr(s.x[6:, T - 1] == 0)  # terminal rest = our hover lasso
    s.model.addConstr(s.u[:, T - 1] == 0)
    ab = s.model.addMVar((6, s.T), lb=0.0, ub=big)
    s.model.addConstr(ab >= s.u)
    s.model.addConstr(ab >= -s.u)
    s.model.setObjective(cfg.dt * ab.sum(), gp.GRB.MINIMIZE)
    s.model.update()
    s.model.write(str(path))
    build = time.perf_counter() - t0
    return build, int(s.model.NumBinVars)


def solve_mps(path, cfg, time_limit):
    import highspy

    h = highspy.Highs()
    h.setOptionValue("output_flag", False)
    h.readModel(str(path))
    for k, v in (("time_limit", float(time_limit)), ("mip_rel_gap", float(cfg.mip_gap)), ("threads", 1),
                 ("random_seed", 0)):
        h.setOptionValue(k, v)
    t0 = time.perf_counter()
    h.run()
    wall = time.perf_counter() - t0
    status = h.modelStatusToString(h.getModelStatus())
    info = h.getInfo()
    obj = info.objective_function_value if info.primal_solution_status == 2 else None
    return wall, status, obj


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--horizons", type=int, nargs="+", default=[20])
    ap.add_argument("--duration", type=float, default=20.0)
    ap.add_argument("--time-limit", type=float, default=30.0)
    ap.add_argument("--out", default="benchmarks/results/planner")
    ap.add_argument("--coarse-factor", type=int, default=0,
                    help="ours with coarse-to-fine (PlannerConfig.coarse_factor); 0, the default, compares "
                         "encoding against encoding on one solver")
    ap.add_argument("--replot", action="store_true", help="rewrite the table from the recorded json")
    args = ap.parse_args(argv)
    if args.replot:
        return write_report(Path(args.out))
    world = load_world("drone")
    rows = []
    tmp = Path(tempfile.mkdtemp())
    for T in args.horizons:
        cfg = PlannerConfig(horizon=T, dt=args.duration / T, time_limit=args.time_limit, loop="hover",
                            coarse_factor=args.coarse_factor)
        planner = Planner(cfg, world)
        for text in tqdm(PROBLEMS, desc=f"T={T}", unit="problem"):
            r = planner.plan(text)
            mps = tmp / "stlpy.mps"
            try:
                build, nbin = stlpy_model(text, world, cfg, mps)
                wall, status, obj = solve_mps(mps, cfg, args.time_limit)
                err = ""
            except Exception as e:  # noqa: BLE001 - report, do not hide
                build, nbin, wall, status, obj, err = float("nan"), 0, float("nan"), "error", None, str(e)
            rows.append({"formula": text, "horizon": T, "ours_status": r.status.value, "ours_solve_s": r.solve_time,
                         "ours_build_s": r.build_time, "ours_binaries": r.num_binaries,
                         "ours_objective": r.to_dict()["objective"], "ours_verified": r.verified,
                         "stlpy_status": status, "stlpy_solve_s": wall, "stlpy_build_s": build,
                         "stlpy_binaries": nbin, "stlpy_objective": obj, "stlpy_error": err})
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    load = [round(x, 2) for x in os.getloadavg()]
    (out / "stlpy_compare.json").write_text(json.dumps({"args": vars(args), "load_avg_1_5_15_at_end": load,
                                                        "rows": rows}, indent=1))
    return write_report(out)


def write_report(out: Path) -> int:
    """The markdown table and summary from ``stlpy_compare.json`` in ``out``."""
    d = json.loads((out / "stlpy_compare.json").read_text())
    rows, limit, load = d["rows"], d["args"]["time_limit"], d.get("load_avg_1_5_15_at_end")
    lines = ["| formula | T | ours: status, HiGHS s, binaries, effort | stlpy: status, HiGHS s, binaries, effort "
             "| time ratio stlpy/ours | binaries ratio |", "|---|---|---|---|---|---|"]
    fo = lambda v: "-" if v is None else f"{v:.3f}"  # noqa: E731
    for x in rows:
        ratio_t = x["stlpy_solve_s"] / max(x["ours_solve_s"], 1e-3)
        ratio_b = x["stlpy_binaries"] / max(x["ours_binaries"], 1)
        lines.append(f"| `{x['formula']}` | {x['horizon']} | {x['ours_status']}, {x['ours_solve_s']:.2f}, "
                     f"{x['ours_binaries']}, {fo(x['ours_objective'])} | {x['stlpy_status']}, "
                     f"{x['stlpy_solve_s']:.2f}, {x['stlpy_binaries']}, {fo(x['stlpy_objective'])} | "
                     f"{ratio_t:.1f} | {ratio_b:.1f} |")
    ok = [x for x in rows if x["stlpy_status"] != "error"]
    ts = [x["stlpy_solve_s"] / max(x["ours_solve_s"], 1e-3) for x in ok]
    bs = [x["stlpy_binaries"] / max(x["ours_binaries"], 1) for x in ok]
    if ts:
        lines.append(f"\nGeometric mean ratios (stlpy / ours): solve time {np.exp(np.mean(np.log(ts))):.1f}x, "
                     f"binaries {np.exp(np.mean(np.log(bs))):.1f}x over {len(ts)} problems "
                     f"(times capped by the {limit:g} s limit).")
        capped_s = sum(x["stlpy_status"] != "Optimal" for x in ok)
        capped_o = sum(x["ours_status"] != "optimal" for x in ok)
        slower = sorted(t for t in ts if t < 1.0)
        lines.append(f"At the limit: stlpy {capped_s}, ours {capped_o} of {len(ok)}. Ours slower on "
                     f"{len(slower)} (ratio {', '.join(f'{t:.2f}' for t in slower) or '-'}). Lower effort: ours "
                     f"{sum(x['ours_objective'] < x['stlpy_objective'] - 1e-3 for x in ok)}, stlpy "
                     f"{sum(x['stlpy_objective'] < x['ours_objective'] - 1e-3 for x in ok)}.")
    if load:
        lines.append(f"\nLoad average (1/5/15 min) at the end: {load[0]} / {load[1]} / {load[2]} (2 cores).")
    lines.append("\nBoundary: regions closed (inside: lo <= p <= hi), outside only eps = margin away, in both "
                 "encodings (stlpy's inside predicates shifted by eps against its rho >= eps constraint). Ours "
                 "also holds G/U on the continuous path between knots (continuous_semantics) and keeps the "
                 "Bezier mid points in bounds; stlpy's hold at the knots only, so its plans may cut corners "
                 "(lower effort on some rows).")
    text = "\n".join(lines) + "\n"
    (out / "stlpy_compare.md").write_text(text)
    print(text)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
