"""Steady-offset trials (issue 23 §1): does a plan still satisfy its formula when the whole path is
shifted by one steady offset (steady wind, a position estimate a few centimetres off)?

For each task of the planner task suite (``benchmarks/planner_tasks.py``: the same families, AP
choices, starts and dataset sample for the same seed) the planner plans once with
``robustness: 0`` (plans that only touch their regions, the behaviour before the setting) and
once with the default robustness (0.2 m).  Each verified plan is shifted by ``--trials`` offsets
drawn from N(0, σ² I) per axis, and the shifted plan is checked by the verifier's trace
evaluator (:func:`nl2ltl_ros.planning.robust.offset_holds`) on its knot trace and on the dense
re-sampling of its continuous path.  It reports the share of trials that still satisfy the
formula (over all trials of all plans, and the per-plan median), the reported space robustness
and the planning time, and the load average (``os.getloadavg``) before and after.

    nice -n 15 python benchmarks/offset_trials.py                  # 1 AP choice x 2 starts, 20 dataset formulas
    nice -n 15 python benchmarks/offset_trials.py --sigma 0.05 --trials 200 --dataset 0

Writes ``benchmarks/results/planner/offset_trials.json`` and ``offset_trials.md``.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))

from planner_tasks import make_tasks  # noqa: E402

from nl2ltl_ros.planning import Planner, PlannerConfig, load_world  # noqa: E402
from nl2ltl_ros.planning.robust import offset_holds  # noqa: E402


def trial(task: dict, planner: Planner, world, offsets: np.ndarray) -> dict:
    t0 = time.perf_counter()
    r = planner.plan(task["formula"], start=task["start"])
    wall = time.perf_counter() - t0
    rec = dict(task, status=r.status.value, wall=wall, reason=r.reason,
               robustness=None if not math.isfinite(r.robustness) else float(r.robustness))
    if not r.ok:
        return rec
    f = planner._parse(task["formula"])[0]  # as the planner read it (infix or Spot syntax)
    cfg = planner.config
    held = [offset_holds(f, world, r.states, r.inputs, r.loop_index, off, cfg.dt, cfg.dense_samples)
            for off in offsets]
    rec["knots_hold"] = float(np.mean([k for k, _ in held]))
    rec["dense_hold"] = float(np.mean([d for _, d in held]))
    rec["margin_met"] = "could not be met" not in r.reason
    return rec


def summary(records: list[dict]) -> dict:
    planned = [r for r in records if "knots_hold" in r]
    rob = [r["robustness"] for r in planned if r["robustness"] is not None]
    return {
        "tasks": len(records), "planned": len(planned),
        "knots_hold": float(np.mean([r["knots_hold"] for r in planned])) if planned else math.nan,
        "dense_hold": float(np.mean([r["dense_hold"] for r in planned])) if planned else math.nan,
        "plans_all_hold": sum(r["dense_hold"] == 1.0 for r in planned),
        "plans_99_hold": sum(r["dense_hold"] >= 0.99 for r in planned),
        "median_plan_dense_hold": float(np.median([r["dense_hold"] for r in planned])) if planned else math.nan,
        "robustness_median": float(np.median(rob)) if rob else math.nan,
        "robustness_min": float(np.min(rob)) if rob else math.nan,
        "margin_reduced": sum(not r.get("margin_met", True) for r in planned),
        "p50_s": float(np.percentile([r["wall"] for r in records], 50)),
        "p95_s": float(np.percentile([r["wall"] for r in records], 95)),
    }


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--world", default="drone")
    ap.add_argument("--ap-choices", type=int, default=1)
    ap.add_argument("--starts", type=int, default=2)
    ap.add_argument("--dataset", type=int, default=20)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--sigma", type=float, default=0.05, help="standard deviation of the offset per axis [m]")
    ap.add_argument("--trials", type=int, default=200)
    ap.add_argument("--robustness", type=float, nargs="+", default=[0.0, PlannerConfig().robustness])
    ap.add_argument("--out", default="benchmarks/results/planner")
    args = ap.parse_args(argv)
    world = load_world(args.world)
    tasks = make_tasks(world, args.ap_choices, args.starts, args.dataset, args.seed)
    offsets = np.random.default_rng(args.seed).normal(0.0, args.sigma, size=(args.trials, 3))
    load_before = os.getloadavg()
    runs = {}
    for rho in args.robustness:
        planner = Planner(PlannerConfig(world=args.world, robustness=rho), world)
        records = []
        for i, t in enumerate(tasks):
            records.append(trial(t, planner, world, offsets))
            print(f"rho={rho:g} {i + 1}/{len(tasks)} {t['family']}: {records[-1]['status']} "
                  f"dense {records[-1].get('dense_hold', float('nan')):.2f}", flush=True)
        runs[f"{rho:g}"] = {"summary": summary(records), "records": records}
    load_after = os.getloadavg()
    meta = {"world": args.world, "sigma": args.sigma, "trials": args.trials, "seed": args.seed,
            "tasks": len(tasks), "size": f"{args.ap_choices} AP choices x {args.starts} starts per family, "
            f"{args.dataset} dataset formulas", "loadavg_before": load_before, "loadavg_after": load_after,
            "cores": os.cpu_count()}
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    (out / "offset_trials.json").write_text(json.dumps({"meta": meta, "runs": runs}, indent=1))
    lines = [f"**Steady-offset trials**, world `{args.world}`, {meta['size']} ({len(tasks)} tasks), "
             f"{args.trials} offsets N(0, σ²) per axis, σ = {100 * args.sigma:g} cm; load average "
             f"{load_before[0]:.1f} / {load_before[1]:.1f} / {load_before[2]:.1f} before, "
             f"{load_after[0]:.1f} / {load_after[1]:.1f} / {load_after[2]:.1f} after (1 / 5 / 15 min), "
             f"{meta['cores']} cores\n",
             "| robustness setting | planned | trials holding, knots | trials holding, dense path | plans holding "
             "in all trials / ≥ 99% | median reported robustness (min) | plans with a reduced margin | "
             "p50 / p95 s |", "|---|---|---|---|---|---|---|---|"]
    for rho, run in runs.items():
        s = run["summary"]
        lines.append(f"| {rho} m | {s['planned']}/{s['tasks']} | {100 * s['knots_hold']:.1f}% | "
                     f"{100 * s['dense_hold']:.1f}% | {s['plans_all_hold']} / {s['plans_99_hold']} | "
                     f"{s['robustness_median']:.3f} m ({s['robustness_min']:.3f}) | {s['margin_reduced']} | "
                     f"{s['p50_s']:.2f} / {s['p95_s']:.2f} |")
    lines.append("\nA trial holds when the shifted plan satisfies the formula (verifier's trace evaluator, "
                 "closed regions); 'dense path': the continuous path re-sampled 10 times per step. "
                 "Reported robustness: the plan's STL space robustness (`PlanResult.robustness`).\n")
    worst = [(rho, r) for rho, run in runs.items() for r in run["records"] if r.get("dense_hold", 1.0) < 0.99]
    if worst:
        lines.append("Plans holding in under 99% of trials:\n")
        for rho, r in worst:
            lines.append(f"- ρ = {rho} m, {r['family']}: `{r['formula']}` from {r['start']}: "
                         f"{100 * r['dense_hold']:.0f}%, robustness {r['robustness']:.3f} m"
                         + ("; margin reduced" if not r.get("margin_met", True) else ""))
    text = "\n".join(lines) + "\n"
    (out / "offset_trials.md").write_text(text)
    print(text)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
