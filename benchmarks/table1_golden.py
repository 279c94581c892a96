"""The golden regime of benchmarks/table1.py: k-fold on golden-dev, folds grouped by utterance.

``golden`` trains each fold's model from the base model; ``golden-warm`` from a synthetic-only
model (``train --init-from``), the case of a user with a small labelled set.
"""

from __future__ import annotations

import json
import os
import random
from pathlib import Path

from nl2ltl_ros.translation import evaluate_model


def golden_folds(rows, k, seed):
    """Folds of golden rows grouped by utterance (lowercased, whitespace-normalised)."""
    groups: dict = {}
    for r in rows:
        groups.setdefault(" ".join(r["natural"].lower().split()), []).append(r)
    keys = sorted(groups)
    random.Random(seed).shuffle(keys)
    folds = [[] for _ in range(k)]
    for key in sorted(keys, key=lambda x: -len(groups[x])):  # largest groups first, to balance
        min(folds, key=len).extend(groups[key])
    return folds


def golden_kfold(args, domain, labels, dev, tag, trained, init_from=None):
    """(pooled metrics, training totals) of k-fold on golden-dev: train on k-1 folds (from the base
    model, or from ``init_from``: a warm start), score the held-out fold; per-fold figures included."""
    rows = [json.loads(x) for x in dev.read_text().splitlines() if x.strip()]
    folds = golden_folds(rows, args.folds, args.seed)
    tmp = Path(args.models_dir) / "folds"
    tmp.mkdir(parents=True, exist_ok=True)
    hits = n = sem = 0
    secs = steps = 0
    per_fold = []
    for i, test in enumerate(folds):
        tr_file, te_file = tmp / f"{domain}-train-{i}.jsonl", tmp / f"{domain}-test-{i}.jsonl"
        tr_file.write_text("".join(json.dumps(r) + "\n" for j, f in enumerate(folds) if j != i for r in f))
        te_file.write_text("".join(json.dumps(r) + "\n" for r in test))
        model, tinfo = trained(args, domain, tag, labels, tr_file, tag=f"{tag.replace('-', '')}{i}of{args.folds}",
                               init_from=init_from)
        m = evaluate_model(model, te_file, decoding="trie")
        hits += m["exact"] * m["n"]
        sem += m["semantic"] * m["n"]
        n += m["n"]
        secs += tinfo.get("seconds") or 0
        steps += tinfo.get("steps") or 0
        per_fold.append({"fold": i, "exact": m["exact"], "semantic": m["semantic"], "n": m["n"],
                         "steps": tinfo.get("steps"), "best_step": tinfo.get("best_step"),
                         "seconds": tinfo.get("seconds"), "load_average": os.getloadavg()})
        print(f"{tag} {domain} fold {i}: exact {100 * m['exact']:.1f}% semantic {100 * m['semantic']:.1f}% "
              f"(n {m['n']}, {tinfo.get('steps')} steps, {tinfo.get('seconds')} s, load {os.getloadavg()[0]:.1f})",
              flush=True)
    pooled = {"exact": hits / n, "semantic": sem / n, "top_k_accuracy": float("nan"), "n": n,
              "folds": args.folds, "ms_per_command": m["ms_per_command"], "per_fold": per_fold,
              "init_from": str(init_from) if init_from else None}
    return pooled, {"seconds": secs, "steps": steps}
