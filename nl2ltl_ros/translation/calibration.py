"""Confidence that means something: temperature scaling and a target-error threshold.

The confidence is the winner's share of the beam's probability mass.  A
fine-tuned model's sequence probabilities are sharper than its accuracy
warrants, so the share is overconfident.  Temperature scaling (Guo et al.
2017) softens every candidate's log-probability by one factor ``T`` before
the share is taken::

    confidence = exp(s_top / T) / Σ_i exp(s_i / T)

``T`` is fitted after training on the validation split (rows of the training
corpus held out of training, never golden data) by minimising the negative
log-likelihood of "the top candidate is right".  The same split gives the
risk-coverage table from which :func:`threshold_for_error_rate` picks the
lowest threshold whose accepted answers had at most a target error rate.
Both are saved in the manifest (``calibration``).  The split is synthetic, so
on real commands the error rate at a threshold is higher than on the split:
``benchmarks/calibration.py`` measures by how much.
"""

from __future__ import annotations

import math
from typing import Optional, Sequence

# T >= 1: the fit may soften, never sharpen.  The validation split is synthetic and easier than
# real commands (often 100% right), so a fitted T < 1 would make real answers more overconfident.
T_MIN, T_MAX = 1.0, 20.0


def confidence(scores: Sequence[float], temperature: float = 1.0, single_beam: bool = False) -> float:
    """Share of the top candidate (scores sorted best first) at ``temperature``.  With one beam
    the only thing known is its own probability, so that is tempered instead."""
    if not scores:
        return 0.0
    if single_beam or len(scores) == 1:
        return math.exp(min(0.0, scores[0] / temperature))
    top = scores[0] / temperature
    return 1.0 / sum(math.exp(s / temperature - top) for s in scores)


def _nll(points, temperature: float) -> float:
    eps, total = 1e-12, 0.0
    for scores, right, single in points:
        c = min(max(confidence(scores, temperature, single), eps), 1 - eps)
        total -= math.log(c if right else 1 - c)
    return total / max(1, len(points))


def fit_temperature(points: Sequence[tuple[Sequence[float], bool, bool]]) -> float:
    """The ``T`` in [T_MIN, T_MAX] that minimises the NLL of (candidate scores, top right?, one beam?)
    points; 1.0 when there is nothing to fit (no points, or no errors and no doubt)."""
    if not points or all(r for _, r, _ in points) and all(confidence(s, 1.0, o) > 0.999 for s, _, o in points):
        return 1.0
    grid = [T_MIN * (T_MAX / T_MIN) ** (i / 200) for i in range(201)]  # log-spaced
    return min(grid, key=lambda t: _nll(points, t))


def risk_coverage(conf: Sequence[float], right: Sequence[bool]) -> list[tuple[float, float, float]]:
    """(threshold, coverage, error rate among accepted) for every distinct confidence, highest first."""
    order = sorted(range(len(conf)), key=lambda i: -conf[i])
    out, wrong = [], 0
    for n, i in enumerate(order, 1):
        wrong += not right[i]
        if n == len(order) or conf[order[n]] < conf[i]:
            out.append((conf[i], n / len(order), wrong / n))
    return out


def threshold_for_error_rate(table: Sequence[Sequence[float]], target: float) -> float:
    """The lowest threshold of a risk-coverage table whose accepted answers had error <= target
    (the most coverage at that risk); 1.0 (accept nothing below certainty) if none qualifies."""
    ok = [t for t, _cov, err in table if err <= target]
    return min(ok) if ok else 1.0


def expected_calibration_error(conf: Sequence[float], right: Sequence[bool], bins: int = 10) -> float:
    """ECE: |accuracy − mean confidence| per equal-width confidence bin, weighted by the bin's size."""
    n, total = len(conf), 0.0
    for b in range(bins):
        lo, hi = b / bins, (b + 1) / bins
        idx = [i for i, c in enumerate(conf) if lo < c <= hi or (b == 0 and c == 0.0)]
        if idx:
            acc = sum(right[i] for i in idx) / len(idx)
            total += len(idx) / n * abs(acc - sum(conf[i] for i in idx) / len(idx))
    return total


def calibrate(points, *, max_table_rows: int = 50) -> dict:
    """The manifest's ``calibration`` entry from validation points (scores, right, one beam)."""
    t = fit_temperature(points)
    conf = [confidence(s, t, o) for s, _, o in points]
    right = [r for _, r, _ in points]
    table = risk_coverage(conf, right)
    if len(table) > max_table_rows:  # keep the ends and an even spread between
        step = (len(table) - 1) / (max_table_rows - 1)
        table = [table[round(i * step)] for i in range(max_table_rows)]
    return {"temperature": round(t, 4), "fit_on": "validation split of the training corpus", "n": len(points),
            "accuracy": sum(right) / max(1, len(right)),
            "ece_before": expected_calibration_error([confidence(s, 1.0, o) for s, _, o in points], right),
            "ece_after": expected_calibration_error(conf, right),
            "risk_coverage": [[round(a, 6), round(b, 4), round(c, 4)] for a, b, c in table]}


def temperature_of(calibration: Optional[dict]) -> float:
    return float((calibration or {}).get("temperature", 1.0))


def points_from_results(results, golds, single_beam: bool) -> list:
    """(candidate scores, top right?, one beam?) per translated labelled row."""
    return [([c.score for c in r.candidates] or [0.0], r.formula == g, single_beam) for r, g in zip(results, golds)]


def calibrate_on_labelled(model_dir, data_file, translator=None) -> dict:
    """Fit temperature and risk-coverage on a labelled file (a user's own dev set) and save them in
    the model's manifest, replacing the validation-split fit.  Returns the new ``calibration`` entry."""
    from pathlib import Path

    from .config import TranslatorConfig
    from .data import load_examples
    from .manifest import Manifest
    from .translator import Translator

    tr = translator or Translator.load(model_dir, TranslatorConfig(calibrated=False))
    examples = load_examples(Path(data_file), tr.domain)
    results = tr.translate_batch([e.natural for e in examples])
    cal = calibrate(points_from_results(results, [e.formula for e in examples], tr.config.beam_size == 1))
    cal["fit_on"] = Path(data_file).name
    manifest = Manifest.read(Path(model_dir))
    manifest.calibration = cal
    manifest.write(Path(model_dir))
    return cal
