"""Data rows → examples, and the input normalisation (cardinals → digits)."""

import pytest

from nl2ltl_ros.translation.data import NUMBER_WORDS, normalize_command


def test_cardinals_become_digits_case_insensitively():
    assert normalize_command("go to Landmark three then landmark ONE", NUMBER_WORDS) == "go to Landmark 3 then landmark 1"


def test_words_containing_numbers_are_untouched():
    text = "someone said tone it down, go to the first floor, landmark 2"
    assert normalize_command(text, NUMBER_WORDS) == text
    assert normalize_command("landmark three", "") == "landmark three"


def test_unknown_scheme_is_an_error():
    with pytest.raises(ValueError, match="unknown input normalisation"):
        normalize_command("x", "stemming")


def test_rows_are_parsed_into_domain_formulas(tmp_path):
    from nl2ltl_ros.domain import load_domain
    from nl2ltl_ros.translation.data import load_examples

    dom = load_domain("cleanup")
    f = tmp_path / "rows.jsonl"
    # cleanup's canonical strings carry double spaces; raw_ltl wins when both are present
    f.write_text('{"natural": " go to the blue room ", "canonical": "finally  go to the blue room"}\n\n'
                 '{"natural": "enter red", "raw_ltl": "F R", "canonical": "ignored"}\n')
    ex = load_examples(f, dom)
    assert [e.natural for e in ex] == ["go to the blue room", "enter red"]
    assert [dom.print(e.formula, "raw") for e in ex] == ["F B", "F R"]
    f.write_text('{"natural": "x"}\n')
    with pytest.raises(ValueError, match="row 1"):
        load_examples(f, dom)
    f.write_text("not json\n")
    with pytest.raises(ValueError, match="not JSON"):
        load_examples(f, dom)
