"""The lifted model end to end on a tiny random-ish model: trained a few steps on a small lifted
corpus, loaded through ``Translator.load`` for a domain it never saw (a new YAML file)."""

from __future__ import annotations

import json

import pytest

pytest.importorskip("torch")
pytest.importorskip("transformers")

from nl2ltl_ros.cli import main  # noqa: E402
from nl2ltl_ros.ltl.ast import atoms  # noqa: E402
from nl2ltl_ros.ltl.infix import parse_infix  # noqa: E402
from nl2ltl_ros.translation import ModelLoadError, Translator, TranslatorConfig, TranslationStatus  # noqa: E402
from nl2ltl_ros.translation.lifted_model import LiftedTranslator, train_lifted  # noqa: E402

from .test_grounding import NEW_DOMAIN  # noqa: E402


@pytest.fixture(scope="module")
def lifted_model(tmp_path_factory):
    out = tmp_path_factory.mktemp("lifted") / "model"
    train_lifted(["pick"], out, per_pattern=2, per_sentence=2, catalogue=2, max_steps=6, batch_size=8, encoder_layers=1,
                 decoder_layers=1, progress=False)
    return out


@pytest.fixture(scope="module")
def lab_yaml(tmp_path_factory):
    p = tmp_path_factory.mktemp("domains") / "lab.yaml"
    p.write_text(NEW_DOMAIN)
    return p


@pytest.fixture(scope="module")
def translator(lifted_model, lab_yaml):
    return Translator.load(lifted_model, TranslatorConfig(beam_size=3, top_k=3), str(lab_yaml))


def test_manifest_marks_the_model_lifted_and_load_needs_a_domain(lifted_model):
    manifest = json.loads((lifted_model / "nl2ltl_manifest.json").read_text())
    assert manifest["domain"] == "lifted"
    assert (lifted_model / "nl2ltl_lifted.json").is_file()
    with pytest.raises(ModelLoadError, match="lifted model"):
        Translator.load(lifted_model, TranslatorConfig())


def test_grounded_formula_uses_exactly_the_named_aps(translator):
    assert isinstance(translator, LiftedTranslator) and translator.domain.name == "lab"
    r = translator.translate("go to the cold box and then bench 2")
    assert r.status in (TranslationStatus.OK, TranslationStatus.CLARIFY)
    assert atoms(r.formula) == {"freezer", "bench_2"}
    assert all(atoms(c.formula) <= set(translator.domain.atom_names) for c in r.candidates)


def test_ambiguous_reference_is_clarify_with_one_candidate_per_reading(translator):
    r = translator.translate("go to the bench")
    assert r.status is TranslationStatus.CLARIFY
    assert {frozenset(atoms(c.formula)) for c in r.candidates} == {frozenset({"bench_1"}), frozenset({"bench_2"})}
    assert "bench_1" in r.error and "bench_2" in r.error


def test_unknown_reference_is_clarify_over_domain_aps_only(translator):
    r = translator.translate("drive to the garage")
    assert r.status is TranslationStatus.CLARIFY
    assert "garage" in r.error and r.candidates
    assert all(atoms(c.formula) <= set(translator.domain.atom_names) for c in r.candidates)


def test_an_unknown_place_beside_a_known_one_is_asked_about_not_guessed(translator):
    r = translator.translate("go through the garage to the sink")
    assert r.status is TranslationStatus.CLARIFY and "garage" in r.error
    assert atoms(r.formula) == {"sink"}  # the best guess names only what the domain has


def test_a_command_naming_nothing_is_an_error_not_a_guess(translator):
    r = translator.translate("hello there")
    assert r.status is TranslationStatus.ERROR and r.formula is None
    assert "names nothing" in r.error


def test_cli_translate_with_domain(lifted_model, lab_yaml, capsys):
    assert main(["translate", "--model", str(lifted_model), "--domain", str(lab_yaml), "--top-k", "2",
                 "wash your hands at the sink"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["raw"] is not None and "sink" in out["raw"]


def test_cli_evaluate_scores_a_lifted_model_on_a_new_domain(lifted_model, lab_yaml, tmp_path, capsys):
    from nl2ltl_ros.domain import load_domain

    lab = load_domain(lab_yaml)
    gold = lab.print(parse_infix("F sink"), "raw")
    rows = [{"natural": "go to the sink", "raw_ltl": gold}, {"natural": "visit the wash basin", "raw_ltl": gold},
            {"natural": "hello there", "raw_ltl": gold}]  # names nothing: an error, scored as a miss
    data = tmp_path / "lab.jsonl"
    data.write_text("".join(json.dumps(r) + "\n" for r in rows))
    out = tmp_path / "m.json"
    assert main(["evaluate", "--model", str(lifted_model), "--domain", str(lab_yaml), "--data", str(data),
                 "--json", str(out)]) == 0
    m = json.loads(out.read_text())
    # lab allows one structure (F a), so a command naming one place has one lifted answer
    assert (m["domain"], m["n"]) == ("lab", 3)
    assert m["exact"] == m["semantic"] == m["parse_rate"] == pytest.approx(2 / 3)
    assert "exact" in capsys.readouterr().out
    # without --domain a lifted model is refused with the reason
    assert main(["evaluate", "--model", str(lifted_model), "--data", str(data)]) == 1
    assert "--domain" in capsys.readouterr().err
    assert main(["evaluate", "--model", str(lifted_model), "--domain", str(lab_yaml), "--data", str(data),
                 "--calibrate"]) == 2


def test_cli_train_lifted_refuses_bad_arguments(tmp_path, capsys):
    assert main(["train", "--lifted", "--out", str(tmp_path / "m")]) == 2
    assert "--domains" in capsys.readouterr().err
    assert main(["train", "--lifted", "--domains", "atlantis", "--out", str(tmp_path / "m")]) == 2
    assert "atlantis" in capsys.readouterr().err
    assert main(["train", "--out", str(tmp_path / "m")]) == 2  # per-domain training still needs --domain/--train


def test_translator_node_loads_a_lifted_model_for_a_yaml_domain(lifted_model, lab_yaml):
    rclpy = pytest.importorskip("rclpy")
    from rclpy.parameter import Parameter

    from nl2ltl_ros.ros import messages as m
    from nl2ltl_ros.ros.translator_node import TranslatorNode

    ctx = rclpy.Context()
    rclpy.init(context=ctx)
    try:
        node = TranslatorNode(context=ctx, parameter_overrides=[Parameter("model_dir", value=str(lifted_model)),
                                                                Parameter("domain", value=str(lab_yaml))])
        try:
            assert isinstance(node.translator, LiftedTranslator) and node.translator.domain.name == "lab"
            payload = m.translation_payload("c1", "go to the bench", node.translator.translate("go to the bench"))
            assert payload["status"] == "clarify"
            shown = " ".join(c["ltl"] for c in payload["candidates"][:2])  # the two readings of the best formula
            assert "bench_1" in shown and "bench_2" in shown
        finally:
            node.destroy_node()
    finally:
        rclpy.shutdown(context=ctx)
