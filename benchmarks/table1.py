"""Reproduce Table I of Pan, Chou & Berenson (ICRA 2023) with the embedded CPU model.

For each domain: train on the paper's synthetic corpus (syn-aug) with raw and
canonical labels, evaluate on golden-dev with trie decoding, and run the
ablations (no constrained decoding; no augmentation = syn.jsonl) and, with
``--stages golden``, the golden regime (k-fold on golden-dev, grouped so no
utterance is in both train and test).  Results are written after every job to
benchmarks/results/translator/table1.{json,md}; trained models are cached under
--models-dir and reused when their training data and settings match.

    python benchmarks/table1.py                       # synthetic + ablations, all domains
    python benchmarks/table1.py --stages golden --folds 3 --domains pick cleanup
    python benchmarks/table1.py --stages ours         # our own synthetic corpus (rules paraphraser)
    python benchmarks/table1.py --stages golden-warm --out benchmarks/results/translator/table1_golden_warm

``golden-warm`` is the golden regime for a user with a small labelled set: per fold, the ``ours``
model (synthetic only, from --warm-from) is trained further (``train --init-from``, its defaults)
on the other folds and scored on the held-out one; same grouped folds as ``golden``.

``ours`` trains on the corpus that ``nl2ltl-ros synthesize`` (rules paraphraser,
10 paraphrases per sentence, seed 0) writes; it is cached under --models-dir.
No golden data is used to train any synthetic row.

Note: the paper evaluates on the full golden sets; golden-dev is a fixed ~20%
sample of them, so numbers are comparable but not identical in sample.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import sys
from pathlib import Path

os.environ.setdefault("HF_HUB_OFFLINE", "1")
REPO = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(REPO))

from nl2ltl_ros.translation import TrainConfig, evaluate_model, train  # noqa: E402
from nl2ltl_ros.translation.manifest import Manifest, file_sha256  # noqa: E402
from table1_golden import golden_kfold  # noqa: E402

DOMAINS = ("drone", "cleanup", "pick")
# Paper Table I (BART-large), exact match %, drone / cleanup / pick.
PAPER = {
    "golden-raw": (90.78, 97.84, 95.97), "golden-canonical": (90.56, 97.81, 95.70),
    "golden-warm-raw": (90.78, 97.84, 95.97), "golden-warm-canonical": (90.56, 97.81, 95.70),
    "syn-aug-raw-trie": (69.39, 78.00, 81.45), "syn-aug-raw-trie-nonorm": (69.39, 78.00, 81.45),
    "syn-aug-canonical-trie": (68.99, 77.90, 78.23),
    "syn-aug-raw-none": (68.23, 76.26, 81.05), "syn-aug-canonical-none": (67.45, 72.06, 69.49),
    "syn-raw-trie": (29.43, 52.51, 80.38), "syn-canonical-trie": (39.21, 53.16, 67.88),
}
# Our corpus against the paper's synthetic-only figures (its GPT-3 corpus): the same question, one
# synthetic pipeline against the other.
PAPER.update({"ours-raw-trie": PAPER["syn-aug-raw-trie"], "ours-equal-raw-trie": PAPER["syn-aug-raw-trie"], "ours-canonical-trie": PAPER["syn-aug-canonical-trie"],
              "ours-raw-none": PAPER["syn-aug-raw-none"], "ours-canonical-none": PAPER["syn-aug-canonical-none"]})
ROW_NAMES = {
    "golden-raw": "FT-Raw, golden k-fold", "golden-canonical": "FT-Canonical, golden k-fold",
    "golden-warm-raw": "FT-Raw, our corpus model, then golden k-fold (warm start)",
    "golden-warm-canonical": "FT-Canonical, our corpus model, then golden k-fold (warm start)",
    "ours-raw-trie": "FT-Raw, our synthetic corpus", "ours-canonical-trie": "FT-Canonical, our synthetic corpus",
    "ours-raw-none": "FT-Raw, our corpus, NoConstrainedDecoding",
    "ours-canonical-none": "FT-Canonical, our corpus, NoConstrainedDecoding",
    "ours-equal-raw-trie": "FT-Raw, our corpus, syn-aug's step budget",
    "ours-equal-canonical-trie": "FT-Canonical, our corpus, syn-aug's step budget",
    "union-raw-trie": "FT-Raw, our corpus + paper syn-aug", "union-canonical-trie": "FT-Canonical, our corpus + paper syn-aug",
    "syn-aug-raw-trie": "FT-Raw, synthetic", "syn-aug-raw-trie-nonorm": "FT-Raw, synthetic, no number-word normalisation",
    "syn-aug-canonical-trie": "FT-Canonical, synthetic",
    "syn-aug-raw-grammar": "FT-Raw, synthetic, grammar decoding",
    "syn-aug-canonical-grammar": "FT-Canonical, synthetic, grammar decoding",
    "syn-aug-raw-none": "FT-Raw-NoConstrainedDecoding", "syn-aug-canonical-none": "FT-Canonical-NoConstrainedDecoding",
    "syn-raw-trie": "FT-Raw, synthetic, no augmentation", "syn-canonical-trie": "FT-Canonical, synthetic, no augmentation",
}
# Every model is trained by ``train``'s defaults (its own budget: a validation split of the training
# corpus, best checkpoint, early stopping); --max-steps overrides for an experiment.


def our_corpus(args, domain: str) -> Path:
    """The rules-paraphraser corpus of ``domain`` (synthesised once, then cached)."""
    from nl2ltl_ros.domain import load_domain
    from nl2ltl_ros.synthesis import SynthesisConfig, synthesize, write_jsonl

    out = Path(args.models_dir) / "corpora" / f"{domain}-rules-seed{args.seed}-n10.jsonl"
    if not out.is_file():
        rows, report = synthesize(load_domain(domain), SynthesisConfig(paraphraser="rules", per_sentence=10,
                                                                       seed=args.seed), progress=True)
        out.parent.mkdir(parents=True, exist_ok=True)
        write_jsonl(rows, out)
        print(report.summary())
    return out


# TrainConfig fields that decide a cached model is still the one these settings would train
_TRAIN_KEYS = ("max_steps", "epochs", "learning_rate", "validation_fraction", "max_validation_rows", "patience",
               "freeze_embeddings", "normalize_numbers", "batch_size", "seed", "decoder_layers", "length_buckets",
               "average_weights", "loss_tiebreak", "label_smoothing", "token_dropout", "average_horizon")


_WARM_KEYS = ("init_from", "warm_steps_scale", "warm_lr_scale")  # compared for warm starts only (older caches lack them)


def trained(args, domain, corpus, labels, train_file, tag=None, max_steps=None, init_from=None):
    out = Path(args.models_dir) / f"{domain}-{tag or corpus}-{labels}"
    cfg = TrainConfig(domain=domain, train_file=train_file, out_dir=out, labels=labels,
                      max_steps=max_steps or args.max_steps, seed=args.seed, max_minutes=args.max_minutes,
                      num_threads=args.threads, init_from=init_from)
    want = {k: str(getattr(cfg, k)) for k in _TRAIN_KEYS + (_WARM_KEYS if init_from else ())}
    try:
        m = Manifest.read(out)
        c = m.training["config"]
        if m.data.get("sha256") == file_sha256(train_file) and all(c.get(k) == v for k, v in want.items()):
            return out, m.training
    except Exception:  # noqa: BLE001 - absent or stale: retrain
        pass
    return out, train(cfg).manifest.training


def union_corpus(args, domain: str) -> Path:
    """Our corpus and the paper's syn-aug in one file: two synthetic pipelines, still no golden data."""
    out = Path(args.models_dir) / "corpora" / f"{domain}-union-seed{args.seed}.jsonl"
    if not out.is_file():
        parts = [our_corpus(args, domain), args.datasets / domain / "syn-aug.jsonl"]
        out.write_text("".join(p.read_text().rstrip("\n") + "\n" for p in parts))
    return out


