"""Accuracy of a trained translator on a labelled JSON Lines file.

* exact    — the parsed output equals the gold formula as an AST;
* semantic — Spot says the two are equivalent (catches e.g. reordered ``&``);
* top-k    — the gold formula is among the first k candidates, up to the order of ``&`` / ``|``
  operands (the translator pools such orders into one candidate, :func:`~..ltl.ast.ac_key`);
plus a per-structure breakdown and the most frequent confusions.
"""

from __future__ import annotations

import time
from collections import Counter, defaultdict
from pathlib import Path
from typing import Optional

from ..ltl.ast import ac_key
from ..ltl.spot_bridge import equivalent
from .config import TranslatorConfig
from .data import load_examples
from .translator import Translator


def evaluate_model(model_dir, data_file, decoding: str = "trie", top_k: int = 5, beam_size: Optional[int] = None,
                   batch_size: int = 32, limit: Optional[int] = None, progress: bool = True,
                   translator: Optional[Translator] = None, num_threads: Optional[int] = 1) -> dict:
    """Metrics as a JSON-ready dict (fractions in [0, 1])."""
    from tqdm import tqdm

    beam = beam_size or max(top_k, 1)
    tr = translator or Translator.load(model_dir, TranslatorConfig(decoding=decoding, top_k=top_k, beam_size=beam,
                                                                   num_threads=num_threads, batch_size=batch_size))
    dom = tr.domain
    examples = load_examples(Path(data_file), dom)[: limit or None]
    exact = semantic = topk = parsed = 0
    per = defaultdict(lambda: [0, 0])
    confusions: Counter = Counter()
    equiv_cache: dict = {}
    t0 = time.perf_counter()
    bar = tqdm(total=len(examples), desc=f"evaluate {dom.name}/{decoding}", unit="cmd", disable=not progress)
    block = 8 * batch_size  # translate_batch sorts each block by length: little padding, a live progress bar
    for lo in range(0, len(examples), block):
        chunk = examples[lo : lo + block]
        for ex, r in zip(chunk, tr.translate_batch([e.natural for e in chunk], batch_size=batch_size)):
            s = dom.structure_of(ex.formula)
            row = per[s.name if s else "(outside the formula set)"]
            row[0] += 1
            gold_txt, gold_key = dom.print(ex.formula, "raw"), ac_key(ex.formula)
            if r.formula is not None:
                parsed += 1
            hit = r.formula == ex.formula
            if hit:
                exact += 1
                row[1] += 1
                semantic += 1
            elif r.formula is not None:
                key = (r.formula, ex.formula)
                if key not in equiv_cache:
                    equiv_cache[key] = equivalent(r.formula, ex.formula)
                semantic += equiv_cache[key]
            if not hit:
                confusions[(gold_txt, r.raw if r.formula is not None else f"<error: {r.error[:60]}>")] += 1
            if any(c.formula is not None and ac_key(c.formula) == gold_key for c in r.candidates[:top_k]):
                topk += 1
        bar.update(len(chunk))
    bar.close()
    n = len(examples)
    seconds = time.perf_counter() - t0
    return {
        "model": str(model_dir), "data": str(data_file), "domain": dom.name, "labels": tr.syntax,
        "decoding": decoding, "beam_size": beam, "top_k": top_k, "n": n,
        "exact": exact / n, "semantic": semantic / n, f"top_{top_k}": topk / n, "top_k_accuracy": topk / n,
        "parse_rate": parsed / n, "seconds": round(seconds, 2), "ms_per_command": round(1000 * seconds / n, 2),
        "per_structure": {k: {"n": v[0], "exact": v[1] / v[0]} for k, v in sorted(per.items())},
        "confusions": [{"gold": g, "predicted": p, "count": c} for (g, p), c in confusions.most_common(10)],
    }


def metrics_markdown(m: dict) -> str:
    lines = [f"**{m['domain']}** — {m['n']} commands, labels {m['labels']}, decoding {m['decoding']}, beam {m['beam_size']}", "",
             "| metric | value |", "|---|---|"]
    for k in ("exact", "semantic", "top_k_accuracy", "parse_rate"):
        lines.append(f"| {k.replace('top_k_accuracy', 'top-' + str(m['top_k']))} | {100 * m[k]:.2f}% |")
    lines += ["", "| structure | n | exact |", "|---|---|---|"]
    lines += [f"| {k} | {v['n']} | {100 * v['exact']:.1f}% |" for k, v in m["per_structure"].items()]
    if m["confusions"]:
        lines += ["", "| gold | predicted | count |", "|---|---|---|"]
        lines += [f"| `{c['gold']}` | `{c['predicted']}` | {c['count']} |" for c in m["confusions"]]
    return "\n".join(lines) + "\n"
