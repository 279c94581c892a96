"""Per-command translation latency of a trained model, by beam size and decoding.

Translates golden-dev commands one at a time (as the ROS node does) and
reports p50/p90 latency for beams 1/5/10 under trie, grammar and unconstrained
decoding, plus the trie's overhead over unconstrained decoding at the same beam.
Targets (issue 4): p50 <= 30 ms at beam 1; trie overhead <= 10%.  Each setting is timed on
both decoding paths (the embedded model's lean search, and ``generate``).  Then, with the
translator's default settings (``TranslatorConfig()``: trie, beam 5, 1 thread, precision auto), the
p50 of a single command and the throughput of ``translate_batch`` (length-sorted batches, what
``translate --input`` and ``evaluate`` use) over all golden-dev commands (issue 13 targets:
p50 <= 30 ms, >= 200 commands/s), beside the same in float32 with how many top answers agree.

    python benchmarks/translator_latency.py --model ~/.cache/nl2ltl_ros/table1/drone-syn-aug-raw
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import sys
import time
from pathlib import Path

os.environ.setdefault("HF_HUB_OFFLINE", "1")
REPO = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(REPO))

from nl2ltl_ros.translation import Translator, TranslatorConfig  # noqa: E402
from nl2ltl_ros.translation.data import load_examples  # noqa: E402


def pct(xs, q):
    xs = sorted(xs)
    return xs[min(len(xs) - 1, int(q * len(xs)))]


def _singles(tr, texts) -> tuple[list, list, list]:
    """Each command alone, as the ROS node translates: (results, wall ms, CPU ms)."""
    out, ms, cpu = [], [], []
    for t in texts:
        t0, c0 = time.perf_counter(), time.process_time()
        out.append(tr.translate(t))
        ms.append(1000 * (time.perf_counter() - t0))
        cpu.append(1000 * (time.process_time() - c0))
    return out, ms, cpu


def _batched(tr, texts) -> tuple[list, float, float]:
    """(results, commands per wall second, commands per CPU second of this process)."""
    t0, c0 = time.perf_counter(), time.process_time()
    out = tr.translate_batch(texts)
    return out, len(texts) / (time.perf_counter() - t0), len(texts) / (time.process_time() - c0)


def defaults(model, texts, examples, precision: str = "auto") -> dict:
    """Single-command latency and batched throughput with ``TranslatorConfig()`` as a user gets it
    (``precision``: another lean precision in its place, to compare), beside the same with float32
    arithmetic (the reference answers), measured in the same run."""
    all_texts = [e.natural for e in examples]
    tr = Translator.load(model, TranslatorConfig(precision=precision))
    tr.translate_batch(all_texts[:64])  # warm-up: oneDNN kernels for the common shapes, constraint caches
    tr.rechecked = 0
    alone, ms, cpu = _singles(tr, texts)
    single_rechecked, tr.rechecked = tr.rechecked, 0
    batch, per_s, per_cpu = _batched(tr, all_texts)
    rechecked = tr.rechecked
    greedy = Translator.load(model, TranslatorConfig(beam_size=1, top_k=1, precision=precision))
    greedy.translate_batch(all_texts[:64])
    _, per_s1, _ = _batched(greedy, all_texts)
    ref = Translator.load(model, TranslatorConfig(precision="float32"))
    ref.translate_batch(all_texts[:64])
    _, ms32, cpu32 = _singles(ref, texts)
    batch32, per_s32, per_cpu32 = _batched(ref, all_texts)
    exact = sum(r.formula == e.formula for r, e in zip(batch, examples))
    exact32 = sum(r.formula == e.formula for r, e in zip(batch32, examples))
    return {"precision_setting": precision, "precision": tr.precision, "recheck_margin": tr.config.recheck_margin,
            "single_p50_ms": round(statistics.median(ms), 2), "single_p90_ms": round(pct(ms, 0.9), 2),
            "single_p50_cpu_ms": round(statistics.median(cpu), 2),
            "batch_n": len(all_texts), "batch_size": tr.config.batch_size, "batch_cmd_per_s": round(per_s, 1),
            "batch_cmd_per_cpu_s": round(per_cpu, 1), "batch_rechecked_in_float32": rechecked,
            "single_rechecked_in_float32": single_rechecked,
            "batch_beam1_cmd_per_s": round(per_s1, 1),
            "batch_agrees": f"{sum(a.formula == b.formula for a, b in zip(alone, batch))} / {len(alone)}",
            "float32_single_p50_ms": round(statistics.median(ms32), 2),
            "float32_single_p50_cpu_ms": round(statistics.median(cpu32), 2),
            "float32_batch_cmd_per_s": round(per_s32, 1), "float32_batch_cmd_per_cpu_s": round(per_cpu32, 1),
            "top1_equal_to_float32": f"{sum(a.formula == b.formula for a, b in zip(batch, batch32))} / {len(batch)}",
            "exact": round(100 * exact / len(examples), 2), "float32_exact": round(100 * exact32 / len(examples), 2)}


def compare(model, texts, examples, precisions: list, rounds: int) -> list[dict]:
    """The default settings at each of ``precisions`` in one process, interleaved (each round times every
    precision in turn, so swings of the load hit them alike): medians over the rounds of the single-command
    p50 wall and CPU time and of the batched commands per wall and CPU second; top answers against the first."""
    all_texts = [e.natural for e in examples]
    trs = {p: Translator.load(model, TranslatorConfig(precision=p)) for p in precisions}
    for tr in trs.values():
        tr.translate_batch(all_texts[:64])  # warm-up
    runs: dict = {p: [] for p in precisions}
    for _ in range(rounds):
        for p, tr in trs.items():
            _, ms, cpu = _singles(tr, texts)
            tr.rechecked = 0
            batch, per_s, per_cpu = _batched(tr, all_texts)
            runs[p].append((statistics.median(ms), statistics.median(cpu), per_s, per_cpu, batch))
    ref = runs[precisions[0]][-1][4]

    def med(p, i, digits):
        return round(statistics.median(r[i] for r in runs[p]), digits)

    return [{"precision_setting": p, "precision": trs[p].precision, "rounds": rounds,
             "single_p50_ms": med(p, 0, 2), "single_p50_cpu_ms": med(p, 1, 2),
             "batch_cmd_per_s": med(p, 2, 1), "batch_cmd_per_cpu_s": med(p, 3, 1),
             "top1_equal": f"{sum(a.formula == b.formula for a, b in zip(runs[p][-1][4], ref))} / {len(ref)}",
             "exact": round(100 * sum(a.formula == e.formula for a, e in zip(runs[p][-1][4], examples)) / len(ref), 2),
             "rechecked_in_float32": trs[p].rechecked} for p in precisions]


def cpu_name() -> str:
    """The CPU model and whether it has fast bfloat16 (what ``precision: auto`` picks from)."""
    from nl2ltl_ros.translation.lean_bert import cpu_has_fast_bf16

    try:
        name = next(line.split(":", 1)[1].strip() for line in Path("/proc/cpuinfo").read_text().splitlines()
                    if line.startswith("model name"))
    except (OSError, StopIteration):
        name = "unknown CPU"
    return f"{name}, {os.cpu_count()} cores, {'fast' if cpu_has_fast_bf16() else 'no fast'} bfloat16"


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--model", type=Path, default=Path.home() / ".cache" / "nl2ltl_ros" / "table1" / "drone-syn-aug-raw")
    ap.add_argument("--datasets", type=Path, default=REPO.parent / "shared" / "datasets")
    ap.add_argument("--n", type=int, default=100, help="commands per setting")
    ap.add_argument("--beams", type=int, nargs="+", default=[1, 5, 10])
    ap.add_argument("--decodings", nargs="+", default=["none", "trie", "grammar"])
    ap.add_argument("--threads", type=int, default=1, help="torch threads (1: robust when other jobs share the CPU)")
    ap.add_argument("--out", type=Path, default=REPO / "benchmarks" / "results" / "translator" / "latency")
    ap.add_argument("--defaults-only", action="store_true", help="only the default-settings single and batched figures")
    ap.add_argument("--compare", nargs="+", metavar="PRECISION", help="instead: the default settings at these "
                    "precisions, interleaved (top answers against the first), e.g. float32 float16 int8 auto")
    ap.add_argument("--rounds", type=int, default=3, help="--compare: rounds over the precisions")
    ap.add_argument("--precision", default="auto", help="the default settings' precision replaced by this one "
                    "(to compare precisions; the README's figures use auto)")
    args = ap.parse_args()
    import torch
    from tqdm import tqdm

    torch.set_num_threads(args.threads)

    probe = Translator.load(args.model, TranslatorConfig(beam_size=1, top_k=1))
    examples = load_examples(args.datasets / probe.domain.name / "golden-dev.jsonl", probe.domain)
    texts = [e.natural for e in examples][: args.n]
    out = {"model": str(args.model), "cpu": cpu_name(), "n": len(texts), "load_average_start": os.getloadavg(),
           "settings": []}
    if args.compare:
        return _write_comparison(args, out, compare(args.model, texts, examples, args.compare, args.rounds))
    # every setting runs twice: the lean forward pass and search (the default) and plain ``generate``
    settings = [] if args.defaults_only else [(b, d, lean) for b in args.beams for d in args.decodings
                                              for lean in (True, False)]
    bar = tqdm(total=len(settings), desc="latency", unit="setting")
    for beam, dec, lean in settings:
        tr = Translator.load(args.model, TranslatorConfig(decoding=dec, beam_size=beam, top_k=min(5, beam),
                                                          lean_decoding=lean))
        path = tr.decoding_path
        tr.translate_batch(texts[:5])  # warm-up (and constraint caches, as in a long-running node)
        ms, cpu = [], []
        for t in texts:
            t0, c0 = time.perf_counter(), time.process_time()
            tr.translate(t)
            ms.append(1000 * (time.perf_counter() - t0))
            cpu.append(1000 * (time.process_time() - c0))
        # CPU time of the (single-threaded) process: what the wall time would be on an idle core
        out["settings"].append({"beam": beam, "decoding": dec, "path": path, "p50_ms": round(statistics.median(ms), 2),
                                "p50_cpu_ms": round(statistics.median(cpu), 2),
                                "p90_ms": round(pct(ms, 0.9), 2), "mean_ms": round(statistics.mean(ms), 2)})
        bar.update(1)
    bar.close()
    out["defaults"] = defaults(args.model, texts, examples, args.precision)
    out["load_average_end"] = os.getloadavg()
    lines = ["| beam | decoding | path | p50 wall ms | p90 wall ms | p50 CPU ms (1 thread) | overhead vs none (p50 CPU) |",
             "|---|---|---|---|---|---|---|"] if out["settings"] else []
    cpu50 = {(s["beam"], s["decoding"], s["path"]): s["p50_cpu_ms"] for s in out["settings"]}
    for s in out["settings"]:
        base = cpu50.get((s["beam"], "none", s["path"]))
        over = f"{100 * (s['p50_cpu_ms'] / base - 1):+.1f}%" if base and s["decoding"] != "none" else ""
        s["overhead_vs_none"] = over
        lines.append(f"| {s['beam']} | {s['decoding']} | {s['path']} | {s['p50_ms']} | {s['p90_ms']} "
                     f"| {s['p50_cpu_ms']} | {over} |")
    d = out["defaults"]
    lines += [""] if lines else ["# Translator latency with default settings", ""]
    prec = f"precision auto = {d['precision']}" if args.precision == "auto" else f"precision {d['precision']}"
    lines += [f"| default settings (trie, beam 5, 1 thread, {prec}) | default | float32 |",
              "|---|---|---|",
              f"| single command p50 wall | {d['single_p50_ms']} ms (p90 {d['single_p90_ms']}) | {d['float32_single_p50_ms']} ms |",
              f"| single command p50 CPU | {d['single_p50_cpu_ms']} ms | {d['float32_single_p50_cpu_ms']} ms |",
              f"| batched (translate_batch, {d['batch_n']} commands, batch {d['batch_size']}) | "
              f"{d['batch_cmd_per_s']} commands/s | {d['float32_batch_cmd_per_s']} commands/s |",
              f"| batched, per CPU second (1 thread) | {d['batch_cmd_per_cpu_s']} commands/s | "
              f"{d['float32_batch_cmd_per_cpu_s']} commands/s |",
              f"| batched, beam 1 | {d['batch_beam1_cmd_per_s']} commands/s | |",
              f"| near ties decoded again in float32 (margin {d['recheck_margin']} nats) | "
              f"{d['batch_rechecked_in_float32']} / {d['batch_n']} (one at a time: "
              f"{d['single_rechecked_in_float32']} / {len(texts)}) | |",
              f"| top answers equal to float32's | {d['top1_equal_to_float32']} | |",
              f"| exact match on golden-dev | {d['exact']} % | {d['float32_exact']} % |",
              f"| batched answers equal to one-at-a-time answers | {d['batch_agrees']} | |"]
    lines.append(f"\nModel {args.model.name}, {len(texts)} golden-dev commands one at a time, {args.threads} torch "
                 f"thread(s); {out['cpu']}; load average {out['load_average_start'][0]:.1f} → "
                 f"{out['load_average_end'][0]:.1f} (other jobs share the cores).")
    return _write(args, out, lines)


def _write_comparison(args, out: dict, rows: list[dict]) -> int:
    out["comparison"], out["load_average_end"] = rows, os.getloadavg()
    lines = ["# Translator precisions with default settings", "",
             f"| precision | single p50 wall ms | single p50 CPU ms | batched commands/s | batched per CPU s "
             f"| top answers equal to {rows[0]['precision_setting']}'s | exact % | rechecked in float32 |",
             "|---|---|---|---|---|---|---|---|"]
    for r in rows:
        name = r["precision_setting"] + (f" (= {r['precision']})" if r["precision_setting"] == "auto" else "")
        lines.append(f"| {name} | {r['single_p50_ms']} | {r['single_p50_cpu_ms']} | {r['batch_cmd_per_s']} "
                     f"| {r['batch_cmd_per_cpu_s']} | {r['top1_equal']} | {r['exact']} | {r['rechecked_in_float32']} |")
    lines.append(f"\nModel {args.model.name}; trie, beam 5, 1 torch thread; {out['n']} golden-dev commands one at "
                 f"a time, all {rows[0]['top1_equal'].split(' / ')[1]} batched (32 per batch; rechecked: in the last "
                 f"round's batch); medians of {args.rounds} interleaved rounds; {out['cpu']}; load average "
                 f"{out['load_average_start'][0]:.1f} → {out['load_average_end'][0]:.1f} (other jobs share the cores).")
    return _write(args, out, lines)


def _write(args, out: dict, lines: list) -> int:
    """The figures as ``<out>.json`` and the table as ``<out>.md``, and the table on stdout."""
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.with_suffix(".json").write_text(json.dumps(out, indent=2) + "\n")
    args.out.with_suffix(".md").write_text("\n".join(lines) + "\n")
    print("\n".join(lines))
    return 0


if __name__ == "__main__":
    sys.exit(main())
