"""Why the walls world times out: are the timed-out tasks feasible at T = 40, dt = 0.5 at all?

A diagnosis, not a benchmark of the defaults.  For a few tasks that timed out in
``benchmarks/planner_tasks.py --world drone_walls`` (10 s limit), this runs

* the default planner with a longer limit (``--long``, default 40 s): do the default
  coarse-to-fine shares find a plan when they get more time?
* the full MILP (``coarse_factor = 0``) up to ``--full`` seconds (default 300), stopping at
  its first verified plan (``max_improving_solutions = 1``): a plan proves the task feasible;
  a timeout proves nothing.

and writes ``benchmarks/results/planner_walls/timeouts.{json,md}``::

    nice python benchmarks/walls_timeouts.py
"""

from __future__ import annotations

import argparse
import json
import os
import time
from pathlib import Path

from nl2ltl_ros.planning import Planner, PlannerConfig, load_world

HALL = [6.0, 4.0, 1.0]  # the world's start, first-floor hall
TASKS = [  # (family, formula, start), from benchmarks/results/planner_tasks/drone_walls/records.jsonl
    ("ordered 2", "F ( orange_room & F landmark_2 )", HALL),
    ("response", "G ( purple_room -> F green_room ) & F purple_room", HALL),
    ("dataset (random start)", "F ( red_room & F ( purple_room ) )", [8.973, 6.083, 7.475]),
    ("until chain", "! landmark_2 U purple_room & ! blue_room U landmark_2 & F blue_room", HALL),
    ("patrol 2", "G F landmark_1 & G F landmark_3", HALL),
]


def run(world, formula: str, start, **kw) -> dict:
    cfg = PlannerConfig(world=world.name, **kw)
    t = time.perf_counter()
    r = Planner(cfg, world).plan(formula, start=start)
    return {"status": r.status.value, "verified": r.verified, "wall_s": round(time.perf_counter() - t, 2),
            "objective": r.to_dict()["objective"], "reason": r.reason, "load": round(os.getloadavg()[0], 2)}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--long", type=float, default=40.0, help="time limit of the default planner [s]")
    ap.add_argument("--full", type=float, default=300.0, help="time limit of the full MILP [s]")
    ap.add_argument("--out", default="benchmarks/results/planner_walls")
    args = ap.parse_args(argv)
    world = load_world("drone_walls")
    rows = []
    for family, formula, start in TASKS:
        row = {"family": family, "formula": formula, "start": start,
               "default_long": run(world, formula, start, time_limit=args.long),
               "full_milp": run(world, formula, start, time_limit=args.full, coarse_factor=0,
                                max_improving_solutions=1)}
        rows.append(row)
        print(json.dumps(row), flush=True)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    (out / "timeouts.json").write_text(json.dumps({"args": vars(args), "rows": rows}, indent=1))
    fmt = lambda r: f"{r['status']}{' (verified)' if r['verified'] else ''}, {r['wall_s']:.0f} s, load {r['load']}"  # noqa: E731
    lines = [f"**Walls-world timeouts at T = 40, dt = 0.5** (each timed out at the default 10 s limit): "
             f"default planner at {args.long:g} s, full MILP to its first plan within {args.full:g} s",
             "", "| family | formula | start | default planner, longer limit | full MILP, first plan |",
             "|---|---|---|---|---|"]
    for x in rows:
        lines.append(f"| {x['family']} | `{x['formula']}` | {x['start']} | {fmt(x['default_long'])} | "
                     f"{fmt(x['full_milp'])} |")
    lines.append("\nA verified plan proves the task feasible; a timeout proves nothing.")
    text = "\n".join(lines) + "\n"
    (out / "timeouts.md").write_text(text)
    print(text)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
