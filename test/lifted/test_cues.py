"""The meaning check: an answer that lacks what the command's words ask for, or says what they
do not, is caught; answers that say what the command says pass, on golden-dev's own labels too."""

from __future__ import annotations

import json
import os
from pathlib import Path

import pytest

from nl2ltl_ros.domain import load_domain
from nl2ltl_ros.lifted.cues import disagreement
from nl2ltl_ros.ltl.infix import parse_infix

DATASETS = Path(os.environ.get("NL2LTL_DATASETS", Path(__file__).resolve().parents[3] / "shared" / "datasets"))

# (command, a confident wrong answer people got, the answer the command means)
CASES = [
    ("never stop visiting alpha", "G !alpha", "G F alpha"),
    ("please visit alpha infinitely often", "F alpha", "G F alpha"),
    ("avoid going to alpha and avoid going to bravo", "!alpha U bravo", "G !alpha & G !bravo"),
    ("keep visiting alpha and bravo in any order", "!bravo U alpha", "G F alpha & G F bravo"),
    ("patrol between alpha and bravo", "F alpha & G bravo", "G F alpha & G F bravo"),
    ("visit alpha at most twice", "F alpha", "!F(alpha & (alpha U (!alpha & F(alpha & (alpha U (!alpha & F alpha))))))"),
    ("whenever you reach alpha , go to bravo afterwards", "F(alpha & F bravo)", "G(alpha -> F bravo)"),
    ("go to alpha and bravo", "!bravo U alpha", "F alpha & F bravo"),
    ("make sure you end up visiting alpha at least once", "F(alpha & (alpha U (!alpha & F alpha)))", "F alpha"),
    ("over the course of the mission , reach alpha and bravo", "G F alpha & G F bravo", "F alpha & F bravo"),
    ("get to alpha at some point and stay forever", "G F alpha", "F G alpha"),
    ("whenever you are at alpha , go to bravo eventually", "G(alpha -> X bravo)", "G(alpha -> F bravo)"),
    ("every time you are at alpha , be at bravo at the next step", "G(alpha -> F bravo)", "G(alpha -> X bravo)"),
    ("make exactly two visits to alpha", "F alpha & !F(alpha & (alpha U (!alpha & F alpha)))",
     "F(alpha & (alpha U (!alpha & F alpha))) & !F(alpha & (alpha U (!alpha & F(alpha & (alpha U (!alpha & F alpha))))))"),
    ("once you have been to bravo , never go to alpha again from then on", "G !alpha", "G(bravo -> G !alpha)"),
    ("visit alpha or bravo , but not both", "F alpha & F bravo", None),
    ("take a photo of alpha", "F alpha", None),
    ("visit alpha and bravo equally often", "F alpha & F bravo",
     "F alpha & F bravo & G((alpha & X !alpha) -> X((!alpha U bravo) | G !alpha)) & "
     "G((bravo & X !bravo) -> X((!bravo U alpha) | G !bravo))"),
]


@pytest.mark.parametrize("command,wrong,right", CASES)
def test_a_contradicting_answer_is_caught_and_the_meant_one_passes(command, wrong, right):
    assert disagreement(command, parse_infix(wrong)) is not None
    if right is not None:  # None: nothing the catalogue or LTL over places says is right
        assert disagreement(command, parse_infix(right)) is None


def test_negation_scope_never_stop_and_dont_forget_are_not_avoidance():
    assert disagreement("don't forget to visit alpha", parse_infix("F alpha")) is None
    assert disagreement("never stop checking alpha", parse_infix("G F alpha")) is None
    assert disagreement("go to alpha and never leave", parse_infix("F G alpha")) is None
    assert disagreement("never go to alpha", parse_infix("G !alpha")) is None


@pytest.mark.parametrize("name", ["drone", "cleanup", "pick"])
def test_golden_dev_labels_almost_never_disagree_with_their_commands(name):
    path = DATASETS / name / "golden-dev.jsonl"
    if not path.is_file():
        pytest.skip(f"no {path}")
    domain = load_domain(name)
    rows = [json.loads(x) for x in path.read_text(encoding="utf-8").splitlines() if x.strip()]
    from nl2ltl_ros.lifted.cues import domain_words

    words = domain_words(domain)
    false_alarms = sum(disagreement(r["natural"], domain.parse(r["raw_ltl"]), words) is not None for r in rows)
    assert false_alarms <= 0.01 * len(rows), false_alarms
