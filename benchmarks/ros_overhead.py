"""Per-request cost of the ROS layer: command → plan_status through both nodes, components stubbed.

The translator and the planner are instant stand-ins, so what is timed is the nodes
themselves: DDS on loopback, CDR decoding, JSON parsing and schema validation, the
replay memory, queues and callback groups.  Commands are sent one at a time.

    python benchmarks/ros_overhead.py --requests 300

Results: benchmarks/results/ros/ros_overhead.{json,md} (or --out).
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
os.environ.setdefault("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
os.environ.setdefault("ROS_DOMAIN_ID", str(random.SystemRandom().randint(101, 200)))


class InstantTranslator:
    name = "instant"

    def __init__(self):
        from nl2ltl_ros.domain import load_domain

        self.domain = load_domain("drone")

    def translate(self, text):
        from types import SimpleNamespace

        return SimpleNamespace(status="ok", ltl="F(blue_room)", canonical="", confidence=0.99,
                               candidates=[("F(blue_room)", 0.99)], model="instant", latency_ms=0.01, error=None)


class InstantPlanner:
    def __init__(self):
        import numpy as np

        from nl2ltl_ros.planning import PlanResult, PlanStatus, load_world

        self.world = load_world("drone")
        T = 10
        states = np.zeros((T + 1, 12))
        self.result = PlanResult(PlanStatus.OPTIMAL, "instant", formula="F blue_room", times=np.arange(T + 1) * 0.5,
                                 states=states, inputs=np.zeros((T, 6)), loop_index=T - 1, objective=1.0,
                                 solve_time=0.0, verified=True, horizon=T, dt=0.5)

    def plan(self, formula, start=None):  # the planner node passes the start state (odom or config)
        return self.result


def pct(xs, q):
    xs = sorted(xs)
    return xs[min(len(xs) - 1, int(round(q / 100 * (len(xs) - 1))))]


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--requests", type=int, default=300)
    ap.add_argument("--label", default="current")
    ap.add_argument("--out", type=Path, default=REPO / "benchmarks" / "results" / "ros")
    args = ap.parse_args()
    from nl2ltl_ros.ros.bringup import Session

    lat = []
    with Session(translator=InstantTranslator(), planner=InstantPlanner(), translator_params="",
                 planner_params="") as s:
        assert s.client.wait_for_nodes(20.0)
        for k in range(args.requests + 20):
            t0 = time.perf_counter()
            ident = s.client.send("go to the blue room", f"bench-{k}-{random.random()}")
            a = s.client.wait(ident, 10.0)
            if k >= 20 and a.status is not None:  # the first 20 warm up
                lat.append((time.perf_counter() - t0) * 1e3)
    load = os.getloadavg()[0]
    row = {"label": args.label, "requests": len(lat), "p50_ms": round(pct(lat, 50), 2),
           "p95_ms": round(pct(lat, 95), 2), "mean_ms": round(statistics.mean(lat), 2), "load_avg_1min": round(load, 2)}
    print(json.dumps(row))
    args.out.mkdir(parents=True, exist_ok=True)
    with open(args.out / "ros_overhead.jsonl", "a") as f:
        f.write(json.dumps(row) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
