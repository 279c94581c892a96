"""The rules paraphraser keeps meaning: hand-checked readings of its outputs.

The oracles below read an English command the way a person would (which
place is reached first, which one is avoided); they know nothing of the
paraphraser's templates, so a template that flips an order fails here.
"""

from __future__ import annotations

import pytest

from nl2ltl_ros.domain import load_domain
from nl2ltl_ros.ltl import equivalent, parse_infix
from nl2ltl_ros.synthesis import backtranslate
from nl2ltl_ros.synthesis.paraphrase.rules import RulesConfig, RulesParaphraser

COLOURS = ("blue", "green", "red", "yellow", "purple", "orange")
NEGATIONS = {"avoid", "avoiding", "not", "never", "without", "away", "out", "clear", "don't", "n't", "no",
             "non", "isn't", "than", "except", "but"}  # "the non b room", "any room other than b", "all but b"


def _paraphrases(domain, text: str, n: int = 60, seeds=range(4), noise: float = 0.0):
    """Paraphrases whose AP mentions are collapsed to one colour word each."""
    f = parse_infix(text)
    out = []
    for seed in seeds:
        para = RulesParaphraser(domain, RulesConfig(seed=seed, noise=noise))
        out += [type(p)(_collapse(domain, p.text), p.formula)
                for p in para.paraphrase(backtranslate(f, domain), f, n)]
    assert len(out) >= n, "the paraphraser should find plenty of distinct outputs"
    return f, out


def _collapse(domain, text: str) -> str:
    """Replace every referring expression of a coloured AP by its colour word."""
    mentions = []
    for ap in domain.aps:
        colour = next((c for c in COLOURS if c in ap.name), None)
        if colour:
            mentions += [(d, colour) for d in ap.descriptions + ap.actions]
    for phrase, colour in sorted(mentions, key=lambda m: -len(m[0])):
        text = f" {text} ".replace(f" {phrase} ", f" {colour} ").strip()
    return text


def _pos(words: list[str], colour: str) -> int:
    return words.index(colour)


def _first_reached(sentence: str, x: str, y: str) -> str:
    """Which of colours x, y the command says to reach first."""
    w = sentence.replace(",", " , ").split()

    def named_after(i: int):
        later = [c for c in (x, y) if c in w[i + 1:]]
        return min(later, key=lambda c: w.index(c, i + 1)) if later else None

    # "go to Y via X", "go through X to Y", "by way of X", "go to Y by (first) touching X":
    # the marker's object comes first
    for i, t in enumerate(w):
        if t in ("via", "through", "by") or (t == "of" and i > 0 and w[i - 1] == "way"):
            if named_after(i):
                return named_after(i)
    # "before B", "after A", "once you reach A": the clause names the later / earlier place
    for i, t in enumerate(w):
        if t in ("before", "after", "once") and w[i + 1:i + 2] != ["that"]:
            c = named_after(i)
            if c is not None:
                return (y if c == x else x) if t == "before" else c
    if "but" in w and "first" in w[w.index("but"):]:  # "go to Y , but go to X first"
        return named_after(w.index("but"))
    return x if w.index(x) < w.index(y) else y


def test_the_order_oracle_reads_hand_written_commands():
    assert _first_reached("go to the blue room , then the red room", "blue", "red") == "blue"
    assert _first_reached("go to the red room via the blue room", "blue", "red") == "blue"
    assert _first_reached("before going to the red room , visit the blue room", "blue", "red") == "blue"
    assert _first_reached("visit the blue room before going to the red room", "blue", "red") == "blue"
    assert _first_reached("go to the red room after visiting the blue room", "blue", "red") == "blue"
    assert _first_reached("go to the red room , but go to the blue room first", "blue", "red") == "blue"
    assert _first_reached("go to the red room , then the blue room", "blue", "red") == "red"
    assert _first_reached("visit the red room before the blue room", "blue", "red") == "red"
    assert _first_reached("go to the red room by first going to the blue room", "blue", "red") == "blue"
    assert _first_reached("from the blue room , go to the red room", "blue", "red") == "blue"


@pytest.mark.parametrize("domain_name,text,first,second", [
    ("drone", "F(blue_room & F green_room)", "blue", "green"),
    ("drone", "F(orange_room & F red_room)", "orange", "red"),
    ("cleanup", "F(yellow_room & F blue_room)", "yellow", "blue"),
])
def test_sequence_paraphrases_never_flip_the_order(domain_name, text, first, second):
    dom = load_domain(domain_name)
    f, outs = _paraphrases(dom, text)
    for p in outs:
        assert p.formula == f
        assert _first_reached(p.text, first, second) == first, p.text


def _negated(sentence: str, colour: str, window: int = 5) -> bool:
    w = sentence.replace(",", " , ").split()
    i = w.index(colour)
    return any(t in NEGATIONS for t in w[max(0, i - window): i])


def test_collapse_and_negation_oracles_on_hand_written_commands():
    dom = load_domain("drone")
    s = _collapse(dom, "go to the room painted red without entering the green area")
    assert s == "go to red without entering green"
    assert _negated(s, "green") and not _negated(s, "red", window=2)
    assert not _negated(_collapse(dom, "go to the green room , then the red room"), "green")


def _permitted_after(sentence: str, goal: str, avoided: str) -> bool:
    """"go to B ; once you reached B you may go to A": A is first named as allowed after B."""
    w = sentence.replace(",", " , ").split()
    i = w.index(avoided)
    return goal in w[:i] and bool({"may", "can"} & set(w[max(0, i - 7): i]))


