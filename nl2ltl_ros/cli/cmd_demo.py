"""``nl2ltl-ros demo``: train the embedded drone model once, then fly a three-command mission
(each leg planned from the simulated drone's odometry and monitored), streaming to rerun."""

from __future__ import annotations

import argparse
from pathlib import Path

HELP = ("the main demo: train the embedded drone model on first run (cached), start the nodes with a "
        "simulated drone, fly a three-command mission (each leg planned from where the drone is, monitored), "
        "print a table and stream it to rerun")


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("--model-dir", type=Path, default=None,
                   help="use this trained model instead of the cached embedded one")
    p.add_argument("--max-minutes", type=float, default=None,
                   help="training time cap on first run (default none: train to the step budget; a quick try: 2)")
    p.add_argument("--max-steps", type=int, default=None, help="training steps cap on first run")
    p.add_argument("--retrain", action="store_true", help="train again even if a cached model exists")
    p.add_argument("--rrd", type=Path, default=Path("nl2ltl_demo.rrd"),
                   help="rerun recording to write (default ./nl2ltl_demo.rrd)")
    p.add_argument("--no-rrd", action="store_true", help="write no recording")
    p.add_argument("--spawn", action="store_true", help="stream live to a rerun viewer (spawned) instead of the file")
    p.add_argument("--rerun", default=None, metavar="SETTING",
                   help="live rerun stream: off, spawn, connect:URL or save:FILE (default: save:--rrd)")
    p.add_argument("--time-limit", type=float, default=None, help="MILP seconds per command (default: planner.yaml)")
    p.add_argument("commands", nargs="*", help="commands to send instead of the built-in ones")


def run(args: argparse.Namespace) -> int:
    from ..demo.model import DEFAULT_MAX_MINUTES, ensure_model
    from ..demo.run import COMMANDS, run_demo

    from ..flight.config import rerun_problem

    if args.max_minutes is not None and args.max_minutes <= 0:
        print("error: --max-minutes must be > 0")
        return 2
    if args.rerun is not None and rerun_problem(args.rerun):
        print(f"error: {rerun_problem(args.rerun)}")
        return 2
    minutes = args.max_minutes or DEFAULT_MAX_MINUTES
    if args.retrain and args.model_dir is None:
        ensure_model("drone", max_minutes=minutes, max_steps=args.max_steps, force=True)
    code, _rows = run_demo(model_dir=args.model_dir, commands=tuple(args.commands) or COMMANDS,
                           rrd=None if args.no_rrd else args.rrd, spawn=args.spawn, rerun=args.rerun,
                           max_minutes=minutes,
                           max_steps=args.max_steps, time_limit=args.time_limit)
    return code
