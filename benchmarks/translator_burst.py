"""A burst of commands through the translator node: one at a time against ``max_batch`` (the default).

Many robots (or one script) publish N commands on ``command`` at once.  The node translates what
queued up during a translation in batches of ``max_batch`` (``TranslatorNodeConfig``); with
``max_batch: 1`` it translates them one at a time.  Timed from the first send to each answer on
``ltl``, through real DDS on loopback, with the demo's model and the translator's defaults; both
settings in one process, alternating, and the answers of the two compared.

    python benchmarks/translator_burst.py --commands 200 --rounds 2

Results: benchmarks/results/translator/burst.{json,md} (or --out).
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
sys.path.insert(0, str(REPO))
os.environ.setdefault("HF_HUB_OFFLINE", "1")
os.environ.setdefault("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
os.environ.setdefault("ROS_DOMAIN_ID", str(random.SystemRandom().randint(101, 200)))


def burst(translator, texts, max_batch: int, tag: str) -> dict:
    from rclpy.parameter import Parameter

    from nl2ltl_ros.ros.bringup import Session

    with Session(translator=translator, nodes=("translator",), translator_params="",
                 translator_overrides=[Parameter("max_batch", value=max_batch)]) as s:
        assert s.client.wait_for_nodes(30.0, planner=False)
        t0 = time.perf_counter()
        ids = [s.client.send(t, ident=f"{tag}-{k}") for k, t in enumerate(texts)]
        got = s.client.wait_all(ids, timeout=600.0, plan=False)
        wall = time.perf_counter() - t0
        waits = [1000 * (got[i].translated_at - got[i].sent_at) for i in ids if got[i].translation]
        return {"max_batch": max_batch, "answered": len(waits), "seconds": round(wall, 3),
                "commands_per_s": round(len(texts) / wall, 1),
                "wait_p50_ms": round(statistics.median(waits), 1), "wait_max_ms": round(max(waits), 1),
                "batches": s.translator_node.counts["batches"],
                "formulas": [got[i].translation.get("ltl") if got[i].translation else None for i in ids]}


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--commands", type=int, default=200)
    ap.add_argument("--rounds", type=int, default=2)
    ap.add_argument("--model", type=Path, default=None, help="default: the demo's drone model")
    ap.add_argument("--datasets", type=Path, default=REPO.parent / "shared" / "datasets")
    ap.add_argument("--out", type=Path, default=REPO / "benchmarks" / "results" / "translator" / "burst")
    args = ap.parse_args()
    from nl2ltl_ros.resources import default_model_dir
    from nl2ltl_ros.ros.translator_node import TranslatorNodeConfig
    from nl2ltl_ros.translation import Translator, TranslatorConfig

    model = args.model or default_model_dir("drone")
    rows = [json.loads(x) for x in (args.datasets / "drone" / "golden-dev.jsonl").read_text().splitlines() if x.strip()]
    texts = [r["natural"] for r in rows[: args.commands]]
    tr = Translator.load(model, TranslatorConfig())
    tr.translate_batch(texts[:32])  # warm-up
    default = TranslatorNodeConfig().max_batch
    load0 = os.getloadavg()
    runs: dict = {1: [], default: []}
    for r in range(args.rounds):
        for mb in (1, default):
            runs[mb].append(burst(tr, texts, mb, f"r{r}b{mb}"))
    load1 = os.getloadavg()
    same = sum(a == b for a, b in zip(runs[1][-1]["formulas"], runs[default][-1]["formulas"]))
    summary = {mb: {k: round(statistics.median(x[k] for x in rs), 1) for k in ("seconds", "commands_per_s", "wait_p50_ms",
                                                                        "wait_max_ms", "batches")}
               for mb, rs in runs.items()}
    out = {"model": str(model), "commands": len(texts), "rounds": args.rounds, "load_average_start": load0,
           "load_average_end": load1, "same_formulas": f"{same} / {len(texts)}",
           "summary": {str(k): v for k, v in summary.items()},
           "runs": {str(k): [{kk: vv for kk, vv in x.items() if kk != "formulas"} for x in v] for k, v in runs.items()}}
    md = ["# A burst of commands through the translator node", "",
          f"| max_batch | commands/s | seconds for {len(texts)} | wait p50 ms | wait max ms | batches |", "|---|---|---|---|---|---|"]
    for mb, v in summary.items():
        label = f"{mb} (default)" if mb == default else str(mb)
        md.append(f"| {label} | {v['commands_per_s']} | {v['seconds']} | {v['wait_p50_ms']} | {v['wait_max_ms']} | {v['batches']} |")
    md += ["", f"{len(texts)} drone golden-dev commands sent at once on `command`, answers on `ltl` (real DDS, loopback); "
           f"model {Path(model).name}, translator defaults; medians of {args.rounds} alternating rounds; "
           f"formulas equal between the two settings: {same} / {len(texts)}; load average "
           f"{load0[0]:.1f} → {load1[0]:.1f} (other jobs share the 2 cores)."]
    from translator_latency import _write  # the same json + md + stdout writer

    return _write(args, out, md)


if __name__ == "__main__":
    sys.exit(main())
