"""Why the walls world times out: are the timed-out tasks feasible at T = 40, dt = 0.5 at all?

A diagnosis, not a benchmark of the defaults.  For a few tasks that timed out in
``benchmarks/planner_tasks.py --world drone_walls`` (10 s limit), this runs

* the full MILP (``coarse_factor = 0``) up to ``--full`` seconds (default 300), stopping at
  its first verified plan (``max_improving_solutions = 1``): a plan proves the task feasible;
  a timeout proves nothing;
* the default planner with a longer limit (``--long``, default 40 s): do the default
  coarse-to-fine shares find a plan when they get more time?
* at the default 10 s limit: a longer horizon (T = 60, or dt = 0.75), and
  ``coarse_factor = 2`` with half of a 30 s limit for its coarse plan;
* the full MILP with dt = 0.75 (a 30 s horizon) up to 150 s,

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


def variants(args) -> list:
    first = dict(coarse_factor=0, max_improving_solutions=1)
    return [("full_milp", dict(time_limit=args.full, **first)),
            ("default_long", dict(time_limit=args.long)),
            ("horizon_60", dict(horizon=60)),
            ("dt_0.75", dict(dt=0.75)),
            ("coarse_2_long_share", dict(coarse_factor=2, time_limit=30.0, coarse_time_share=0.5)),
            ("full_milp_dt_0.75", dict(time_limit=150.0, dt=0.75, **first))]


HEADS = {"full_milp": "full MILP, first plan, {full:g} s", "default_long": "default, {long:g} s",
         "horizon_60": "default, T = 60, 10 s", "dt_0.75": "default, dt = 0.75, 10 s",
         "coarse_2_long_share": "coarse_factor 2, share 0.5 of 30 s",
         "full_milp_dt_0.75": "full MILP, dt = 0.75, first plan, 150 s"}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--long", type=float, default=40.0, help="time limit of the default planner [s]")
    ap.add_argument("--full", type=float, default=300.0, help="time limit of the full MILP [s]")
    ap.add_argument("--out", default="benchmarks/results/planner_walls")
    args = ap.parse_args(argv)
    world = load_world("drone_walls")
    rows = []
    for family, formula, start in TASKS:
        row = {"family": family, "formula": formula, "start": start}
        for key, kw in variants(args):
            row[key] = run(world, formula, start, **kw)
        rows.append(row)
        print(json.dumps(row), flush=True)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    (out / "timeouts.json").write_text(json.dumps({"args": vars(args), "rows": rows}, indent=1))
    fmt = lambda r: (f"{r['status']}{' (verified)' if r['verified'] else ''}, {r['wall_s']:.0f} s"  # noqa: E731
                     + (f", effort {r['objective']:.1f}" if r["objective"] is not None else "") + f", load {r['load']}")
    keys = [k for k, _ in variants(args)]
    lines = ["**Walls-world timeouts** (each timed out at the default T = 40, dt = 0.5, 10 s limit in "
             "`benchmarks/planner_tasks.py --world drone_walls`)", "",
             "| family | formula | start | " + " | ".join(HEADS[k].format(**vars(args)) for k in keys) + " |",
             "|---|---|---|" + "---|" * len(keys)]
    for x in rows:
        lines.append(f"| {x['family']} | `{x['formula']}` | {x['start']} | "
                     + " | ".join(fmt(x[k]) for k in keys) + " |")
    lines.append("\nA verified plan proves the task feasible; a timeout proves nothing.")
    text = "\n".join(lines) + "\n"
    (out / "timeouts.md").write_text(text)
    print(text)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
