"""English realisations of each :mod:`.frames` idiom.

Templates use the slot language of :class:`~.realise.Realiser` (``{a}`` a
referring expression, ``{go:a}`` "go to a", ``{going:a}``, ``{avoid:a}``,
``{then}``, …).  The first template of each frame is the structured English
that back-translation writes; the rest are paraphrases.

Order rule, checked by ``test/synthesis/test_meaning.py``: in a ``sequence``
template ``a`` happens first, so ``b`` may be mentioned first only after
"before", "after", "via", "through", "but … first" or "once".  Templates that
put an avoided place before the goal (``avoid_until``) always negate it.
"""

from __future__ import annotations

PHRASEBOOK: dict[str, tuple[str, ...]] = {
    "visit": (
        "{go:a}", "eventually {go:a}", "{go:a} eventually", "{go:a} at some point",
        "your destination is {a}", "{a}", "find your way to {a}", "{go:a} now",
    ),
    "sequence": (
        "{go:a} , {then} {go:b}",
        "{go:a} first , {then} {go:b}",
        "first {go:a} , {then} {go:b}",
        "{go:a} and {go:b} afterwards",
        "{go:a} before {going:b}",
        "before {going:b} , {go:a}",
        "before you {go:b} , {go:a}",
        "{go:b} after {going:a}",
        "after {going:a} , {go:b}",
        "once you {reach:a} , {go:b}",
        "{go:b} via {a}",
        "{go:b} through {a}",
        "{go:b} by way of {a}",
        "go through {a} to {b}",
        "pass through {a} on the way to {b}",
        "{go:b} , but {go:a} first",
        "{go:b} , but make sure to go through {a} first",
        "{a} , then {b}",
        "{a} first , then {b}",
        "start with {a} and then {go:b}",
        "go from {a} to {b}",
        "{go:a} , {then} {b}",
        "{go:a} and then to {b}",
        "{go:a} , and then {b} at last",
    ),
    "chain": ("{chain}",),
    "visit_while_not": (
        "{go:a} , and {avoid:b}",
        "{go:a} while {avoiding:b}",
        "{go:a} {without:b}",
        "{avoid:b} and {go:a}",
        "{go:a} but {avoid:b}",
        "{avoid:b} while {going:a}",
        "{go:a} , {avoiding:b}",
        "{without:b} , {go:a}",
        "{go:a} and do not {enter:b}",
        "do not {enter:b} , {go:a}",
    ),
    "visit_avoid_always": (
        "{go:a} , and {never:b}",
        "{go:a} but {never:b}",
        "{never:b} , and {go:a}",
        "{go:a} without ever {entering:b}",
        "{go:a} and {avoid:b} at all times",
        "{go:a} while always {avoiding:b}",
        "always {avoid:b} and {go:a}",
        "{go:a} {without:b}",
        "{without:b} , {go:a}",
        "{go:a} while {avoiding:b}",
        "{avoid:b} and {go:a}",
        "{go:a} , {avoiding:b} the whole way",
        "{go:a} but do not {enter:b} at any point",
        "do not {enter:b} , just {go:a}",
    ),
    "visit_within": (
        "{go:a} , and always {stay:b}",
        "{stay:b} and {go:a}",
        "{go:a} while {staying:b}",
        "{go:a} without leaving {b}",
        "{go:a} , but never leave {b}",
        "always {stay:b} while {going:a}",
        "without leaving {b} , {go:a}",
        "never leave {b} , and {go:a}",
        "{go:a} , {staying:b} the whole time",
        "{stay:b} the whole time and {go:a}",
        "do not leave {b} while {going:a}",
    ),
    "avoid_until": (
        "{avoid:a} until you {reach:b}",
        "{avoid:a} until {reaching:b}",
        "do not {enter:a} until you {reach:b}",
        "do not {enter:a} before {reaching:b}",
        "{go:b} , but do not {enter:a} before that",
        "{go:b} without {entering:a} first",
        "{go:b} {without:a} ; after that you may go to {a}",
        "before {reaching:b} , {avoid:a}",
        "{avoid:a} until you have reached {b}",
        "{avoid:a} until {b}",
        "{go:b} while {avoiding:a} , and only then may you go to {a}",
        "do not {enter:a} until you are at {b}",
        "{go:b} first , and do not {enter:a} on the way",
        "{go:b} , {avoiding:a} until you get there",
    ),
    "stay_until": (
        "{stay:a} until you {reach:b}",
        "{stay:a} until {reaching:b}",
        "do not leave {a} until you {reach:b}",
        "remain at {a} until you {reach:b}",
    ),
    "either_then": (
        "{go:a} or {go:b} , {then} {go:c}",
        "{go_or:a,b} , {then} {go:c}",
        "{go:c} via {np_or:a,b}",
        "{go:c} through either {a} or {b}",
        "go through {np_or:a,b} to {c}",
        "before {going:c} , {go_or:a,b}",
        "after {going_or:a,b} , {go:c}",
        "first {go_or:a,b} , {then} {go:c}",
        "{go:c} , but first {go:a} or {go:b}",
        "visit either {a} or {b} before {going:c}",
        "{np_or:a,b} , then {c}",
        "pass through {np_or:a,b} on the way to {c}",
        "{go_or:a,b} and then to {c}",
        "go from {np_or:a,b} to {c}",
    ),
    "never": (
        "{never:a}", "{avoid:a} at all times", "always {avoid:a}", "do not ever {enter:a}",
    ),
    "always_in": (
        "always {stay:a}", "{stay:a} at all times", "never leave {a}", "{stay:a} the whole time",
    ),
    "repeatedly": (
        "{go:a} again and again", "keep {going:a} forever", "visit {a} infinitely often",
        "keep returning to {a}",
    ),
}
