"""Planner on the tasks users give, from wherever the drone is (issue 10 §2).

Task families (patrols, response, ordered / any-order visits, avoid + reach, until chains,
reach-and-stay, X, 6–7-AP conjunctions), each instantiated over several AP choices and
several start states (the world's start, random free-space points, inside rooms, on the
other floors), plus the dataset's 540 formulas, each from one random start.  Default
config at T = 40 (``dt`` 0.5 s, 10 s limit).  Per family it prints and writes planned /
infeasible / timeout / error, p50 / p95 wall time and the median certified gap
(objective / proven lower bound − 1) to ``results.json``, ``table.md`` and ``tasks.png``.

    nice python benchmarks/planner_tasks.py                      # default size (what the README reports)
    nice python benchmarks/planner_tasks.py --ap-choices 3 --dataset 540   # all dataset formulas
    nice python benchmarks/planner_tasks.py --quick              # 1 AP choice x 2 starts, 60 dataset formulas
    python benchmarks/planner_tasks.py --world drone_walls --out benchmarks/results/planner_tasks/drone_walls
    python benchmarks/planner_tasks.py --replot
"""

from __future__ import annotations

import argparse
import json
import math
import os
import platform
import random
import time
from collections import defaultdict
from pathlib import Path

import numpy as np
from tqdm import tqdm

from nl2ltl_ros.planning import Planner, PlannerConfig, load_world

DATA = os.environ.get("NL2LTL_DRONE_DATA", "/work/shared/datasets/drone/canonical.json")
# family → template over placeholders a..g (distinct APs); "X" formulas count steps
FAMILIES = {
    "patrol 2": "G F a & G F b",
    "patrol 3": "G F a & G F b & G F c",
    "response": "G ( a -> F b ) & F a",
    "mutual response": "G ( a -> F b ) & G ( b -> F a ) & F a",
    "ordered 2": "F ( a & F b )",
    "ordered 3": "F ( a & F ( b & F c ) )",
    "ordered 4": "F ( a & F ( b & F ( c & F d ) ) )",
    "any order 2": "F a & F b",
    "any order 3": "F a & F b & F c",
    "any order 4": "F a & F b & F c & F d",
    "avoid + reach": "G ! a & F b",
    "avoid + ordered": "G ! a & F ( b & F c )",
    "until chain": "! b U a & ! c U b & F c",
    "reach and stay": "F G a & G ! b",
    "next": "F ( a & X ( a ) ) & X ( ! b )",
    "6 APs": "F a & F b & G ! c & G F d & G F e & G ! f",
    "7 APs": "F a & F b & G ! c & G F d & G F e & G ! f & F g",
}
PLACES = ["blue_room", "red_room", "green_room", "yellow_room", "purple_room", "orange_room",
          "landmark_1", "landmark_2", "landmark_3"]  # visit / avoid targets (floors excluded: too coarse)


def instantiate(template: str, names: list[str]) -> str:
    return " ".join(names["abcdefg".index(t)] if t in "abcdefg" and len(t) == 1 else t for t in template.split())


def starts(world, n: int, rng: random.Random) -> list[tuple[str, list[float]]]:
    """``n`` start kinds in turn: the world's start, random free space, inside a room, another floor."""
    lo, hi = world.lower, world.upper
    rooms = [r for r in world.regions if r.endswith("_room")]
    floors = [r for r in world.regions if r.endswith("_floor")]
    out = []
    for i in range(n):
        kind = ("world start", "random", "in a room", "other floor")[i % 4]
        for _ in range(1000):
            if kind == "world start":
                p = np.asarray(world.start, float)
            elif kind == "random":
                p = np.array([rng.uniform(lo[j] + 0.3, hi[j] - 0.3) for j in range(3)])
            elif kind == "in a room":
                blo, bhi = world.regions[rng.choice(rooms)].box
                p = np.array([rng.uniform(blo[j] + 0.5, bhi[j] - 0.5) for j in range(3)])
            else:
                blo, bhi = world.regions[rng.choice(floors[1:] or floors)].box
                p = np.array([rng.uniform(4.5, 7.5), rng.uniform(lo[1] + 1, hi[1] - 1),
                              rng.uniform(blo[2] + 0.5, bhi[2] - 0.5)])
            if not any(o.contains(p, 0.05) for o in world.obstacles) and world.in_bounds(p):
                break
        out.append((kind, [round(float(v), 3) for v in p]))
    return out


