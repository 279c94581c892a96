"""``nl2ltl-ros send "TEXT"``: publish one command, wait for its formula and plan, print them."""

from __future__ import annotations

import argparse
import json
import sys

HELP = "publish one command on `command`, wait for the formula (`ltl`) and the plan, print them"


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("text", help="the English command")
    p.add_argument("--id", default=None, help="request id (default: generated)")
    p.add_argument("--timeout", type=float, default=60.0, help="seconds to wait for the answers (default 60)")
    p.add_argument("--no-plan", action="store_true", help="wait for the formula only")
    p.add_argument("--json", action="store_true", help="print the raw JSON payloads")


def run(args: argparse.Namespace) -> int:
    import threading

    import rclpy
    from rclpy.executors import SingleThreadedExecutor

    from ..ros.bringup import loopback_env
    from ..ros.client import CommandClient
    from ..ros.convert import path_positions

    if not args.text.strip():
        print("error: empty command", file=sys.stderr)
        return 2
    loopback_env()
    ctx = rclpy.Context()
    rclpy.init(context=ctx)
    client = CommandClient(node_name="nl2ltl_send", context=ctx)
    ex = SingleThreadedExecutor(context=ctx)
    ex.add_node(client)

    def spin() -> None:
        try:
            ex.spin()
        except Exception:  # noqa: BLE001 - ends with the context
            pass

    spinner = threading.Thread(target=spin, daemon=True)
    spinner.start()
    try:
        if not client.wait_for_nodes(timeout=args.timeout, planner=not args.no_plan):
            print("error: no translator_node (and planner_node) found; start them with `nl2ltl-ros bringup`",
                  file=sys.stderr)
            return 1
        ident = client.send(args.text, args.id)
        a = client.wait(ident, args.timeout, plan=not args.no_plan, resend_every=5.0)
    finally:
        ex.shutdown(timeout_sec=2.0)
        spinner.join(timeout=2.0)
        client.destroy_node()
        rclpy.shutdown(context=ctx)
    if a.translation is None:
        print(f"error: no answer for {ident} within {args.timeout:g} s", file=sys.stderr)
        return 1
    t = a.translation
    if args.json:
        print(json.dumps(t))
        if a.status:
            print(json.dumps(a.status))
    else:
        conf = "-" if t["confidence"] is None else f"{t['confidence']:.2f}"
        print(f"id          {ident}\ntranslation {t['status']}  ltl: {t['ltl'] or '-'}  confidence: {conf}")
        if t["error"]:
            print(f"            {t['error']}")
        if a.status:
            s = a.status
            print(f"plan        {s['status']}: {s['reason']}\n            solve {s['solve_time']:.2f} s, "
                  f"T={s['horizon']}, loop {s['loop_index']}, verified {s['verified']}")
            if a.path is not None and a.path.poses:
                p = path_positions(a.path)
                print(f"path        {len(p)} poses, start {p[0].round(2).tolist()} -> end {p[-1].round(2).tolist()}")
    if t["status"] == "error":
        return 2
    if args.no_plan:
        return 0 if t["status"] == "ok" else 1
    if t["status"] != "ok":
        return 1
    if a.status is None:
        print(f"error: no plan for {ident} within {args.timeout:g} s", file=sys.stderr)
        return 1
    return 0 if a.status["status"] in ("optimal", "feasible") else 1
