"""What flying costs the request path: command → plan_status with and without sim_node + monitor_node.

The translator and the planner are instant stand-ins (as in ``ros_overhead.py``), so what is
timed is the nodes: with the flight nodes running, the planner also receives ``odom`` at the
sim's rate in its io group and picks each plan's start from it (``flight.start.choose_start``),
and the plan_status carries the start.  Blocks of requests alternate between the two setups
(same process, same load) to keep the comparison fair on a shared machine.

    python benchmarks/flight_overhead.py --requests 100 --blocks 4

Results: benchmarks/results/flight/flight_overhead.{json,md} (or --out).
"""

from __future__ import annotations

import argparse
import json
import os
import random
import statistics
import sys
import time
from pathlib import Path

REPO = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(REPO / "benchmarks"))
os.environ.setdefault("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
os.environ.setdefault("ROS_DOMAIN_ID", str(random.SystemRandom().randint(101, 200)))

from ros_overhead import InstantPlanner, InstantTranslator, pct  # noqa: E402


def block(s, n: int, tag: str) -> tuple[list[float], list[float], list[str]]:
    wall, node, sources = [], [], []
    for k in range(n):
        t0 = time.perf_counter()
        a = s.client.wait(s.client.send("go to the blue room", f"{tag}-{k}-{random.random()}"), 10.0)
        if a.status is not None:
            wall.append((time.perf_counter() - t0) * 1e3)
            node.append(a.status["latency_ms"])
            sources.append(a.status.get("start_source", "?"))
    return wall, node, sources


def choose_start_cost(reps: int = 20000) -> float:
    """µs per choose_start + to_payload with a fresh odometry sample."""
    import numpy as np

    from nl2ltl_ros.flight.start import OdomSample, choose_start
    from nl2ltl_ros.planning import load_world

    world = load_world("drone")
    odom = OdomSample(np.r_[6.0, 4.0, 1.0, np.zeros(9)], 100.0, 100.0)
    t0 = time.perf_counter()
    for _ in range(reps):
        choose_start(odom=odom, now=100.1, timeout=1.0, world=world).to_payload()
    return (time.perf_counter() - t0) / reps * 1e6


def summary(xs: list[float]) -> dict:
    return {"n": len(xs), "p50": round(pct(xs, 50), 2), "p95": round(pct(xs, 95), 2),
            "mean": round(statistics.mean(xs), 2)}


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--requests", type=int, default=100, help="per block")
    ap.add_argument("--blocks", type=int, default=4, help="per setup, alternating")
    ap.add_argument("--out", type=Path, default=REPO / "benchmarks" / "results" / "flight")
    args = ap.parse_args()
    from nl2ltl_ros.ros.bringup import Session
    from nl2ltl_ros.ros.monitor_node import add_flight_nodes

    res = {"without": ([], [], []), "with sim + monitor": ([], [], [])}
    load = []
    with Session(translator=InstantTranslator(), planner=InstantPlanner(), translator_params="",
                 planner_params="") as plain:
        with Session(translator=InstantTranslator(), planner=InstantPlanner(), translator_params="",
                     planner_params="", namespace="/flying") as flying:
            watcher = add_flight_nodes(flying, namespace="/flying")
            assert plain.client.wait_for_nodes(20.0) and flying.client.wait_for_nodes(20.0)
            assert watcher.wait_odom(20.0, count=10)
            block(plain, 20, "warm"), block(flying, 20, "warm")
            for b in range(args.blocks):
                for name, s in (("without", plain), ("with sim + monitor", flying)):
                    for acc, got in zip(res[name], block(s, args.requests, f"{name[:4]}{b}")):
                        acc.extend(got)
                load.append(os.getloadavg()[0])
    out = {"requests_per_setup": args.requests * args.blocks, "load_avg_1min": [round(x, 2) for x in load],
           "choose_start_us": round(choose_start_cost(), 2), "setups": {}}
    for name, (wall, node, sources) in res.items():
        out["setups"][name] = {"command_to_status_ms": summary(wall), "planner_node_ms": summary(node),
                               "start_sources": {k: sources.count(k) for k in sorted(set(sources))}}
    print(json.dumps(out, indent=1))
    args.out.mkdir(parents=True, exist_ok=True)
    (args.out / "flight_overhead.json").write_text(json.dumps(out, indent=1) + "\n")
    rows = ["| setup | command → plan_status p50 / p95 ms | planner node p50 / p95 ms | starts |", "|---|---|---|---|"]
    for name, r in out["setups"].items():
        w, n = r["command_to_status_ms"], r["planner_node_ms"]
        rows.append(f"| {name} | {w['p50']} / {w['p95']} | {n['p50']} / {n['p95']} | {r['start_sources']} |")
    md = "\n".join(rows) + ("\n\nBoth setups run in one process, so the sim and the monitor load the CPU in "
                            "both; the difference is what the planner side costs (odom callbacks in its io group, "
                            "the start choice, the longer plan_status)."
                            f"\nchoose_start + to_payload: {out['choose_start_us']} µs per plan; "
                            f"load average (1 min) per block: {out['load_avg_1min']}\n")
    (args.out / "flight_overhead.md").write_text(md)
    print(md)
    return 0


if __name__ == "__main__":
    sys.exit(main())
