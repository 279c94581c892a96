"""Coverage round 19: wordings the rules paraphraser gained, and where it must not say them.

* the room the robot starts in ("leave the red room and go to a"): said of a visit in a room
  partition only, never of the goal, and the label keeps no trace of it;
* two imperatives side by side ("go to a , go to b"), in the order they happen;
* "and stop once inside" after a goal that is a room of a partition;
* "go to b and make sure to go through a" (a first);
* two-step AP actions with a pronoun ("get the chair and push it into the blue room").
"""

from __future__ import annotations

import re

from nl2ltl_ros.domain import load_domain
from nl2ltl_ros.ltl import parse_infix
from nl2ltl_ros.synthesis import backtranslate
from nl2ltl_ros.synthesis import lexicon as lx
from nl2ltl_ros.synthesis.paraphrase.rules import RulesConfig, RulesParaphraser
from nl2ltl_ros.synthesis.realise import RandomChoice, Realiser

ROOMS = ("blue", "red", "yellow", "green")
START = re.compile(r"\b(?:leave|exit|get out of) (?:the )?(?:room painted )?(\w+)|\bfrom (?:the )?(?:room painted )?(\w+)")
INSIDE = ("stop after entering", "stop once inside", "stop after you enter it", "stop as soon as you are in it",
          "stop once you are inside")


def _outputs(domain, text, n=120, seeds=range(4), **cfg):
    f = parse_infix(text)
    out = []
    for seed in seeds:
        para = RulesParaphraser(domain, RulesConfig(seed=seed, noise=0.0, **cfg))
        out += para.paraphrase(backtranslate(f, domain), f, n)
    return f, out


def _start_colour(text: str):
    """The colour after "leave / exit / get out of / from" (the room the command starts in), or None."""
    m = START.search(text)
    word = m and (m.group(1) or m.group(2))
    return word if word in ROOMS else None


def test_a_visit_may_name_the_room_it_starts_in_and_never_the_goal():
    dom = load_domain("cleanup")
    f, outs = _outputs(dom, "F blue_room")
    starts = [p for p in outs if re.search(r"\b(leave|exit|get out of)\b|from where you are", p.text)]
    assert len(starts) >= 10, "the start-room wordings should appear"
    assert any(_start_colour(p.text) in ("red", "yellow", "green") for p in starts)
    for p in outs:
        assert p.formula == f  # where it starts adds nothing to the formula
        assert _start_colour(p.text) != "blue", p.text  # the goal is never the room it leaves


def test_a_sequence_never_names_a_start_room_and_side_by_side_keeps_the_order():
    dom = load_domain("cleanup")
    f, outs = _outputs(dom, "F(yellow_room & F blue_room)", n=200, seeds=range(6))
    for p in outs:
        assert not re.search(r"\b(leave|exit|get out of)\b|from where you are", p.text), p.text
        assert p.formula == f
    # "go to the yellow room , go to the blue room": two imperatives, no connective, in order
    verbs = "|".join(sorted({m[0].split()[0] for m in lx.MOVE + lx.MOVE_ENCLOSED}))
    side = [p.text for p in outs if re.search(rf"\byellow( room| area)? ,? ?({verbs})\b.*\bblue\b", p.text)
            and not re.search(r"\b(and|from|then|subsequently|after|before|via|through|by|first|once|next|later)\b", p.text)]
    assert side, "side-by-side sequences should appear"


def test_a_chair_task_says_the_chair_with_a_pronoun_and_keeps_its_goal():
    dom = load_domain("cleanup")
    f, outs = _outputs(dom, "F(red_room & F green_room_with_chair)")
    pronoun = [p for p in outs if re.search(r"\band (push|bring|take) it (into|to) the green room", p.text)]
    assert pronoun and all(p.formula == f for p in pronoun)
    assert not [p for p in outs if re.search(r"\b(leave|exit|get out of)\b", p.text)]  # start room: visits only


def test_no_start_room_and_no_draw_in_a_domain_of_mixed_places():
    dom = load_domain("drone")
    for text in ("F blue_room", "F(blue_room & F green_room)"):
        f, outs = _outputs(dom, text, n=60, seeds=range(2))
        assert not [p for p in outs if re.search(r"from where you are|\bleave the room you are in\b", p.text)]
        _, off = _outputs(dom, text, n=60, seeds=range(2), start_room=0.0)
        assert [p.text for p in outs] == [p.text for p in off]  # the drone corpus is unchanged


def test_stop_once_inside_only_after_a_room_of_a_partition():
    cleanup = RulesParaphraser(load_domain("cleanup"))
    inside = {f"and {e}" for e in INSIDE}
    assert inside <= set(cleanup.endings(parse_infix("F(yellow_room & F blue_room)")))
    assert not inside & set(cleanup.endings(parse_infix("F(red_room & F blue_room_with_chair)")))
    drone = RulesParaphraser(load_domain("drone"))
    assert drone.endings(parse_infix("F blue_room")) == lx.ENDINGS
    f, outs = _outputs(load_domain("cleanup"), "F blue_room", n=200, seeds=range(6), ending=0.5)
    assert any(any(e in p.text for e in INSIDE) and p.formula == f for p in outs)


def test_make_sure_to_go_through_names_the_first_room():
    f, outs = _outputs(load_domain("cleanup"), "F(yellow_room & F blue_room)", n=200, seeds=range(6))
    hits = [p for p in outs if "make sure" in p.text and "first" not in p.text]
    assert hits, "go to b and make sure to go through a should appear"
    for p in hits:
        assert re.search(r"make sure (to|you) (go|pass) through (the )?(room painted )?yellow", p.text), p.text


def test_the_gerund_of_a_two_step_action_turns_both_verbs():
    assert lx.gerund("get the chair and push it into the blue room") == "getting the chair and pushing it into the blue room"
    assert lx.gerund("take the chair to the blue room") == "taking the chair to the blue room"


def test_start_slot_never_picks_a_named_room_and_needs_a_partition():
    dom = load_domain("cleanup")
    import random
    r = Realiser(dom, RandomChoice(random.Random(0)))
    seen = {r.fill("leave {start:a,b}", {"a": "blue_room", "b": "red_room"}) for _ in range(60)}
    assert seen == {s for s in seen if "blue" not in s and "red" not in s} and len(seen) > 2
    assert not Realiser(load_domain("drone")).fillable("leave {start:a}", {"a": "blue_room"})