@pytest.mark.parametrize("domain_name,text,goal,avoided,until", [
    ("drone", "!purple_room U blue_room", "blue", "purple", True),
    ("drone", "F(red_room & !green_room)", "red", "green", False),
    ("cleanup", "F green_room & G !yellow_room", "green", "yellow", False),
])
def test_avoided_place_is_always_negated_and_the_goal_never(domain_name, text, goal, avoided, until):
    dom = load_domain(domain_name)
    f, outs = _paraphrases(dom, text)
    permitted = 0
    for p in outs:
        assert p.formula == f
        if until and _permitted_after(p.text, goal, avoided):  # only an "until" may say it this way
            permitted += 1
        else:
            assert _negated(p.text, avoided, window=6), p.text
        assert not _negated(p.text, goal, window=2), p.text
    assert permitted < len(outs) // 4  # most say the avoidance outright


def test_stay_within_keeps_the_region_as_the_one_not_left():
    dom = load_domain("drone")
    f, outs = _paraphrases(dom, "F landmark_1 & G blue_room")
    stay_words = {"stay", "remain", "staying", "remaining", "keep", "keeping", "leave", "leaving", "within", "inside",
                  "outside", "away", "out", "only", "in"}  # "never move outside b", "navigate away from b",
    # "fly out of b", "only through b", "by only stepping in b"
    for p in outs:
        w = p.text.split()
        i = w.index("blue")
        assert stay_words & set(w[max(0, i - 4): i] + w[i + 1: i + 2]), p.text  # or "from b only"
        assert not _negated(p.text, "blue", window=2) or {"leave", "leaving", "outside", "away", "out"} & set(w), p.text


def test_either_reordering_relabels_with_an_equivalent_formula_in_mention_order():
    dom = load_domain("cleanup")
    f, outs = _paraphrases(dom, "F((blue_room | red_room) & F yellow_room)")
    swapped = 0
    for p in outs:
        assert p.formula in dom.formula_set
        assert equivalent(p.formula, f)
        left, right = p.formula.operand.left.left.name, p.formula.operand.left.right.name
        w = p.text.split()
        assert w.index(left.split("_")[0]) < w.index(right.split("_")[0]), p.text
        swapped += p.formula != f
    assert 0 < swapped < len(outs)  # both mention orders occur


@pytest.mark.parametrize("domain_name", ["drone", "cleanup", "pick"])
def test_noise_never_touches_the_words_that_tell_aps_apart(domain_name):
    dom = load_domain(domain_name)
    para = RulesParaphraser(dom, RulesConfig(seed=3, noise=1.0))
    for f in dom.formulas[:: max(1, len(dom.formulas) // 25)]:
        source = backtranslate(f, dom)
        wanted = {c for c in COLOURS if c in source}
        for p in para.paraphrase(source, f, 10):
            words = p.text.split()
            got = {c for c in COLOURS if c in words}
            # a set complement may name the other colours instead ("the blue , yellow and green
            # cubes" for "any non red cubes"); no colour word is ever misspelt
            assert got == wanted or _names_a_complement(p.text), (source, p.text)
            assert not [w for w in words for c in COLOURS if w != c and _one_slip(w, c)], p.text


def _one_slip(w: str, c: str) -> bool:
    """Is ``w`` one keyboard slip (deletion, doubling, swap, substitution) away from ``c``?"""
    if abs(len(w) - len(c)) > 1 or w == c or len(w) <= 3:  # noise typos only words of 4+ letters
        return False
    if len(w) == len(c):
        diff = [i for i in range(len(w)) if w[i] != c[i]]
        return len(diff) == 1 or (len(diff) == 2 and diff[1] == diff[0] + 1 and w[diff[0]] == c[diff[1]]
                                  and w[diff[1]] == c[diff[0]])
    short, long_ = sorted((w, c), key=len)
    return any(long_[:i] + long_[i + 1:] == short for i in range(len(long_)))


def _names_a_complement(text: str) -> bool:
    """"not b" said by the rest of its set: "only the blue and green cubes", "via the yellow or
    green room but not red", "all but red"."""
    w = text.split()
    return sum(c in w for c in COLOURS) >= 2 or bool({"but", "except", "other", "non"} & set(w))


def test_paraphrases_are_deterministic_under_a_seed_and_vary_across_seeds():
    dom = load_domain("drone")
    f = parse_infix("F(blue_room & F green_room)")
    src = backtranslate(f, dom)
    run = lambda seed: [p.text for p in RulesParaphraser(dom, RulesConfig(seed=seed)).paraphrase(src, f, 10)]  # noqa: E731
    assert run(1) == run(1)
    assert run(1) != run(2)
    assert len(set(run(1))) == 10 and src not in run(1)


def test_bad_rules_config_is_a_clear_error():
    with pytest.raises(ValueError, match="noise"):
        RulesConfig(noise=1.5)


def test_through_is_kept_for_the_way_there_not_for_the_goal():
    """'go to a without going through b' means ¬b U a; F(a ∧ ¬b) (just not in b at a) never says it."""
    dom = load_domain("drone")
    _, outs = _paraphrases(dom, "F(red_room & !green_room)")
    assert outs and not any("through green" in _collapse(dom, p.text) for p in outs)
    _, outs = _paraphrases(dom, "!green_room U red_room")
    assert any("through green" in _collapse(dom, p.text) for p in outs)
