"""Compare training corpora: the paper's syn / syn-aug (GPT-3) against ours (rules paraphraser).

Two parts, per domain:

* intrinsic (no training, seconds): rows, distinct n-grams, sentence length,
  vocabulary and how much of golden-dev's vocabulary each corpus covers;
* extrinsic (``--train``): the embedded translator (nl2ltl_ros.translation) is
  trained on each corpus with the SAME number of optimiser steps per domain
  (so a bigger corpus gets no extra compute) and evaluated by exact match on
  golden-dev with trie-constrained decoding.

golden-dev is only measured against, never trained on.  Results go to
benchmarks/results/synthesis/corpus_compare.{json,md}; corpora and models to
--work-dir (not committed).

    python benchmarks/corpus_compare.py                      # intrinsic, all domains
    nice -n 19 python benchmarks/corpus_compare.py --train --domains pick cleanup
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import time
from pathlib import Path

os.environ.setdefault("HF_HUB_OFFLINE", "1")
REPO = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(REPO))

from nl2ltl_ros.domain import load_domain  # noqa: E402
from nl2ltl_ros.synthesis import SynthesisConfig, read_jsonl, synthesize, write_jsonl  # noqa: E402
from nl2ltl_ros.synthesis.stats import corpus_stats, vocabulary_overlap  # noqa: E402

DOMAINS = ("drone", "cleanup", "pick")
CORPORA = ("syn", "syn-aug", "rules")
LABELS = {"syn": "paper syn.jsonl (no augmentation)", "syn-aug": "paper syn-aug.jsonl (GPT-3)",
          "rules": "ours: synthesize --paraphraser rules"}
# Optimiser steps per domain, the same for every corpus: about what the paper's
# syn-aug gets in benchmarks/table1.py (drone 4, cleanup 15, pick 60 epochs at batch 32).
STEPS = {"drone": 740, "cleanup": 285, "pick": 120}


def corpus_path(args, domain: str, corpus: str) -> Path:
    if corpus in ("syn", "syn-aug"):
        return args.datasets / domain / f"{corpus}.jsonl"
    out = args.work_dir / "corpora" / f"{domain}-rules-seed{args.seed}-n{args.per_sentence}.jsonl"
    if not out.is_file() or args.resynthesize:
        rows, report = synthesize(load_domain(domain), SynthesisConfig(
            paraphraser="rules", per_sentence=args.per_sentence, seed=args.seed, noise=args.noise), progress=True)
        write_jsonl(rows, out)
        print(report.summary())
    return out


def intrinsic(args, domain: str) -> dict:
    golden = [r["natural"] for r in read_jsonl(args.datasets / domain / "golden-dev.jsonl")]
    out = {}
    for corpus in CORPORA:
        texts = [r["natural"] for r in read_jsonl(corpus_path(args, domain, corpus))]
        out[corpus] = {**corpus_stats(texts).to_dict(), "golden_dev_vocabulary": vocabulary_overlap(texts, golden)}
    out["golden-dev"] = corpus_stats(golden).to_dict()
    return out


def extrinsic(args, domain: str, corpus: str) -> dict:
    from nl2ltl_ros.translation import TrainConfig, evaluate_model, train

    train_file = corpus_path(args, domain, corpus)
    model_dir = args.work_dir / "models" / f"{domain}-{corpus}-{args.labels}-s{args.seed}"
    t0 = time.monotonic()
    res = train(TrainConfig(domain=domain, train_file=train_file, out_dir=model_dir, labels=args.labels,
                            max_steps=int(STEPS[domain] * args.step_scale), seed=args.seed,
                            learning_rate=args.lr, max_minutes=args.max_minutes))
    seconds = time.monotonic() - t0
    m = evaluate_model(model_dir, args.datasets / domain / "golden-dev.jsonl", decoding=args.decoding, top_k=5)
    return {"exact": m["exact"], "semantic": m["semantic"], "top_5": m["top_k_accuracy"], "n": m["n"],
            "train_rows": res.examples, "train_steps": res.steps, "train_seconds": round(seconds, 1),
            "train_status": str(getattr(res.status, "value", res.status)), "per_structure": m["per_structure"]}


def markdown(results: dict) -> str:
    lines = ["## Intrinsic (no training)", "",
             "| domain | corpus | rows | distinct sent. | distinct-1 | distinct-2 | distinct-3 | mean len | vocab | "
             "golden-dev types covered | golden-dev tokens covered |", "|---|---|---|---|---|---|---|---|---|---|---|"]
    for d, per in results["intrinsic"].items():
        for c in CORPORA + ("golden-dev",):
            s = per[c]
            ov = s.get("golden_dev_vocabulary", {})
            lines.append(f"| {d} | {c} | {s['rows']} | {s['distinct_sentences']} | {s['distinct_ngrams']['1']} | "
                         f"{s['distinct_ngrams']['2']} | {s['distinct_ngrams']['3']} | {s['length_mean']} | "
                         f"{s['vocabulary']} | {100 * ov.get('type_coverage', 1):.1f}% | "
                         f"{100 * ov.get('token_coverage', 1):.1f}% |")
    if results.get("extrinsic"):
        lines += ["", "## Exact match on golden-dev (embedded translator, raw labels, trie decoding, "
                  "same steps per domain)", "", "| corpus | " + " | ".join(DOMAINS) + " |",
                  "|---|" + "---|" * len(DOMAINS)]
        for c in CORPORA:
            cells = []
            for d in DOMAINS:
                r = results["extrinsic"].get(d, {}).get(c)
                cells.append(f"{100 * r['exact']:.1f} ({r['train_steps']} steps)" if r else "–")
            lines.append(f"| {LABELS[c]} | " + " | ".join(cells) + " |")
    lines += [""] + [f"- {n}" for n in results.get("notes", [])]
    lines += ["", f"Settings of the last run: {json.dumps(results['settings'])}"]
    return "\n".join(lines) + "\n"


def save(results: dict, out: Path) -> None:
    out.parent.mkdir(parents=True, exist_ok=True)
    out.with_suffix(".json").write_text(json.dumps(results, indent=2) + "\n")
    out.with_suffix(".md").write_text(markdown(results))


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--datasets", type=Path, default=Path(os.environ.get("NL2LTL_DATASETS", REPO.parent / "shared" / "datasets")))
    ap.add_argument("--domains", nargs="+", default=list(DOMAINS), choices=DOMAINS)
    ap.add_argument("--corpora", nargs="+", default=list(CORPORA), choices=CORPORA, help="which to train on")
    ap.add_argument("--train", action="store_true", help="also train and evaluate the translator (slow)")
    ap.add_argument("--work-dir", type=Path, default=Path.home() / ".cache" / "nl2ltl_ros" / "corpus_compare")
    ap.add_argument("--out", type=Path, default=REPO / "benchmarks" / "results" / "synthesis" / "corpus_compare")
    ap.add_argument("--per-sentence", type=int, default=10)
    ap.add_argument("--noise", type=float, default=0.1)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--resynthesize", action="store_true", help="rebuild our corpus even if cached")
    ap.add_argument("--labels", default="raw", choices=["raw", "canonical"])
    ap.add_argument("--decoding", default="trie", choices=["trie", "grammar", "none"])
    ap.add_argument("--lr", type=float, default=1.5e-4)
    ap.add_argument("--step-scale", type=float, default=1.0, help="multiply the per-domain step budget")
    ap.add_argument("--max-minutes", type=float, default=None, help="per-model training wall-clock cap")
    ap.add_argument("--note", action="append", default=[], help="a line for the results' notes (repeatable)")
    args = ap.parse_args()
    if not (args.datasets / "drone" / "canonical.json").is_file():
        print(f"error: datasets not found at {args.datasets}", file=sys.stderr)
        return 2

    previous = {}
    if args.out.with_suffix(".json").is_file():
        previous = json.loads(args.out.with_suffix(".json").read_text())
    results = {"intrinsic": previous.get("intrinsic", {}), "extrinsic": previous.get("extrinsic", {}),
               "notes": previous.get("notes", []) + args.note,
               "settings": {k: str(v) for k, v in vars(args).items()
                            if k not in ("datasets", "work_dir", "out", "note")}}
    for d in args.domains:
        results["intrinsic"][d] = intrinsic(args, d)
        save(results, args.out)
    if args.train:
        for d in args.domains:
            for c in args.corpora:
                print(f"== train + evaluate: {d} / {c}", flush=True)
                results["extrinsic"].setdefault(d, {})[c] = extrinsic(args, d, c)
                save(results, args.out)
                r = results["extrinsic"][d][c]
                print(f"   exact {100 * r['exact']:.1f}%  ({r['train_rows']} rows, {r['train_steps']} steps, "
                      f"{r['train_seconds']} s)", flush=True)
    print(markdown(results))
    return 0


if __name__ == "__main__":
    sys.exit(main())
