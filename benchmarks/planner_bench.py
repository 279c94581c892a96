"""Planner benchmark on the 540 drone-domain formulas.

For every formula of /work/shared/datasets/drone/canonical.json (field ``raw``)
at the full horizon, and for a per-structure sample at the other horizons, run
:class:`nl2ltl_ros.planning.Planner` with the plan duration fixed (``dt =
duration / T``, so the horizons discretise the same problems) and record the
status, reason, times and model sizes.  Writes ``results.json``, ``table.md`` and
``scaling.png`` under ``--out``.

    nice python benchmarks/planner_bench.py                 # full run
    nice python benchmarks/planner_bench.py --sample 3 --horizons 20 40 --full-horizon 0   # quick
    nice python benchmarks/planner_bench.py --world drone_walls --out benchmarks/results/planner_walls
    python benchmarks/planner_bench.py --replot           # table + plot from results.json
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import random
import time
from collections import defaultdict
from pathlib import Path

import numpy as np
from tqdm import tqdm

from nl2ltl_ros.ltl.ast import Atom, rename_atoms
from nl2ltl_ros.ltl.infix import parse_infix
from nl2ltl_ros.planning import Planner, PlannerConfig

DATA = os.environ.get("NL2LTL_DRONE_DATA", "/work/shared/datasets/drone/canonical.json")
STRUCTURES = {
    "F a": parse_infix("F a"),
    "F(a & F b)": parse_infix("F ( a & F b )"),
    "F a & G b": parse_infix("F a & G b"),
    "F(a & !b)": parse_infix("F ( a & ! b )"),
    "!a U b": parse_infix("! a U b"),
}


def structure(f) -> str:
    """Name of the template ``f`` instantiates (atoms renamed a, b in order of appearance)."""
    order = []
    for g in _atoms_in_order(f):
        if g not in order:
            order.append(g)
    canon = rename_atoms(f, dict(zip(order, "ab")))
    for name, tmpl in STRUCTURES.items():
        if canon == tmpl:
            return name
    return "other"


def _atoms_in_order(f):
    if isinstance(f, Atom):
        yield f.name
    for c in getattr(f, "operand", None), getattr(f, "left", None), getattr(f, "right", None):
        if c is not None:
            yield from _atoms_in_order(c)


def load_formulas(path: str) -> list[dict]:
    data = json.loads(Path(path).read_text())
    items = data.values() if isinstance(data, dict) else data
    out = []
    for it in items:
        f = parse_infix(it["raw"])
        out.append({"raw": it["raw"], "structure": structure(f)})
    return out


def pct(xs, q):
    return float(np.percentile(xs, q)) if len(xs) else float("nan")


def summarize(records: list[dict]) -> dict:
    groups = defaultdict(list)
    for r in records:
        groups[(r["structure"], r["horizon"])].append(r)
        groups[("all", r["horizon"])].append(r)
    out = {}
    for (s, t), rs in sorted(groups.items()):
        solved = [r for r in rs if r["num_variables"] > 0]  # reached the MILP
        times = [r["wall"] for r in solved]
        out[f"{s}|{t}"] = {
            "structure": s, "horizon": t, "n": len(rs),
            "planned_verified": sum(r["status"] in ("optimal", "feasible") and r["verified"] for r in rs),
            "optimal": sum(r["status"] == "optimal" for r in rs),
            "infeasible_precheck": sum(r["status"] == "infeasible" and r["num_variables"] == 0 for r in rs),
            "infeasible_solver": sum(r["status"] == "infeasible" and r["num_variables"] > 0 for r in rs),
            "timeout": sum(r["status"] == "timeout" for r in rs),
            "error": sum(r["status"] == "error" for r in rs),
            "milp_runs": len(solved),
            "p50_s": pct(times, 50), "p95_s": pct(times, 95), "max_s": max(times, default=float("nan")),
            "binaries_median": float(np.median([r["num_binaries"] for r in solved])) if solved else float("nan"),
        }
    return out


def common(records: list[dict]) -> list[dict]:
    """Records of the formulas that were run at every horizon (the per-structure sample)."""
    hs = {r["horizon"] for r in records}
    seen = defaultdict(set)
    for r in records:
        seen[r["raw"]].add(r["horizon"])
    return [r for r in records if seen[r["raw"]] == hs]


def table(summary: dict, title: str = "") -> str:
    lines = ([f"**{title}**", ""] if title else []) + ["| structure | T | n | planned+verified (optimal) | infeasible pre-check / solver | timeout | error "
             "| p50 s | p95 s | binaries (median) |", "|---|---|---|---|---|---|---|---|---|---|"]
    for v in summary.values():
        lines.append(f"| {v['structure']} | {v['horizon']} | {v['n']} | {v['planned_verified']} ({v['optimal']}) | "
                     f"{v['infeasible_precheck']} / {v['infeasible_solver']} | {v['timeout']} | {v['error']} | "
                     f"{v['p50_s']:.2f} | {v['p95_s']:.2f} | {v['binaries_median']:.0f} |")
    return "\n".join(lines) + "\n"


NOTE = ("p50/p95: wall time of `Planner.plan` (build + solve + verify) over the formulas that reached the MILP; "
        "pre-check verdicts take < 10 ms and are left out.\n")


def report(records: list[dict], full_horizon: int) -> tuple[str, dict, dict]:
    full = summarize([r for r in records if r["horizon"] == full_horizon])
    samp = summarize(common(records))
    text = ""
    if full:
        n = len({r["raw"] for r in records if r["horizon"] == full_horizon})
        text += table(full, f"All {n} drone formulas at T = {full_horizon}") + "\n"
    text += table(samp, "Per-structure sample at every horizon (same formulas; used for the plot)") + "\n" + NOTE
    return text, full, samp


def plot(summary: dict, path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, (a1, a2) = plt.subplots(1, 2, figsize=(11, 4))
    for s in list(STRUCTURES) + ["all"]:
        rows = sorted((v for v in summary.values() if v["structure"] == s and v["milp_runs"]), key=lambda v: v["horizon"])
        if not rows:
            continue
        ts = [v["horizon"] for v in rows]
        a1.plot(ts, [v["p50_s"] for v in rows], "o-", label=f"{s} p50")
        a1.plot(ts, [v["p95_s"] for v in rows], "x:", color=a1.lines[-1].get_color())
        a2.plot(ts, [v["binaries_median"] for v in rows], "o-", label=s)
    a1.set(xlabel="horizon T", ylabel="plan time [s] (p50 solid, p95 dotted)", yscale="log", title="time vs T")
    a2.set(xlabel="horizon T", ylabel="binaries (median)", title="binaries vs T (linear in T)")
    a1.legend(fontsize=7)
    a2.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=120)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--data", default=DATA)
    ap.add_argument("--world", default="drone", help="world name (config/worlds/NAME.yaml)")
    ap.add_argument("--limit", type=int, default=0, help="only the first N formulas of the full-horizon run (0: all)")
    ap.add_argument("--horizons", type=int, nargs="+", default=[20, 40, 80])
    ap.add_argument("--full-horizon", type=int, default=40, help="run all formulas at this T (0: none)")
    ap.add_argument("--sample", type=int, default=12, help="formulas per structure at the other horizons")
    ap.add_argument("--duration", type=float, default=20.0, help="plan duration T*dt [s]")
    ap.add_argument("--time-limit", type=float, default=10.0)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--out", default="benchmarks/results/planner")
    ap.add_argument("--replot", action="store_true", help="only rebuild table and plot from results.json")
    ap.add_argument("--coarse-factor", type=int, default=PlannerConfig().coarse_factor,
                    help="PlannerConfig.coarse_factor (0: the full MILP only)")
    ap.add_argument("--compare", default="benchmarks/results/planner_full_milp",
                    help="a results folder to compare objectives with (same formulas and horizons)")
    args = ap.parse_args(argv)
    if args.replot:
        replot(Path(args.out), args.full_horizon)
        return 0
    formulas = load_formulas(args.data)
    by_s = defaultdict(list)
    for f in formulas:
        by_s[f["structure"]].append(f)
    rng = random.Random(args.seed)
    sample = [f for s in sorted(by_s) for f in rng.sample(by_s[s], min(args.sample, len(by_s[s])))]
    jobs = []
    full = formulas if not args.limit else random.Random(args.seed).sample(formulas, args.limit)
    for t in args.horizons:
        jobs += [(t, f) for f in (full if t == args.full_horizon else sample)]
    records = []
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    log = (out / "records.jsonl").open("w")
    for t, f in tqdm(jobs, desc="planning", unit="formula"):
        cfg = PlannerConfig(world=args.world, horizon=t, dt=args.duration / t, time_limit=args.time_limit,
                            coarse_factor=args.coarse_factor)
        planner = Planner(cfg)
        t0 = time.perf_counter()
        r = planner.plan(f["raw"])
        wall = time.perf_counter() - t0
        records.append({"raw": f["raw"], "structure": f["structure"], "horizon": t, "dt": cfg.dt, "wall": wall,
                        "status": r.status.value, "reason": r.reason, "verified": r.verified,
                        "solve_time": r.solve_time, "build_time": r.build_time, "objective": r.to_dict()["objective"],
                        "num_binaries": r.num_binaries, "num_variables": r.num_variables,
                        "loop_index": r.loop_index, "load": os.getloadavg()[0]})
        log.write(json.dumps(records[-1]) + "\n")
        log.flush()
    log.close()
    summary = summarize(records)
    loads = [r["load"] for r in records]
    meta = {"cpu": platform.processor() or platform.machine(), "cores": os.cpu_count(), "args": vars(args),
            "load_mean": float(np.mean(loads)), "load_max": float(max(loads)),
            "config": PlannerConfig().to_dict()}
    text, full, samp = report(records, args.full_horizon)
    text += (f"\nWorld `{args.world}`; load average during the run {meta['load_mean']:.1f} mean, "
             f"{meta['load_max']:.1f} max, on {meta['cores']} cores.\n")
    text += compare_objectives(records, Path(args.compare), out)
    (out / "results.json").write_text(json.dumps({"meta": meta, "summary_full": full, "summary_sample": samp,
                                                  "records": records}, indent=1))
    (out / "table.md").write_text(text)
    plot(samp, out / "scaling.png")
    print(text)
    return 0


def compare_objectives(records: list[dict], other: Path, out: Path) -> str:
    """Objective ratios (this run / ``other``) on the plans both runs found, as a markdown paragraph."""
    f = other / "results.json"
    if not f.is_file() or other.resolve() == out.resolve():
        return ""
    base = {(r["raw"], r["horizon"]): r for r in json.loads(f.read_text())["records"]}
    lines = []
    for t in sorted({r["horizon"] for r in records}):
        ratios, lost, gained = [], 0, 0
        for r in (r for r in records if r["horizon"] == t):
            b = base.get((r["raw"], t))
            if b is None:
                continue
            ok, bok = r["status"] in ("optimal", "feasible"), b["status"] in ("optimal", "feasible")
            lost += bok and not ok
            gained += ok and not bok
            if ok and bok and b["objective"]:
                ratios.append(r["objective"] / b["objective"])
        if ratios:
            lines.append(f"| {t} | {len(ratios)} | {np.median(ratios):.3f} | {np.percentile(ratios, 5):.3f} | "
                         f"{np.percentile(ratios, 95):.3f} | {max(ratios):.3f} | {lost} | {gained} |")
    if not lines:
        return ""
    return ("\n**Control effort against " + str(other) + "** (ratio this run / that run, same formulas)\n\n"
            "| T | plans in both | median | p5 | p95 | max | plans lost | plans gained |\n|---|---|---|---|---|---|---|---|\n"
            + "\n".join(lines) + "\n")


def replot(out: Path, full_horizon: int) -> None:
    """Rebuild table.md and scaling.png from an existing results.json."""
    d = json.loads((out / "results.json").read_text())
    text, full, samp = report(d["records"], full_horizon)
    d.pop("summary", None)
    d["summary_full"], d["summary_sample"] = full, samp
    (out / "results.json").write_text(json.dumps(d, indent=1))
    (out / "table.md").write_text(text)
    plot(samp, out / "scaling.png")
    print(text)


if __name__ == "__main__":
    raise SystemExit(main())
