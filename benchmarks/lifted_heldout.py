"""Held-out-domain evaluation of the lifted translator (issue 14).

For each held-out domain H of drone / cleanup / pick: train a lifted model with
``train_lifted`` on the other two domains' files and the pattern library (no data
of H, no golden data at all), then translate H's golden-dev through the lifted
model with ``--domain H`` and score exact (AST) and semantic (Spot) match.  Every
model is also scored on our own office domain (``config/domains/office.yaml``,
hand-written ``benchmarks/data/office_test.jsonl``), which no model has seen.

    .venv/bin/python benchmarks/lifted_heldout.py [--heldout cleanup drone pick] [--work DIR] [--reuse]

Writes ``benchmarks/results/lifted/heldout.{json,md}``.  One training at a time, one torch thread.
"""

from __future__ import annotations

import argparse
import inspect
import json
import os
import time
from collections import Counter
from pathlib import Path

from nl2ltl_ros.translation import TranslatorConfig
from nl2ltl_ros.translation.evaluation import evaluate_model
from nl2ltl_ros.cli.lifted_train import LIFTED_MAX_STEPS  # train --lifted's default
from nl2ltl_ros.translation.lifted_model import LiftedTranslator, train_lifted

DOMAINS = ("drone", "cleanup", "pick")
DEFAULT_PER_PATTERN = inspect.signature(train_lifted).parameters["per_pattern"].default
REPO = Path(__file__).resolve().parents[1]
DATASETS = Path(os.environ.get("NL2LTL_DATASETS", REPO.parent / "shared" / "datasets"))
OFFICE = REPO / "benchmarks" / "data" / "office_test.jsonl"
OUT = REPO / "benchmarks" / "results" / "lifted"
# Table I of README.md (first bold row: per-domain models on our corpus, `train` defaults) and the
# paper's BART-large syn-aug figures
PER_DOMAIN = {"drone": 83.3, "cleanup": 87.7, "pick": 78.5}
PER_DOMAIN_SEMANTIC = {"drone": 83.3, "cleanup": 91.5, "pick": 78.5}
PAPER = {"drone": 69.39, "cleanup": 78.00, "pick": 81.45}


class Recording:
    """A translator that counts the statuses of its answers (ok / clarify / error)."""

    def __init__(self, tr):
        self.tr, self.domain, self.syntax, self.statuses = tr, tr.domain, tr.syntax, Counter()

    def translate_batch(self, texts, batch_size=None):
        results = self.tr.translate_batch(texts, batch_size)
        self.statuses.update(r.status.value for r in results)
        return results


def score(model_dir: Path, data: Path, domain: str, domain_structures: bool = True) -> dict:
    tr = Recording(LiftedTranslator.load(model_dir, TranslatorConfig(num_threads=1), domain,
                                         domain_structures=domain_structures))
    m = evaluate_model(model_dir, data, translator=tr, progress=False)
    m["statuses"] = dict(tr.statuses)
    return m


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--heldout", nargs="+", default=list(DOMAINS), choices=DOMAINS)
    ap.add_argument("--work", type=Path, default=Path("/tmp/nl2ltl_lifted_heldout"))
    ap.add_argument("--reuse", action="store_true", help="reuse a model already trained under --work")
    ap.add_argument("--max-steps", type=int, default=LIFTED_MAX_STEPS)
    ap.add_argument("--max-minutes", type=float, default=None)
    ap.add_argument("--train-only", action="store_true", help="train the models, score nothing")
    ap.add_argument("--per-pattern", type=int, default=None,
                    help="generic formulas per library pattern (default: train_lifted's); results keyed '<held>@<n>'")
    args = ap.parse_args()
    OUT.mkdir(parents=True, exist_ok=True)
    path = OUT / "heldout.json"
    results = json.loads(path.read_text()) if path.is_file() else {}
    for held in args.heldout:
        sources = [d for d in DOMAINS if d != held]
        key = f"{held}@{args.per_pattern or DEFAULT_PER_PATTERN}"
        model = args.work / f"lifted-without-{key}"
        extra = {} if args.per_pattern is None else {"per_pattern": args.per_pattern}
        t0 = time.time()
        trained_now = not (args.reuse and (model / "nl2ltl_manifest.json").is_file())
        if trained_now:
            train_lifted(sources, model, num_threads=1, max_steps=args.max_steps, max_minutes=args.max_minutes,
                         progress=True, **extra)
        if args.train_only:
            continue
        manifest = json.loads((model / "nl2ltl_manifest.json").read_text())
        # the load while it trained: measured now only if it trained now (--reuse keeps the recorded one)
        load = os.getloadavg() if trained_now else results.get(key, {}).get("load_average", os.getloadavg())
        row = {"sources": sources, "train_seconds": manifest["training"]["seconds"],
               "steps": manifest["training"]["steps"], "best_step": manifest["training"]["best_step"],
               "corpus_rows": manifest["data"]["rows"], "load_average": [round(x, 2) for x in load],
               "heldout": score(model, DATASETS / held / "golden-dev.jsonl", held),
               # the same model answering with the whole pattern library, not the domain's structures
               "heldout_library_only": score(model, DATASETS / held / "golden-dev.jsonl", held, False),
               "office": score(model, OFFICE, "office"), "wall_seconds": round(time.time() - t0, 1)}
        results[key] = row
        path.write_text(json.dumps(results, indent=2) + "\n")
        print(f"held out {key}: exact {100 * row['heldout']['exact']:.1f} semantic "
              f"{100 * row['heldout']['semantic']:.1f}; office exact {100 * row['office']['exact']:.1f} "
              f"(load {load[0]:.2f})", flush=True)
    if not args.train_only:
        (OUT / "heldout.md").write_text(markdown(results))


def markdown(results: dict) -> str:
    lines = ["Lifted translator, held-out domain: exact / semantic match % on golden-dev; the lifted model",
             "never saw the held-out domain's data or any golden data. Office: 50 hand-written commands.", "",
             "| held-out domain | trained on | lifted exact | lifted semantic | clarify / error | library-only exact |"
             " office exact / semantic | per-domain model (Table I, train defaults) exact / semantic | paper BART-large |",
             "|---|---|---|---|---|---|---|---|---|"]
    for key in sorted(results, key=lambda k: (DOMAINS.index(k.split("@")[0]), k)):
        held, r = key.split("@")[0], results[key]
        h, o = r["heldout"], r["office"]
        st = h.get("statuses", {})
        lines.append(f"| {key} | {' + '.join(r['sources'])} + library | **{100 * h['exact']:.1f}** | "
                     f"{100 * h['semantic']:.1f} | {st.get('clarify', 0)} / {st.get('error', 0)} of {h['n']} | "
                     f"{100 * r['heldout_library_only']['exact']:.1f} | "
                     f"{100 * o['exact']:.1f} / {100 * o['semantic']:.1f} | "
                     f"{PER_DOMAIN[held]} / {PER_DOMAIN_SEMANTIC[held]} | {PAPER[held]} |")
    lines += ["", "Training: " + "; ".join(
        f"without {k}: {v['steps']} steps (best {v['best_step']}), {v['train_seconds']:.0f} s, "
        f"{v['corpus_rows']} lifted rows, load average {v['load_average'][0]}" for k, v in results.items()), ""]
    for held, r in results.items():
        lines += [f"Most frequent confusions, {held}:", "", "| gold | predicted | count |", "|---|---|---|"]
        lines += [f"| `{c['gold']}` | `{c['predicted']}` | {c['count']} |" for c in r["heldout"]["confusions"][:6]]
        lines.append("")
    return "\n".join(lines)


if __name__ == "__main__":
    main()
