"""``nl2ltl-ros send "TEXT"``: publish one command, wait for its formula and plan, print them."""

from __future__ import annotations

import argparse
import json
import re
import sys

HELP = "publish one command on `command`, wait for the formula (`ltl`) and the plan, print them"
_SURROGATE = re.compile("[\ud800-\udfff]")


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("text", help="the English command")
    p.add_argument("--id", default=None, help="request id (default: a fresh uuid)")
    p.add_argument("--start", type=_numbers, default=None, metavar="X,Y,Z",
                   help="plan from here: x,y,z (at rest) or the 12 state numbers, comma-separated "
                        "(default: odometry, else the configured start)")
    p.add_argument("--timeout", type=float, default=60.0, help="seconds to wait for the answers (default 60)")
    p.add_argument("--no-plan", action="store_true", help="wait for the formula only")
    p.add_argument("--json", action="store_true", help="print the raw JSON payloads")
    p.add_argument("--namespace", default=None, metavar="NS", help="the nodes' namespace (bringup --namespace)")
    p.add_argument("--ros-args", dest="ros_args", nargs=argparse.REMAINDER, default=[],
                   help="everything after it goes to the client node as ROS arguments")


def _numbers(text: str) -> list[float]:
    """``6,4,1`` -> [6.0, 4.0, 1.0] (the planner checks the length and the map bounds)."""
    try:
        return [float(v) for v in text.split(",")]
    except ValueError:
        raise argparse.ArgumentTypeError(f"not comma-separated numbers: {text!r}") from None


def _bad_text(name: str, text: str) -> str | None:
    """Arguments that are not valid UTF-8 reach Python as lone surrogates (surrogateescape)."""
    m = _SURROGATE.search(text)
    if m:
        byte = ord(m.group()) - 0xDC00 if 0xDC80 <= ord(m.group()) <= 0xDCFF else None
        what = f"byte 0x{byte:02x}" if byte is not None else "a lone surrogate"
        return f"{name} is not valid UTF-8 ({what} at position {m.start()}); use a UTF-8 terminal or encoding"
    return None


def _print(ident: str, a, as_json: bool) -> None:
    t = a.translation
    if as_json:
        print(json.dumps(t))
        if a.status:
            print(json.dumps(a.status))
        return
    from ..ros.messages import safe_log

    conf = "-" if t["confidence"] is None else f"{t['confidence']:.2f}"
    print(f"id          {safe_log(ident)}\ntranslation {t['status']}  ltl: {safe_log(t['ltl'] or '-')}  "
          f"confidence: {conf}")
    if t["error"]:
        print(f"            {safe_log(t['error'])}")
    if a.status:
        s = a.status
        print(f"plan        {s['status']}: {safe_log(s['reason'])}\n            solve {s['solve_time']:.2f} s, "
              f"T={s['horizon']}, loop {s['loop_index']}, verified {s['verified']}")
        if a.path is not None and a.path.poses:
            p = [(q.pose.position.x, q.pose.position.y, q.pose.position.z) for q in a.path.poses]
            first, last = ([round(v, 2) for v in p[0]], [round(v, 2) for v in p[-1]])
            print(f"path        {len(p)} poses, start {first} -> end {last}")


def run(args: argparse.Namespace) -> int:
    if not args.text.strip():
        print("error: empty command", file=sys.stderr)
        return 2
    for name, value in (("the command", args.text), ("--id", args.id or "")):
        bad = _bad_text(name, value)
        if bad:
            print(f"error: {bad}", file=sys.stderr)
            return 2
    from ..ros.commands import send

    a, err = send(args.text, ident=args.id, timeout=args.timeout, plan=not args.no_plan,
                  namespace=args.namespace, ros_args=args.ros_args, start=args.start)
    if err:
        print(f"error: {err}", file=sys.stderr)
        return 1
    ident = a.id
    if a.translation is None:
        print(f"error: no answer for {ident} within {args.timeout:g} s", file=sys.stderr)
        return 1
    _print(ident, a, args.json)
    t = a.translation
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
