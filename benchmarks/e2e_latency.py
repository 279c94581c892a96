"""End-to-end latency: English command published on `command` → nav_msgs/Path received on `plan`.

Runs the real translator (a trained model: --model-dir, default the demo's cached embedded
model) and the real planner (config/planner.yaml, overridable) as ROS 2 nodes — in this
process (default) or as the two node executables (--processes) — and a client that sends
one command at a time and timestamps the answers.  Reports p50/p95/mean of:

  translate  command → `ltl` message (model inference + DDS)
  e2e        command → Path (+ plan_status) received
  solve      the planner's MILP solve time (from plan_status)
  overhead   e2e − translator latency − planner node latency (DDS, JSON, queues)

    python benchmarks/e2e_latency.py --repeats 3
    python benchmarks/e2e_latency.py --processes --horizon 20

Results: benchmarks/results/e2e/e2e_latency.{json,md} (or --out).
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import random
import statistics
import sys
import time
from pathlib import Path

REPO = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(REPO))
os.environ.setdefault("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
os.environ.setdefault("ROS_DOMAIN_ID", str(random.SystemRandom().randint(101, 200)))
os.environ.setdefault("HF_HUB_OFFLINE", "1")

COMMANDS = (
    "swing by landmark 1 before ending up in the red room",
    "go to the blue room",
    "reach the red room while always staying on the first floor",
    "stay out of the green room until you reach landmark 3",
    "head to the third landmark but not through the purple room",
    "fly to the yellow room",
    "visit landmark 2",
    "go to the orange room and then to landmark 3",
)


def pct(xs, q):
    xs = sorted(xs)
    if not xs:
        return float("nan")
    k = (len(xs) - 1) * q / 100
    lo, hi = int(k), min(int(k) + 1, len(xs) - 1)
    return xs[lo] + (xs[hi] - xs[lo]) * (k - lo)


def stats(xs):
    return {"n": len(xs), "p50": pct(xs, 50), "p95": pct(xs, 95), "mean": statistics.fmean(xs) if xs else float("nan"),
            "max": max(xs) if xs else float("nan")}


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--model-dir", type=Path, default=None, help="trained model (default: the demo's cached one)")
    ap.add_argument("--repeats", type=int, default=2, help="times each command is sent")
    ap.add_argument("--horizon", type=int, default=None)
    ap.add_argument("--time-limit", type=float, default=None)
    ap.add_argument("--confidence-threshold", type=float, default=None,
                    help="translator threshold (default: config/translator.yaml); 0 plans every answer")
    ap.add_argument("--processes", action="store_true", help="run the node executables as two processes")
    ap.add_argument("--timeout", type=float, default=120.0, help="per command")
    ap.add_argument("--out", type=Path, default=REPO / "benchmarks" / "results" / "e2e" / "e2e_latency")
    args = ap.parse_args()

    from tqdm import tqdm

    from nl2ltl_ros.demo.model import default_model_dir, is_ready
    from nl2ltl_ros.resources import config_dir

    model_dir = args.model_dir or default_model_dir("drone")
    if not is_ready(model_dir) and not (Path(model_dir) / "config.json").exists():
        print(f"no trained model at {model_dir}; run `nl2ltl-ros demo` first or pass --model-dir", file=sys.stderr)
        return 2
    pover = {k: v for k, v in (("horizon", args.horizon), ("time_limit", args.time_limit)) if v is not None}
    import yaml

    from nl2ltl_ros.config_meta import load_params_file

    pdata = {"planner_node": {"ros__parameters": load_params_file(config_dir() / "planner.yaml", "planner_node")}}
    pdata["planner_node"]["ros__parameters"].update(pover)
    import tempfile

    args.out.parent.mkdir(parents=True, exist_ok=True)
    scratch = Path(tempfile.mkdtemp(prefix="e2e_"))
    pfile = scratch / "planner.yaml"
    pfile.write_text(yaml.safe_dump(pdata))

    from rclpy.parameter import Parameter

    from nl2ltl_ros.ros.bringup import Session, spawn_nodes

    tover = [Parameter("model_dir", value=str(model_dir))]
    textra = ["-p", f"model_dir:={model_dir}"]
    if args.confidence_threshold is not None:
        tover.append(Parameter("confidence_threshold", value=float(args.confidence_threshold)))
        textra += ["-p", f"confidence_threshold:={float(args.confidence_threshold)}"]
    procs, t_start = [], time.perf_counter()
    if args.processes:
        procs = spawn_nodes(None, str(pfile), translator_extra=textra,
                            stdout=open(scratch / "nodes.log", "w"), stderr=-2)
        session = Session(nodes=())
    else:
        session = Session(planner_params=str(pfile), translator_overrides=tover)
    rows = []
    try:
        session.start()
        if not session.client.wait_for_nodes(120.0):
            print("nodes did not come up", file=sys.stderr)
            return 1
        startup = time.perf_counter() - t_start
        c = session.client
        warm = c.send("go to the blue room")  # first inference / first MILP build are slower
        c.wait(warm, args.timeout)
        jobs = [cmd for _ in range(args.repeats) for cmd in COMMANDS]
        for cmd in tqdm(jobs, desc="commands", unit="cmd"):
            i = c.send(cmd)
            a = c.wait(i, args.timeout, resend_every=10.0)
            t, st = a.translation or {}, a.status or {}
            rows.append({
                "command": cmd, "translation": t.get("status"), "ltl": t.get("ltl"), "confidence": t.get("confidence"),
                "plan": st.get("status"), "path": a.path is not None,
                "translate_ms": (a.translated_at - a.sent_at) * 1e3 if a.translated_at else None,
                "e2e_ms": (a.planned_at - a.sent_at) * 1e3 if a.planned_at else None,
                "translator_ms": t.get("latency_ms"), "planner_ms": st.get("latency_ms"),
                "solve_ms": st.get("solve_time", 0.0) * 1e3 if st else None,
            })
    finally:
        session.close()
        for p in procs:
            p.terminate()
            p.wait(20)

    planned = [r for r in rows if r["path"] and r["e2e_ms"] is not None]
    summary = {
        "translate_ms": stats([r["translate_ms"] for r in rows if r["translate_ms"] is not None]),
        "e2e_ms": stats([r["e2e_ms"] for r in planned]),
        "solve_ms": stats([r["solve_ms"] for r in planned]),
        "overhead_ms": stats([r["e2e_ms"] - r["translator_ms"] - r["planner_ms"] for r in planned]),
    }
    result = {
        "mode": "processes" if args.processes else "in-process", "model_dir": str(model_dir),
        "confidence_threshold": args.confidence_threshold,
        "planner": pdata["planner_node"]["ros__parameters"], "commands": len(rows), "with_path": len(planned),
        "answered": sum(r["translation"] is not None for r in rows), "startup_s": round(startup, 2),
        "summary": summary, "rows": rows, "machine": {"cpus": os.cpu_count(), "load_avg": os.getloadavg(),
                                                     "python": platform.python_version()},
        "date": time.strftime("%Y-%m-%dT%H:%M:%S"),
    }
    suffix = "_processes" if args.processes else ""
    jpath = args.out.with_name(args.out.name + suffix + ".json")
    jpath.write_text(json.dumps(result, indent=2))
    lines = [f"# End-to-end latency ({result['mode']}), {result['date']}", "",
             f"{len(rows)} commands, {len(planned)} with a Path; startup {startup:.1f} s; "
             f"load avg {os.getloadavg()[0]:.1f} on {os.cpu_count()} CPUs; planner T={result['planner']['horizon']}, "
             f"limit {result['planner']['time_limit']} s", "",
             "| measure | n | p50 ms | p95 ms | mean ms | max ms |", "|---|---|---|---|---|---|"]
    for k, s in summary.items():
        lines.append(f"| {k} | {s['n']} | {s['p50']:.1f} | {s['p95']:.1f} | {s['mean']:.1f} | {s['max']:.1f} |")
    lines += ["", "| command | ltl | conf | plan | e2e ms |", "|---|---|---|---|---|"]
    for r in rows:
        conf = "-" if r["confidence"] is None else f"{r['confidence']:.2f}"
        e2e = "-" if r["e2e_ms"] is None else f"{r['e2e_ms']:.0f}"
        lines.append(f"| {r['command']} | `{r['ltl']}` | {conf} | {r['plan']} | {e2e} |")
    jpath.with_suffix(".md").write_text("\n".join(lines) + "\n")
    print("\n".join(lines[:4 + 2 + len(summary) + 1]))
    print(f"results: {jpath} and {jpath.with_suffix('.md')}")
    return 0 if rows and len(rows) == result["answered"] else 1


if __name__ == "__main__":
    sys.exit(main())