def _strict(x):
    """NaN (a metric that a regime does not produce, e.g. golden top-k) as JSON null."""
    if isinstance(x, float) and math.isnan(x):
        return None
    if isinstance(x, dict):
        return {k: _strict(v) for k, v in x.items()}
    if isinstance(x, list):
        return [_strict(v) for v in x]
    return x


def _pct(x) -> str:
    return "–" if x is None or (isinstance(x, float) and math.isnan(x)) else f"{100 * x:.1f}%"


def save(results, path):
    path.parent.mkdir(parents=True, exist_ok=True)
    (path.with_suffix(".json")).write_text(json.dumps(_strict(results), indent=2, allow_nan=False) + "\n")
    lines = ["| row | train | drone exact / semantic | cleanup exact / semantic | pick exact / semantic "
             "| paper drone | paper cleanup | paper pick |", "|---|---|---|---|---|---|---|---|"]
    for key, name in ROW_NAMES.items():
        got = [results["rows"].get(key, {}).get(d) for d in DOMAINS]
        if all(g is None for g in got):
            continue
        paper = PAPER.get(key, ("–",) * 3)
        cells = [f"{100 * g['exact']:.1f} / {100 * g['semantic']:.1f}" if g else "–" for g in got]
        train_on = "ours, then golden-dev k-fold" if key.startswith("golden-warm") else \
            "golden-dev k-fold" if key.startswith("golden") else key.split("-raw")[0].split("-canonical")[0]
        train_on = {"ours": "ours (rules)", "ours-equal": "ours (rules)", "union": "ours + syn-aug"}.get(train_on, train_on)
        lines.append(f"| {name} | {train_on} | " + " | ".join(cells) + " | " + " | ".join(str(p) for p in paper) + " |")
    lines += ["", "Exact / Spot-semantic match % on golden-dev (paper: exact, full golden set, BART-large on GPU). "
              "The paper columns of the 'our corpus' rows repeat its synthetic-only figures (GPT-3 corpus). "
              "Every model trained by `train`'s defaults. Training per model:", ""]
    for key, per in results["rows"].items():
        for d, g in per.items():
            lines.append(f"- {key} / {d}: semantic {_pct(g['semantic'])}, top-5 {_pct(g['top_k_accuracy'])}, "
                         f"train {g.get('train_seconds') or 0:.0f} s, {g.get('train_steps', '?')} steps "
                         f"(best {g.get('best_step', '?')}), "
                         f"eval {g['ms_per_command']} ms/cmd (batched)")
            lines += [f"  - fold {f['fold']}: exact {_pct(f['exact'])}, semantic {_pct(f['semantic'])}, n {f['n']}, "
                      f"{f['steps']} steps (best {f['best_step']}), {f['seconds']} s, load {f['load_average'][0]:.1f}"
                      for f in g.get("per_fold") or ()]
    path.with_suffix(".md").write_text("\n".join(lines) + "\n")
    plot(results, path.with_suffix(".png"))


