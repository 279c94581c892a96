"""Damaged command text is repaired and translated; only what is not text is refused."""

from __future__ import annotations

import pytest

from nl2ltl_ros.translation.text_hygiene import NotText, repair

CLEAN = "grab any blocks that aren't orange"


@pytest.mark.parametrize("damaged", [
    "grab any blocks that aren\ufffdt orange",          # apostrophe lost as U+FFFD
    "grab any blocks that aren?t orange",               # ... or as '?' by a lossy code page
    "grab any blocks that aren\u2019t orange",          # curly apostrophe
    "grab any blocks that aren\u00e2\u20ac\u2122t orange",  # UTF-8 read as cp1252 (mojibake)
    "grab any blocks that aren\u2019t orange".encode("utf-8"),
    "grab any blocks that aren\u2019t orange".encode("cp1252"),  # Windows bytes, not UTF-8
    "  grab any\tblocks that\n aren't   orange ",
])
def test_damage_is_repaired(damaged):
    assert repair(damaged) == CLEAN


def test_other_replacement_and_control_characters_become_spaces():
    assert repair("go to the\ufffdblue room\x07") == "go to the blue room"
    assert repair("is it red? then go") == "is it red? then go"  # a real question mark stays


@pytest.mark.parametrize("junk", [bytes(range(0, 32)) * 3, "\x00\x01\x02\x03 go", "12 34 56", 3.5])
def test_only_non_text_is_refused(junk):
    with pytest.raises(NotText):
        repair(junk)


def test_the_translator_translates_repaired_text(tiny_embedded):
    from nl2ltl_ros.translation import Translator, TranslatorConfig

    tr = Translator.load(tiny_embedded[0], TranslatorConfig(beam_size=2, top_k=2))
    damaged, clean = tr.translate_batch(["go to the blue room and don\ufffdt enter the red room",
                                         "go to the blue room and don't enter the red room"])
    assert damaged.formula is not None and damaged.formula == clean.formula
    assert damaged.natural == clean.natural


def test_the_plain_ascii_shortcut_answers_as_the_full_repair(monkeypatch):
    import random
    import re
    import string

    from nl2ltl_ros.translation import text_hygiene

    rng = random.Random(0)
    texts = ["they aren?t there", "go `there`", "\t\n", "123 ?!", "^^^^ a", "a ^ b"] + [
        "".join(rng.choice(string.printable + "?`'") for _ in range(rng.randint(0, 30))) for _ in range(3000)]

    def answer(t):
        try:
            return text_hygiene.repair(t)
        except text_hygiene.NotText as e:
            return ("refused", str(e))

    fast = [answer(t) for t in texts]
    monkeypatch.setattr(text_hygiene, "_PLAIN_ASCII", re.compile(r"(?!)"))  # never matches: full repair
    assert fast == [answer(t) for t in texts]
