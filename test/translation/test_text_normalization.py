"""Spelled-out cardinals become digits; everything else is left alone."""

import pytest

from nl2ltl_ros.translation.text_normalization import NUMBER_WORDS, normalize_command


def test_cardinals_become_digits_case_insensitively():
    assert normalize_command("go to Landmark three then landmark ONE", NUMBER_WORDS) == "go to Landmark 3 then landmark 1"


def test_words_containing_numbers_are_untouched():
    text = "someone said tone it down, go to the first floor, landmark 2"
    assert normalize_command(text, NUMBER_WORDS) == text
    assert normalize_command("landmark three", "") == "landmark three"


def test_unknown_scheme_is_an_error():
    with pytest.raises(ValueError, match="unknown input normalisation"):
        normalize_command("x", "stemming")