def plot(results, png):
    """Grouped bars: ours vs the paper, one panel per domain."""
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        return
    keys = [k for k in ROW_NAMES if k in results["rows"]]
    if not keys:
        return
    fig, axes = plt.subplots(1, 3, figsize=(15, 0.45 * len(keys) + 2), sharey=True)
    for ax, d in zip(axes, DOMAINS):
        ys = range(len(keys))
        ours = [100 * results["rows"][k].get(d, {}).get("exact", float("nan")) for k in keys]
        paper = [PAPER.get(k, (float("nan"),) * 3)[DOMAINS.index(d)] for k in keys]
        ax.barh([y + 0.2 for y in ys], ours, height=0.4, label="ours (MiniLM, CPU)")
        ax.barh([y - 0.2 for y in ys], paper, height=0.4, label="paper (BART-large)", alpha=0.6)
        ax.set_title(d)
        ax.set_xlim(0, 100)
        ax.set_xlabel("exact match % on golden-dev")
    axes[0].set_yticks(list(range(len(keys))))
    axes[0].set_yticklabels([ROW_NAMES[k] for k in keys], fontsize=8)
    axes[0].invert_yaxis()
    axes[-1].legend(loc="lower right", fontsize=8)
    fig.tight_layout()
    fig.savefig(png, dpi=110)
    plt.close(fig)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--datasets", type=Path, default=REPO.parent / "shared" / "datasets")
    ap.add_argument("--domains", nargs="+", default=list(DOMAINS), choices=DOMAINS)
    ap.add_argument("--stages", nargs="+", default=["synthetic", "ablations"], choices=["synthetic", "ablations", "golden", "golden-warm", "ours", "ours-equal", "union"])
    ap.add_argument("--warm-from", type=Path, default=None,
                    help="golden-warm: folder with the synthetic-only models DOMAIN-ours-LABELS to start from "
                         "(default --models-dir; trained there by the ours stage's settings when missing)")
    ap.add_argument("--labels", nargs="+", default=["raw", "canonical"])
    ap.add_argument("--models-dir", type=Path, default=Path.home() / ".cache" / "nl2ltl_ros" / "table1")
    ap.add_argument("--out", type=Path, default=REPO / "benchmarks" / "results" / "translator" / "table1")
    ap.add_argument("--folds", type=int, default=5)
    ap.add_argument("--max-steps", type=int, default=None,
                    help="step ceiling for every model (default: train's own budget from the corpus size)")
    ap.add_argument("--max-minutes", type=float, default=None, help="per-model training budget")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--threads", type=int, default=1, help="torch threads (1: robust when other jobs share the CPU)")
    ap.add_argument("--merge", type=Path, nargs="+", default=None,
                    help="only merge the rows of these results files (runs made in parallel with other --out "
                         "paths) into --out, then rewrite its table and plot")
    args = ap.parse_args()
    import torch

    torch.set_num_threads(args.threads)

    results = {"rows": {}, "settings": {k: str(v) for k, v in vars(args).items()}}
    if args.out.with_suffix(".json").is_file():  # keep rows of earlier runs (other stages/domains)
        results["rows"] = json.loads(args.out.with_suffix(".json").read_text()).get("rows", {})

    if args.merge:
        for f in args.merge:
            for key, per in json.loads(f.read_text()).get("rows", {}).items():
                results["rows"].setdefault(key, {}).update(per)
        save(results, args.out)
        print(args.out.with_suffix(".md").read_text())
        return 0

    def record(key, domain, m, training):
        m = {k: v for k, v in m.items()}
        m["train_seconds"], m["train_steps"] = training.get("seconds"), training.get("steps")
        m["best_step"], m["train_status"] = training.get("best_step"), training.get("status")
        m["load_average"] = os.getloadavg()
        results["rows"].setdefault(key, {})[domain] = m
        save(results, args.out)
        print(f"{key:28s} {domain:8s} exact {100 * m['exact']:.2f}%  (paper {PAPER.get(key, ('-',) * 3)[DOMAINS.index(domain)]})", flush=True)

    for domain in args.domains:
        data = args.datasets / domain
        dev = data / "golden-dev.jsonl"
        for labels in args.labels:
            if "synthetic" in args.stages or "ablations" in args.stages:
                model, tinfo = trained(args, domain, "syn-aug", labels, data / "syn-aug.jsonl")
                modes = (["trie"] if "synthetic" in args.stages else []) + (["none", "grammar"] if "ablations" in args.stages else [])
                for mode in modes:
                    record(f"syn-aug-{labels}-{mode}", domain, evaluate_model(model, dev, decoding=mode), tinfo)
            if "ablations" in args.stages:
                model, tinfo = trained(args, domain, "syn", labels, data / "syn.jsonl")
                record(f"syn-{labels}-trie", domain, evaluate_model(model, dev, decoding="trie"), tinfo)
            if "ours" in args.stages:
                model, tinfo = trained(args, domain, "ours", labels, our_corpus(args, domain))
                for mode in ("trie", "none"):
                    record(f"ours-{labels}-{mode}", domain, evaluate_model(model, dev, decoding=mode), tinfo)
            if "ours-equal" in args.stages:  # our corpus at the steps the syn-aug model took (same compute)
                _, syn_aug = trained(args, domain, "syn-aug", labels, data / "syn-aug.jsonl")
                model, tinfo = trained(args, domain, "ours-equal", labels, our_corpus(args, domain),
                                       max_steps=syn_aug["steps"])
                record(f"ours-equal-{labels}-trie", domain, evaluate_model(model, dev, decoding="trie"), tinfo)
            if "union" in args.stages:
                model, tinfo = trained(args, domain, "union", labels, union_corpus(args, domain))
                record(f"union-{labels}-trie", domain, evaluate_model(model, dev, decoding="trie"), tinfo)
            if "golden" in args.stages:
                pooled, tinfo = golden_kfold(args, domain, labels, dev, "golden", trained)
                record(f"golden-{labels}", domain, pooled, tinfo)
            if "golden-warm" in args.stages:
                start = Path(args.warm_from or args.models_dir) / f"{domain}-ours-{labels}"
                if not (start / "nl2ltl_manifest.json").is_file():
                    if args.warm_from:
                        raise SystemExit(f"golden-warm: no model {start} (train it with --stages ours)")
                    start, _ = trained(args, domain, "ours", labels, our_corpus(args, domain))
                pooled, tinfo = golden_kfold(args, domain, labels, dev, "golden-warm", trained, init_from=start)
                record(f"golden-warm-{labels}", domain, pooled, tinfo)
    return 0


if __name__ == "__main__":
    sys.exit(main())
