"""Each surface rule on hand-checked cases: registers, synonyms, typos, articles, tidying."""

from __future__ import annotations

import random

from nl2ltl_ros.domain import load_domain
from nl2ltl_ros.synthesis import lexicon as lx
from nl2ltl_ros.synthesis.paraphrase import noise as nz
from nl2ltl_ros.synthesis.realise import FirstChoice, RandomChoice, Realiser, prefer_first


def test_tidy_spaces_punctuation_like_the_datasets():
    assert nz.tidy("Go to the Blue room, then the red room.") == "go to the blue room , then the red room ."
    assert nz.tidy(" , please ,, go") == "please , go"


def test_typo_changes_one_unprotected_word_by_one_keystroke():
    protected = nz.protected_words(["the blue room"])
    text = "navigate to the blue room before heading upstairs"
    for seed in range(50):
        out = nz.typo(text, random.Random(seed), protected)
        changed = [(a, b) for a, b in zip(text.split(), out.split()) if a != b]
        assert len(changed) == 1, out
        before, after = changed[0]
        assert before not in protected and before in ("navigate", "heading", "upstairs")
        assert abs(len(before) - len(after)) <= 1


def test_typo_leaves_a_sentence_of_only_protected_words_alone():
    protected = nz.protected_words(["the blue room"])
    assert nz.typo("avoid the blue room until", random.Random(0), protected) == "avoid the blue room until"


def test_drop_article_only_removes_articles():
    for seed in range(20):
        out = nz.drop_article("go to the blue room and then a red area", random.Random(seed))
        assert [w for w in "go to the blue room and then a red area".split() if w not in lx.ARTICLES] == \
            [w for w in out.split() if w not in lx.ARTICLES]
        assert len(out.split()) < 10


def test_synonyms_swap_content_words_and_never_logic_words():
    text = "look for and pick up any non red cubes and put them in the crate"
    outs = {nz.substitute_synonyms(text, random.Random(s), p=1.0) for s in range(40)}
    assert len(outs) > 10
    for out in outs:
        assert "non red" in out and " and " in out
        assert any(c in out for c in ("crate", "bin", "basket", "box", "container"))
    assert nz.substitute_synonyms(text, random.Random(0), p=0.0) == text


def test_registers_wrap_imperatives_and_leave_clauses_readable():
    rng = random.Random(0)
    polite = {nz.polite("go to the blue room", random.Random(s)) for s in range(30)}
    assert all("go to the blue room" in p for p in polite) and len(polite) > 4
    assert nz.polite("before going to the red room , go to the blue room", rng).startswith(("please ,", "before"))
    assert nz.narrative("do not enter the red room", rng) == "do not enter the red room"
    assert nz.terse("go to the blue room , then the red room", rng) == "go to blue room then red room"


def test_realiser_slots_and_ap_actions():
    dom = load_domain("cleanup")
    words = Realiser(dom, FirstChoice())
    roles = {"a": "red_room", "b": "blue_room_with_chair"}
    assert words.fill("{go:a} before {going:b}", roles) == "go to the red room before pushing the chair into the blue room"
    assert words.fill("{avoid:a} until you {reach:a}", roles) == "avoid the red room until you reach the red room"
    assert words.fill("{np_or:a,a}", roles) == "the red room or the red room"
    drone = Realiser(load_domain("drone"), FirstChoice())
    assert drone.fill("{stay:a}", {"a": "second_floor"}) == "stay on the second floor"
    assert drone.fill("{stay:a}", {"a": "red_room"}) == "stay in the red room"


def test_prefer_first_keeps_the_plain_wording_most_common():
    options = prefer_first(("go to", "head to", "visit", "reach"), 0.5)
    assert options.count("go to") / len(options) >= 0.4
    picks = [RandomChoice(random.Random(s)).pick(options) for s in range(200)]
    assert picks.count("go to") > max(picks.count(o) for o in ("head to", "visit", "reach"))
