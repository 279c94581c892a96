"""``nl2ltl-ros plan``: plan a quadrotor trajectory for an LTL formula."""

from __future__ import annotations

import argparse
import json
import sys

HELP = "plan a dynamically feasible quadrotor trajectory for an LTL formula (MILP)"


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("--world", default=None, help="world name (config/worlds/NAME.yaml) or YAML path")
    p.add_argument("--formula", required=True, help='infix LTL, e.g. "F ( blue_room & F ( green_room ) )"')
    p.add_argument("--config", default=None, help="planner params YAML (default: config/planner.yaml)")
    p.add_argument("--horizon", type=int, default=None, help="number of steps T")
    p.add_argument("--dt", type=float, default=None, help="step length in seconds")
    p.add_argument("--start", default=None, help="start position x,y,z (default: the world's)")
    p.add_argument("--solver", default=None, help="highs (default), cbc or gurobi")
    p.add_argument("--time-limit", type=float, default=None, help="seconds for the whole call")
    p.add_argument("--coarse-factor", type=int, default=None,
                   help="coarse-to-fine: schedule from a T/N-step plan first (default 4; 0: the full MILP only)")
    p.add_argument("--json", action="store_true", help="print the full result as JSON")
    p.add_argument("--rrd", default=None, metavar="FILE", help="also write a rerun recording")


def _config(args):
    from ..planning import PlannerConfig
    from ..resources import config_dir

    path = args.config
    if path is None:
        default = config_dir() / "planner.yaml"
        cfg = PlannerConfig.from_yaml(default) if default.exists() else PlannerConfig()
    else:
        cfg = PlannerConfig.from_yaml(path)
    changes = {k: v for k, v in (("world", args.world), ("horizon", args.horizon), ("dt", args.dt),
                                 ("solver", args.solver), ("time_limit", args.time_limit),
                                 ("coarse_factor", args.coarse_factor)) if v is not None}
    return cfg.replace(**changes) if changes else cfg


def run(args) -> int:
    from ..planning import Planner

    try:
        cfg = _config(args)
        start = [float(v) for v in args.start.split(",")] if args.start else None
        if start is not None and len(start) != 3:
            raise ValueError("--start takes three numbers x,y,z")
        planner = Planner(cfg)
    except (ValueError, FileNotFoundError) as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    result = planner.plan(args.formula, start=start)
    if args.json:
        print(json.dumps(result.to_dict()))
    else:
        print(result.summary())
    code = 0 if result.ok else (2 if result.error_kind is not None and result.error_kind.is_request_error else 1)
    if args.rrd and result.ok:
        try:
            from ..viz.rerun_viz import write_plan_recording
        except ImportError:
            print("error: --rrd needs nl2ltl_ros.viz.rerun_viz (not available in this install)", file=sys.stderr)
            return 1
        try:
            write_plan_recording(args.rrd, planner.world, result, args.formula)
        except Exception as e:  # noqa: BLE001 - a viewer problem must not hide the plan
            print(f"error: could not write {args.rrd}: {e}", file=sys.stderr)
            return 1
        print(f"wrote {args.rrd}", file=sys.stderr)
    return code
