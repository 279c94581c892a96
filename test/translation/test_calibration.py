"""Temperature scaling, risk-coverage and the target-error threshold."""

from __future__ import annotations

import math
import random

import pytest

from nl2ltl_ros.translation.calibration import (
    confidence, expected_calibration_error, fit_temperature, risk_coverage, threshold_for_error_rate,
)


def test_confidence_is_the_tempered_share_of_the_beam():
    scores = [math.log(0.6), math.log(0.3), math.log(0.1)]
    assert confidence(scores) == pytest.approx(0.6)
    assert confidence(scores, 2.0) == pytest.approx(math.sqrt(0.6) / sum(math.sqrt(p) for p in (0.6, 0.3, 0.1)))
    assert confidence(scores, 2.0) < confidence(scores) < confidence(scores, 0.5)
    assert confidence([math.log(0.25)], 2.0, single_beam=True) == pytest.approx(0.5)


def test_an_overconfident_model_gets_a_temperature_above_one():
    rng = random.Random(0)
    points = []
    for _ in range(400):  # the top candidate holds ~97% of the mass but is right only 70% of the time
        top = rng.uniform(0.95, 0.99)
        points.append(([math.log(top), math.log(1 - top)], rng.random() < 0.7, False))
    t = fit_temperature(points)
    assert t > 2.0
    conf = [confidence(s, t) for s, _, _ in points]
    right = [r for _, r, _ in points]
    assert expected_calibration_error(conf, right) < expected_calibration_error([confidence(s) for s, _, _ in points], right)


def test_risk_coverage_and_the_threshold_for_a_target_error():
    conf = [0.99, 0.95, 0.9, 0.9, 0.6, 0.3]
    right = [True, True, True, False, False, True]
    table = risk_coverage(conf, right)
    assert [t for t, _, _ in table] == [0.99, 0.95, 0.9, 0.6, 0.3]
    assert table[2] == (0.9, pytest.approx(4 / 6), pytest.approx(1 / 4))
    assert table[-1][1] == 1.0
    assert threshold_for_error_rate(table, 0.0) == 0.95
    assert threshold_for_error_rate(table, 0.25) == 0.9
    assert threshold_for_error_rate(table, 0.5) == 0.3
    assert threshold_for_error_rate([(0.9, 1.0, 0.4)], 0.1) == 1.0
