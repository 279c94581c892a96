"""Does the confidence mean something?  Reliability, ECE and risk-coverage on golden-dev.

For each domain's model (default: Table I's ``<domain>-ours-raw``, trained by
``train``'s defaults) the golden-dev commands are translated with the default
decoding (trie, beam 5), and each answer's confidence is taken twice: raw
(temperature 1) and calibrated (the temperature that ``train`` fitted on its
validation split, saved in the manifest).  Reported per domain:

* ECE (10 equal-width bins) and a reliability diagram;
* the risk-coverage curve, and accuracy at 90% coverage (the 90% most confident);
* what the target-error threshold gives on golden-dev: for targets of 5% and
  10% error (set on the synthetic validation split), the error and coverage
  measured on real commands;
* the share of errors that have confidence > 0.9;
* ``limits``: what keeps accuracy at 90% coverage below the model's ceiling (accuracy / 0.9):
  errors with confidence > 0.9 that Spot finds equivalent to the gold formula (exact match counts
  them wrong), golden-dev rows whose command text occurs with two or more gold formulas (no
  translator gets them all), and accuracy at 90% coverage scored by Spot equivalence and without
  those rows;
* ``cross-fit``: what a user with a small labelled set gets from
  ``evaluate --calibrate``: golden-dev split in two halves by utterance, the
  temperature and the target-error table fitted on one half and measured on the
  other, both ways, pooled.

    python benchmarks/calibration.py [--models-dir DIR] [--domains drone cleanup pick]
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

from nl2ltl_ros.translation import Translator, TranslatorConfig  # noqa: E402
from nl2ltl_ros.translation.calibration import (  # noqa: E402
    calibrate, confidence, expected_calibration_error, risk_coverage, threshold_for_error_rate,
)
from nl2ltl_ros.ltl.spot_bridge import equivalent  # noqa: E402
from nl2ltl_ros.translation.data import load_examples  # noqa: E402

DOMAINS = ("drone", "cleanup", "pick")
TARGETS = (0.05, 0.10)


def accuracy_at_coverage(conf, right, coverage: float) -> float:
    order = sorted(range(len(conf)), key=lambda i: -conf[i])
    keep = order[: max(1, math.ceil(coverage * len(order)))]
    return sum(right[i] for i in keep) / len(keep)


def reliability(conf, right, bins: int = 10) -> list[dict]:
    out = []
    for b in range(bins):
        lo, hi = b / bins, (b + 1) / bins
        idx = [i for i, c in enumerate(conf) if lo < c <= hi or (b == 0 and c == 0.0)]
        if idx:
            out.append({"lo": lo, "hi": hi, "n": len(idx), "confidence": sum(conf[i] for i in idx) / len(idx),
                        "accuracy": sum(right[i] for i in idx) / len(idx)})
    return out


def measure(model_dir: Path, data: Path) -> dict:
    tr = Translator.load(model_dir, TranslatorConfig(calibrated=False))
    examples = load_examples(data, tr.domain)
    results = tr.translate_batch([e.natural for e in examples])
    cal = tr.manifest.calibration or {}
    t = float(cal.get("temperature", 1.0))
    right = [r.formula == e.formula for r, e in zip(results, examples)]
    scores = [[c.score for c in r.candidates] or [0.0] for r in results]
    out = {"model": model_dir.name, "n": len(examples), "accuracy": sum(right) / len(right), "temperature": t,
           "validation": {k: cal.get(k) for k in ("n", "accuracy", "ece_before", "ece_after")}}
    for name, temp in (("raw", 1.0), ("calibrated", t)):
        conf = [confidence(s, temp) for s in scores]
        errors = [c for c, ok in zip(conf, right) if not ok]
        per = {"ece": expected_calibration_error(conf, right), "reliability": reliability(conf, right),
               "acc_at_90_coverage": accuracy_at_coverage(conf, right, 0.9),
               "errors_above_0.9": sum(c > 0.9 for c in errors) / max(1, len(errors)),
               "risk_coverage": [[round(a, 5), round(b, 4), round(c, 4)] for a, b, c in risk_coverage(conf, right)]}
        if name == "calibrated" and cal.get("risk_coverage"):
            per["targets"] = {}
            for target in TARGETS:  # threshold set on the validation split, measured on golden-dev
                th = threshold_for_error_rate(cal["risk_coverage"], target)
                acc = [ok for c, ok in zip(conf, right) if c >= th]
                per["targets"][str(target)] = {"threshold": th, "coverage": len(acc) / len(conf),
                                               "error": 1 - sum(acc) / len(acc) if acc else None}
        out[name] = per
    out["cross-fit"] = cross_fit(examples, scores, right)
    out["limits"] = limits(examples, results, right, [confidence(s, t) for s in scores])
    return out


def limits(examples, results, right, conf) -> dict:
    """Errors that no ranking of the confidence can drop: Spot-equivalent answers, commands whose
    text has several gold formulas in golden-dev."""
    from collections import Counter, defaultdict

    text = [" ".join(e.natural.lower().split()) for e in examples]
    golds = defaultdict(Counter)
    for t, e in zip(text, examples):
        golds[t][e.formula] += 1
    multi = [len(golds[t]) > 1 for t in text]
    same = [ok or (r.formula is not None and bool(equivalent(r.formula, e.formula)))
            for ok, r, e in zip(right, results, examples)]
    confident = [i for i, (c, ok) in enumerate(zip(conf, right)) if not ok and c > 0.9]
    single = [i for i, m in enumerate(multi) if not m]
    return {"ceiling": min(1.0, sum(right) / len(right) / 0.9), "confident_errors": len(confident),
            "confident_errors_equivalent": sum(same[i] for i in confident),
            "confident_errors_multi_gold": sum(multi[i] for i in confident),
            "multi_gold_rows": sum(multi), "exact_at_best": sum(c.most_common(1)[0][1] for c in golds.values()) / len(text),
            "semantic": sum(same) / len(same), "acc_at_90_coverage_semantic": accuracy_at_coverage(conf, same, 0.9),
            "acc_at_90_coverage_single_gold": accuracy_at_coverage([conf[i] for i in single],
                                                                    [right[i] for i in single], 0.9)}


def cross_fit(examples, scores, right) -> dict:
    """Two halves of golden-dev by utterance: fit on one, measure on the other, both ways."""
    import zlib

    half = [zlib.crc32(" ".join(e.natural.lower().split()).encode()) % 2 for e in examples]
    conf, ok, temps = [0.0] * len(examples), list(right), []
    accepted = {t: [] for t in TARGETS}
    for fold in (0, 1):
        fit = [i for i, h in enumerate(half) if h != fold]
        test = [i for i, h in enumerate(half) if h == fold]
        cal = calibrate([(scores[i], right[i], False) for i in fit])
        temps.append(cal["temperature"])
        for i in test:
            conf[i] = confidence(scores[i], cal["temperature"])
        for t in TARGETS:
            th = threshold_for_error_rate(cal["risk_coverage"], t)
            accepted[t] += [right[i] for i in test if conf[i] >= th]
    targets = {str(t): {"coverage": len(a) / len(examples), "error": 1 - sum(a) / len(a) if a else None}
               for t, a in accepted.items()}
    return {"temperatures": temps, "ece": expected_calibration_error(conf, ok), "reliability": reliability(conf, ok),
            "acc_at_90_coverage": accuracy_at_coverage(conf, ok, 0.9), "targets": targets,
            "errors_above_0.9": sum(c > 0.9 for c, r in zip(conf, ok) if not r) / max(1, ok.count(False))}


def plot(results: dict, png: Path) -> None:
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("matplotlib missing: no plot (pip install -e '.[bench]')")
        return
    doms = list(results)
    fig, axes = plt.subplots(2, len(doms), figsize=(4.5 * len(doms), 8), squeeze=False)
    for j, d in enumerate(doms):
        ax = axes[0][j]
        ax.plot([0, 1], [0, 1], "k:", lw=1)
        for name, style in (("raw", "o-"), ("calibrated", "s-"), ("cross-fit", "^-")):
            rel = results[d][name]["reliability"]
            ax.plot([b["confidence"] for b in rel], [b["accuracy"] for b in rel], style,
                    label=f"{name} (ECE {100 * results[d][name]['ece']:.1f})")
        ax.set_title(f"{d}: reliability on golden-dev")
        ax.set_xlabel("confidence")
        ax.set_ylabel("accuracy")
        ax.legend(fontsize=8)
        ax = axes[1][j]
        rc = results[d]["calibrated"]["risk_coverage"]
        ax.plot([c for _, c, _ in rc], [100 * e for _, _, e in rc])
        ax.axvline(0.9, color="grey", lw=0.8, ls="--")
        ax.set_title(f"{d}: risk-coverage")
        ax.set_xlabel("coverage")
        ax.set_ylabel("error % among accepted")
    fig.tight_layout()
    fig.savefig(png, dpi=100)
    plt.close(fig)


def markdown(results: dict) -> str:
    lines = ["| domain | confidence | T | ECE | acc. at 90% coverage | errors with conf > 0.9 "
             "| target 5%: golden error / coverage | target 10%: golden error / coverage |",
             "|---|---|---|---|---|---|---|---|"]
    for d, r in results.items():
        for name, label, temp in (("raw", "raw (T = 1)", "1"),
                                  ("calibrated", "fitted on the validation split", f"{r['temperature']:.2f}"),
                                  ("cross-fit", "fitted on the other half of golden-dev",
                                   " / ".join(f"{t:.2f}" for t in r["cross-fit"]["temperatures"]))):
            x = r[name]
            tg = x.get("targets", {})

            def cell(t):
                y = tg.get(str(t))
                return "–" if not y or y["error"] is None else f"{100 * y['error']:.1f}% / {100 * y['coverage']:.0f}%"

            lines.append(f"| {d} ({r['n']}, exact {100 * r['accuracy']:.1f}) | {label} | {temp} | {100 * x['ece']:.1f} "
                         f"| {100 * x['acc_at_90_coverage']:.1f} | {100 * x['errors_above_0.9']:.0f}% "
                         f"| {cell(0.05)} | {cell(0.1)} |")
    lines += ["", "What limits accuracy at 90% coverage (calibrated confidence):", "",
              "| domain | acc. at 90% coverage | ceiling (exact / 0.9) | errors with conf > 0.9 | of them Spot-equivalent "
              "| of them on a text with 2+ gold formulas | rows with 2+ gold formulas (best exact) "
              "| acc. at 90%, Spot-scored | acc. at 90%, without those rows |", "|---|---|---|---|---|---|---|---|---|"]
    for d, r in results.items():
        x = r["limits"]
        lines.append(f"| {d} | {100 * r['calibrated']['acc_at_90_coverage']:.1f} | {100 * x['ceiling']:.1f} "
                     f"| {x['confident_errors']} | {x['confident_errors_equivalent']} | {x['confident_errors_multi_gold']} "
                     f"| {x['multi_gold_rows']} ({100 * x['exact_at_best']:.1f}) | {100 * x['acc_at_90_coverage_semantic']:.1f} "
                     f"| {100 * x['acc_at_90_coverage_single_gold']:.1f} |")
    return "\n".join(lines) + "\n"


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--datasets", type=Path, default=REPO.parent / "shared" / "datasets")
    ap.add_argument("--models-dir", type=Path, default=Path.home() / ".cache" / "nl2ltl_ros" / "table1")
    ap.add_argument("--model-tag", default="ours-raw", help="model folder <domain>-<tag> under --models-dir")
    ap.add_argument("--domains", nargs="+", default=list(DOMAINS), choices=DOMAINS)
    ap.add_argument("--out", type=Path, default=REPO / "benchmarks" / "results" / "translator" / "calibration")
    args = ap.parse_args()
    results = {}
    for d in args.domains:
        m = args.models_dir / f"{d}-{args.model_tag}"
        if not m.is_dir():
            print(f"skip {d}: no model {m}")
            continue
        results[d] = measure(m, args.datasets / d / "golden-dev.jsonl")
        print(f"{d}: exact {100 * results[d]['accuracy']:.1f}, T {results[d]['temperature']:.2f}, "
              f"acc@90% {100 * results[d]['calibrated']['acc_at_90_coverage']:.1f}", flush=True)
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.with_suffix(".json").write_text(json.dumps({"load_average": os.getloadavg(), "results": results},
                                                        indent=2) + "\n")
    md = markdown(results) + (f"\nModels `<domain>-{args.model_tag}`, golden-dev, trie decoding, beam 5; "
                              f"load average {os.getloadavg()[0]:.1f}.\n")
    args.out.with_suffix(".md").write_text(md)
    plot(results, args.out.with_suffix(".png"))
    print(md)
    return 0


if __name__ == "__main__":
    sys.exit(main())
