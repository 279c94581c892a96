"""The pipeline end to end: rows, gates, report, determinism, the CLI."""

from __future__ import annotations

import json

import pytest

from nl2ltl_ros.cli import main
from nl2ltl_ros.domain import load_domain
from nl2ltl_ros.ltl import normalize
from nl2ltl_ros.synthesis import SynthesisConfig, read_jsonl, synthesize, write_jsonl
from nl2ltl_ros.synthesis.gates import QualityGates
from nl2ltl_ros.synthesis.stats import corpus_stats, distinct_ngrams, vocabulary_overlap


@pytest.fixture(scope="module")
def cleanup_rows():
    return synthesize(load_domain("cleanup"), SynthesisConfig(paraphraser="rules", per_sentence=10, seed=0),
                      progress=False)


def test_rows_have_the_dataset_fields_and_valid_labels(cleanup_rows):
    rows, report = cleanup_rows
    dom = load_domain("cleanup")
    assert rows and report.rows == len(rows)
    for r in rows:
        assert set(r) >= {"natural", "canonical", "raw", "ltl", "source"}
        f = dom.parse(r["raw"], "raw")
        assert f in dom.formula_set and dom.parse(r["canonical"], "canonical") == f
        assert normalize(r["canonical"]) == normalize(dom.print(f, "canonical"))
        assert r["source"] in ("backtranslation", "paraphrase:rules")
    keys = [(r["natural"].lower(), r["raw"]) for r in rows]
    assert len(keys) == len(set(keys))


def test_report_agrees_with_the_rows(cleanup_rows):
    rows, report = cleanup_rows
    dom = load_domain("cleanup")
    assert report.formulas_total == len(dom.formulas) == report.formulas_covered
    assert report.rows_by_source["backtranslation"] == len(dom.formulas)
    assert sum(report.rows_by_source.values()) == len(rows)
    assert report.rows_by_source["paraphrase:rules"] > 8 * len(dom.formulas)
    d1, _ = distinct_ngrams([r["natural"] for r in rows], 1)
    assert report.distinct_ngrams["1"] == d1
    assert "formulas covered: 54 / 54" in report.summary()


def test_same_seed_same_corpus_other_seed_other_corpus():
    dom = load_domain("pick")
    run = lambda seed: synthesize(dom, SynthesisConfig(seed=seed, per_sentence=5), progress=False)[0]  # noqa: E731
    assert run(7) == run(7)
    assert run(7) != run(8)


def test_paraphraser_none_is_backtranslation_only():
    dom = load_domain("drone")
    rows, report = synthesize(dom, SynthesisConfig(paraphraser="none"), progress=False)
    assert len(rows) == len(dom.formulas) == report.formulas_covered
    assert {r["source"] for r in rows} == {"backtranslation"}


def test_gates_reject_each_kind_of_bad_row():
    dom = load_domain("cleanup")
    gates = QualityGates(dom)
    good = {"natural": "go to the blue room", "canonical": "finally go to the blue room", "raw": "F B"}
    assert gates.check(dict(good)) is None
    assert gates.check(dict(good, natural="Go to  the blue room")) == "duplicate"
    assert gates.check(dict(good, natural="  ")) == "empty_text"
    assert gates.check(dict(good, natural="go to {a}")) == "placeholder_left"
    assert gates.check(dict(good, natural="x", raw="F & B")) == "label_unparsable"
    assert gates.check(dict(good, natural="y", raw="F R")) == "labels_disagree"
    assert gates.check({"natural": "z", "raw": "G B", "canonical": "globally go to the blue room"}) == "not_in_domain"
    assert dict(gates.rejected) == {"duplicate": 1, "empty_text": 1, "placeholder_left": 1, "label_unparsable": 1,
                                    "labels_disagree": 1, "not_in_domain": 1}


def test_bad_config_is_a_clear_error():
    with pytest.raises(ValueError, match="paraphraser"):
        SynthesisConfig(paraphraser="gpt3")
    with pytest.raises(ValueError, match="per_sentence"):
        SynthesisConfig(per_sentence=-1)


def test_stats_on_hand_made_corpora():
    s = corpus_stats(["go to the blue room", "go to the red room"])
    assert s.rows == 2 and s.distinct[1] == 6 and s.distinct[2] == 6 and s.length_mean == 5
    ov = vocabulary_overlap(["go to the blue room"], ["go to blue", "visit red"])
    assert ov["type_coverage"] == 0.6 and ov["token_coverage"] == 0.6


def test_cli_writes_the_corpus_and_reports(tmp_path, capsys):
    out, rep = tmp_path / "pick.jsonl", tmp_path / "report.json"
    assert main(["synthesize", "--domain", "pick", "--out", str(out), "--per-sentence", "3",
                 "--seed", "1", "--no-progress", "--report", str(rep)]) == 0
    rows = read_jsonl(out)
    assert len(rows) == json.loads(rep.read_text())["rows"]
    assert "formulas covered: 5 / 5" in capsys.readouterr().out
    assert main(["synthesize", "--domain", "nowhere", "--out", str(out), "--no-progress"]) == 2
    assert main(["synthesize", "--domain", "pick", "--out", str(out), "--paraphraser", "llm",
                 "--llm-base-url", "", "--llm-model", "", "--no-progress"]) == 2


def test_write_jsonl_round_trips(tmp_path):
    rows = [{"natural": "go to the blue room", "canonical": "finally go to the blue room"}]
    path = write_jsonl(rows, tmp_path / "sub" / "x.jsonl")
    assert read_jsonl(path) == rows
