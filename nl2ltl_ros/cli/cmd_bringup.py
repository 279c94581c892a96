"""``nl2ltl-ros bringup``: run translator_node and planner_node (one process, or two)."""

from __future__ import annotations

import argparse
import sys

HELP = "run translator_node and planner_node until Ctrl-C (one process, or two with --processes)"


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("--processes", action="store_true",
                   help="start the two console scripts as child processes instead of one process")
    p.add_argument("--translator-params", default=None, metavar="YAML",
                   help="params file of translator_node (default: config/translator.yaml)")
    p.add_argument("--planner-params", default=None, metavar="YAML",
                   help="params file of planner_node (default: config/planner.yaml)")
    p.add_argument("--model-dir", default=None, help="translation model folder (overrides the params file)")


def run(args: argparse.Namespace) -> int:
    from ..ros.bringup import loopback_env

    loopback_env()
    if args.processes:
        return _processes(args)
    from rclpy.parameter import Parameter

    from ..ros.bringup import Session
    from ..ros.params import ConfigError

    over = [Parameter("model_dir", value=args.model_dir)] if args.model_dir else []
    try:
        session = Session(translator_params=args.translator_params, planner_params=args.planner_params,
                          translator_overrides=over, client=False)
    except ConfigError as e:
        print(f"error: invalid parameters: {e}", file=sys.stderr)
        return 2
    except Exception as e:  # noqa: BLE001 - ModelLoadError, a missing world, ...
        print(f"error: cannot start the nodes: {e}", file=sys.stderr)
        return 1
    print("translator_node and planner_node running (topics command -> ltl -> plan, plan_status, regions); "
          "Ctrl-C stops", flush=True)
    try:
        session.spin_forever()
    finally:
        session.close()
    return 0


def _processes(args: argparse.Namespace) -> int:
    import signal
    import threading

    from ..ros.bringup import spawn_nodes

    stop = threading.Event()
    old = {sig: signal.signal(sig, lambda *_: stop.set()) for sig in (signal.SIGINT, signal.SIGTERM)}
    extra = ["-p", f"model_dir:={args.model_dir}"] if args.model_dir else []
    procs = spawn_nodes(args.translator_params, args.planner_params, translator_extra=extra)
    print(f"started translator_node (pid {procs[0].pid}) and planner_node (pid {procs[1].pid}); Ctrl-C stops",
          flush=True)
    try:
        while not stop.wait(0.5) and all(p.poll() is None for p in procs):
            pass
    finally:
        for p in procs:  # forward the stop as SIGINT: the nodes shut down cleanly
            if p.poll() is None:
                p.send_signal(signal.SIGINT)
        for p in procs:
            try:
                p.wait(timeout=15)
            except Exception:  # noqa: BLE001
                p.kill()
                p.wait()
        for sig, h in old.items():
            signal.signal(sig, h)
    failed = [p for p in procs if p.returncode not in (0, -signal.SIGINT, -signal.SIGTERM)]
    for p in failed:
        print(f"error: {p.args[0]} exited with {p.returncode}", file=sys.stderr)
    return 1 if failed or not stop.is_set() else 0
