"""``nl2ltl-ros plan``: plan a quadrotor trajectory for an LTL formula."""

from __future__ import annotations

import argparse
import json
import sys

HELP = "plan a dynamically feasible quadrotor trajectory for an LTL formula (MILP)"


def add_arguments(p: argparse.ArgumentParser) -> None:
    # The flags are PlannerConfig's fields (help and range from their metadata).  Importing it
    # loads nl2ltl_ros.planning's __init__, which needs numpy but not casadi (loaded on first plan).
    from ..config_meta import add_arguments as add_config_arguments
    from ..planning.config import PlannerConfig

    p.add_argument("--formula", required=True, help='infix LTL, e.g. "F ( blue_room & F ( green_room ) )"')
    p.add_argument("--config", default=None, help="planner params YAML (default: config/planner.yaml); "
                                                  "the flags below override it")
    p.add_argument("--json", action="store_true", help="print the full result as JSON")
    p.add_argument("--rrd", default=None, metavar="FILE", help="also write a rerun recording")
    g = p.add_argument_group("planner settings (PlannerConfig; default: the --config file's value)")
    add_config_arguments(g, PlannerConfig)


def _config(args):
    from ..config_meta import args_changes
    from ..planning.config import PlannerConfig
    from ..resources import config_dir

    changes = args_changes(args, PlannerConfig)  # range problems first, in the metadata's words
    path = args.config
    if path is None:
        default = config_dir() / "planner.yaml"
        cfg = PlannerConfig.from_yaml(default) if default.exists() else PlannerConfig()
    else:
        cfg = PlannerConfig.from_yaml(path)
    return cfg.replace(**changes) if changes else cfg


def run(args) -> int:
    from ..planning import Planner

    try:
        cfg = _config(args)  # --start lands in cfg.start: 3 (position) or 12 (state) numbers
        planner = Planner(cfg)
    except (ValueError, FileNotFoundError) as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    result = planner.plan(args.formula)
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
