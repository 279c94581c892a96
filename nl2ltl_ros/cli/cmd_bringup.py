"""``nl2ltl-ros bringup``: run translator_node and planner_node (one process, or supervised processes)."""

from __future__ import annotations

import argparse
import sys

HELP = "run translator_node and planner_node until Ctrl-C (one process, or two with --processes)"


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("--processes", action="store_true",
                   help="start the two console scripts as child processes (a child that dies is restarted)")
    p.add_argument("--translator-params", default=None, metavar="YAML",
                   help="params file of translator_node (default: config/translator.yaml)")
    p.add_argument("--planner-params", default=None, metavar="YAML",
                   help="params file of planner_node (default: config/planner.yaml)")
    p.add_argument("--model-dir", default=None, help="translation model folder (overrides the params file)")
    p.add_argument("--sim", action="store_true",
                   help="also run sim_node (a simulated drone that flies each plan, publishes odom; the planner "
                        "then plans from it) and monitor_node (the formula judged on the flight, topic monitor)")
    p.add_argument("--rerun", default="off", metavar="SETTING",
                   help="stream the nodes live to rerun: off (default), spawn, connect:URL or save:FILE")
    p.add_argument("--namespace", default=None, metavar="NS",
                   help="run the nodes and their topics under NS (e.g. /robot1: /robot1/command, ...)")
    p.add_argument("--ros-args", dest="ros_args", nargs=argparse.REMAINDER, default=[],
                   help="everything after it goes to every node as ROS arguments (-p name:=value, -r a:=b)")


def run(args: argparse.Namespace) -> int:
    from ..flight.config import rerun_problem
    from ..ros.commands import bringup

    if rerun_problem(args.rerun):
        print(f"error: {rerun_problem(args.rerun)}", file=sys.stderr)
        return 2
    return bringup(processes=args.processes, translator_params=args.translator_params,
                   planner_params=args.planner_params, model_dir=args.model_dir, namespace=args.namespace,
                   ros_args=args.ros_args, sim=args.sim, rerun=args.rerun)