def make_tasks(world, n_aps: int, n_starts: int, n_dataset: int, seed: int) -> list[dict]:
    rng = random.Random(seed)
    places = [p for p in PLACES if p in world.regions]
    tasks = []
    for fam, tmpl in FAMILIES.items():
        k = len({t for t in tmpl.split() if len(t) == 1 and t in "abcdefg"})
        for _ in range(n_aps):
            names = rng.sample(places, k)
            for kind, p in starts(world, n_starts, rng):
                tasks.append({"family": fam, "formula": instantiate(tmpl, names), "start_kind": kind, "start": p})
    if n_dataset:
        data = json.loads(Path(DATA).read_text())
        raws = [it["raw"] for it in (data.values() if isinstance(data, dict) else data)]
        if n_dataset < len(raws):
            raws = rng.sample(raws, n_dataset)
        for raw in raws:
            kind, p = starts(world, 4, rng)[rng.randrange(1, 4)]  # random / room / floor, never the world start
            tasks.append({"family": "dataset (random start)", "formula": raw, "start_kind": kind, "start": p})
    return tasks


def run(tasks: list[dict], cfg: PlannerConfig, world, log_path: Path) -> list[dict]:
    planner = Planner(cfg, world)
    records = []
    with log_path.open("w") as log:
        for t in tqdm(tasks, desc="tasks", unit="task"):
            t0, c0 = time.perf_counter(), time.process_time()
            r = planner.plan(t["formula"], start=t["start"])
            wall, cpu = time.perf_counter() - t0, time.process_time() - c0
            rec = dict(t, status=r.status.value, verified=r.verified, wall=wall, cpu=cpu, reason=r.reason,
                       objective=r.to_dict()["objective"], lower_bound=r.to_dict()["lower_bound"],
                       gap=None if math.isnan(r.certified_gap) else r.certified_gap,
                       milp=r.num_variables > 0, num_binaries=r.num_binaries, timing=r.timing.to_dict(),
                       load=os.getloadavg()[0])
            records.append(rec)
            log.write(json.dumps(rec) + "\n")
            log.flush()
    return records


def pct(xs, q):
    return float(np.percentile(xs, q)) if len(xs) else float("nan")


def summarize(records: list[dict]) -> dict:
    groups = defaultdict(list)
    for r in records:
        groups[r["family"]].append(r)
        groups["all tasks" if r["family"] != "dataset (random start)" else "_"].append(r)
    groups.pop("_", None)
    out = {}
    for fam in [f for f in list(FAMILIES) + ["dataset (random start)", "all tasks"] if f in groups]:
        rs = groups[fam]
        times = [r["wall"] for r in rs]
        cpus = [r["cpu"] for r in rs if "cpu" in r]  # process CPU seconds (what a load-free machine would take)
        gaps = [r["gap"] for r in rs if r["gap"] is not None]
        planned = [r for r in rs if r["status"] in ("optimal", "feasible") and r["verified"]]
        out[fam] = {
            "n": len(rs), "planned": len(planned), "optimal": sum(r["status"] == "optimal" for r in rs),
            "infeasible": sum(r["status"] == "infeasible" for r in rs),
            "infeasible_precheck": sum(r["status"] == "infeasible" and not r["milp"] for r in rs),
            "timeout": sum(r["status"] == "timeout" for r in rs), "error": sum(r["status"] == "error" for r in rs),
            "p50_s": pct(times, 50), "p95_s": pct(times, 95), "max_s": max(times, default=float("nan")),
            "p50_cpu_s": pct(cpus, 50), "p95_cpu_s": pct(cpus, 95),
            "gap_median": float(np.median(gaps)) if gaps else float("nan"), "with_gap": len(gaps),
            "no_gap": len(planned) - len(gaps),
        }
    return out


def table(summary: dict) -> str:
    lines = ["| family | n | planned+verified (optimal) | infeasible (pre-check) | timeout | error | p50 s | p95 s "
             "| max s | p50 / p95 CPU s | median certified gap (plans with a bound) |",
             "|---|---|---|---|---|---|---|---|---|---|---|"]
    for fam, v in summary.items():
        gap = f"{100 * v['gap_median']:.0f}% ({v['with_gap']}/{v['planned']})" if v["with_gap"] else "-"
        lines.append(f"| {fam} | {v['n']} | {v['planned']} ({v['optimal']}) | {v['infeasible']} "
                     f"({v['infeasible_precheck']}) | {v['timeout']} | {v['error']} | {v['p50_s']:.2f} | "
                     f"{v['p95_s']:.2f} | {v['max_s']:.2f} | {v['p50_cpu_s']:.2f} / {v['p95_cpu_s']:.2f} | {gap} |")
    return "\n".join(lines) + "\n"


def plot(records: list[dict], summary: dict, path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fams = [f for f in summary if f != "all tasks"]
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(13, 5.5), sharey=True)
    colors = {"optimal": "tab:green", "feasible": "tab:blue", "infeasible": "tab:gray", "timeout": "tab:red",
              "error": "black"}
    for i, fam in enumerate(fams):
        rs = [r for r in records if r["family"] == fam]
        ys = i + np.linspace(-0.25, 0.25, max(len(rs), 1))
        for y, r in zip(ys, rs):
            a1.plot(max(r["wall"], 1e-3), y, "o", ms=3, color=colors[r["status"]], alpha=0.7)
            if r["gap"] is not None:
                a2.plot(100 * r["gap"], y, "o", ms=3, color=colors[r["status"]], alpha=0.7)
    a1.set_yticks(range(len(fams)), fams, fontsize=8)
    a1.invert_yaxis()
    a1.set(xscale="log", xlabel="wall time of Planner.plan [s]", title="time per task (colour = status)")
    a1.axvline(1.0, ls=":", color="k")
    a1.axvline(5.0, ls="--", color="k")
    a2.set(xlabel="certified gap [%] (objective / proven lower bound - 1)", title="certified gap of plans")
    a2.axvline(20, ls=":", color="k")
    for s, c in colors.items():
        a1.plot([], [], "o", color=c, label=s)
    a1.legend(fontsize=7, loc="lower right")
    fig.tight_layout()
    fig.savefig(path, dpi=110)


def write(out: Path, records: list[dict], meta: dict) -> str:
    summary = summarize(records)
    loads = [r["load"] for r in records]
    text = (f"**Planner task suite, world `{meta['world']}`, T = {meta['horizon']}, {meta['time_limit']:g} s limit** "
            f"({meta['size']}; load average {np.mean(loads):.1f} mean, {max(loads):.1f} max, on "
            f"{meta['cores']} cores)\n\n" + table(summary) + "\n"
            "p50/p95/max: wall time of `Planner.plan` over all tasks of the family (pre-check verdicts included); "
            "CPU s: its process CPU time (HiGHS with one thread), about the wall time on an idle core. "
            "'all tasks' = the families, not the dataset row.\n")
    (out / "results.json").write_text(json.dumps({"meta": meta, "summary": summary, "records": records}, indent=1))
    (out / "table.md").write_text(text)
    plot(records, summary, out / "tasks.png")
    return text


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--world", default="drone")
    ap.add_argument("--ap-choices", type=int, default=2, help="AP choices per family")
    ap.add_argument("--starts", type=int, default=4, help="start states per AP choice (kinds in turn)")
    ap.add_argument("--dataset", type=int, default=120, help="dataset formulas (a random sample; 540: all) from random starts (0: none)")
    ap.add_argument("--quick", action="store_true", help="1 AP choice x 2 starts, 60 dataset formulas")
    ap.add_argument("--horizon", type=int, default=40)
    ap.add_argument("--time-limit", type=float, default=10.0)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--families", default="", help="comma-separated family names to run (default: all; a subset for iterating)")
    ap.add_argument("--out", default="benchmarks/results/planner_tasks")
    ap.add_argument("--replot", action="store_true", help="only rebuild table and plot from results.json")
    args = ap.parse_args(argv)
    out = Path(args.out)
    if args.replot:
        d = json.loads((out / "results.json").read_text())
        print(write(out, d["records"], d["meta"]))
        return 0
    if args.quick:
        args.ap_choices, args.starts, args.dataset = 1, 2, min(args.dataset, 60)
    out.mkdir(parents=True, exist_ok=True)
    world = load_world(args.world)
    cfg = PlannerConfig(world=args.world, horizon=args.horizon, time_limit=args.time_limit)
    tasks = make_tasks(world, args.ap_choices, args.starts, args.dataset, args.seed)
    if args.families:  # the same tasks as a full run (same seed), only fewer
        keep = {f.strip() for f in args.families.split(",")}
        tasks = [t for t in tasks if t["family"] in keep or (t["family"].startswith("dataset") and "dataset" in keep)]
    records = run(tasks, cfg, world, out / "records.jsonl")
    size = f"{args.ap_choices} AP choices x {args.starts} starts per family, {args.dataset} dataset formulas"
    meta = {"world": args.world, "horizon": args.horizon, "time_limit": args.time_limit, "size": size,
            "cpu": platform.processor() or platform.machine(), "cores": os.cpu_count(), "args": vars(args),
            "config": cfg.to_dict()}
    print(write(out, records, meta))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
