"""Word tables for robot commands, shared by back-translation and the rules paraphraser.

Every list is a set of interchangeable phrasings of ONE meaning; the first entry
is the plain structured-English choice that back-translation uses, the rest are
what the rules paraphraser samples from.  Nothing here names a domain's APs:
the domain YAML supplies referring expressions and AP actions.

Verb entries are ``(base, gerund)`` pairs so one entry fills both
"go to X" and "before going to X".
"""

from __future__ import annotations

#: reach a place (imperative / gerund); the object is a noun phrase
MOVE = (
    ("go to", "going to"), ("head to", "heading to"), ("move to", "moving to"),
    ("navigate to", "navigating to"), ("proceed to", "proceeding to"),
    ("travel to", "traveling to"), ("make your way to", "making your way to"),
    ("get to", "getting to"), ("visit", "visiting"), ("reach", "reaching"),
    ("head over to", "heading over to"), ("fly to", "flying to"), ("go directly to", "going directly to"),
    ("go straight to", "going straight to"), ("move towards", "moving towards"), ("advance to", "advancing to"),
)
#: entering makes sense for enclosed places only (rooms, areas), see ``is_enclosed``
MOVE_ENCLOSED = (("enter", "entering"), ("move into", "moving into"), ("walk into", "walking into"),
                 ("go into", "going into"))
#: changing level makes sense for storeys only (floors, levels), see ``ON_NOUNS``
MOVE_LEVEL = (("go up to", "going up to"), ("go down to", "going down to"),
              ("take the stairs to", "taking the stairs to"), ("fly up to", "flying up to"),
              ("fly down to", "flying down to"))

#: "until you X b" / "once you X a": arriving, base form after "you"
ARRIVE = ("reach", "get to", "arrive at", "make it to", "are at", "go to", "have reached")
ARRIVING = ("reaching", "getting to", "arriving at", "making it to", "going to")
#: "if you X b" / "until after you X b": having arrived (after "you")
REACHED = ("reached", "have reached", "got to", "arrived at", "have been to", "'ve gone to", "have gone to")
#: "you may X a or Y" once a wait is over: what the robot may then do besides going on
OR_DONE = ("or stay there", "or be done", "or just stay put", "or stop there")

#: keep out of a place (imperative / gerund)
AVOID = (
    ("avoid", "avoiding"), ("stay away from", "staying away from"),
    ("keep away from", "keeping away from"), ("steer clear of", "steering clear of"),
    ("stay out of", "staying out of"), ("keep out of", "keeping out of"),
)
#: "do not X b" (base form after a negation)
ENTER = ("go to", "enter", "go into", "visit", "pass through", "go through", "set foot in")
ENTERING = ("going to", "entering", "going into", "visiting", "passing through", "going through")
#: "without X b" for a goal that must merely not *be* in b (F(a ∧ ¬b)): no "through", which
#: reads as "on the way" (¬b U a)
VISITING = ("going to", "entering", "going into", "visiting", "being in", "touching")
VISIT = ("go to", "enter", "go into", "visit", "set foot in", "touch")
#: crossing a place on the way somewhere (base form / gerund)
THROUGH = (("go through", "going through"), ("pass through", "passing through"),
           ("travel through", "travelling through"), ("cut through", "cutting through"))

#: never, as an imperative over the whole run
NEVER = ("never go to", "do not ever go to", "never enter", "never visit", "never pass through",
         "always avoid", "at no point go to", "never set foot in")

#: remain within a place (imperative / gerund); ``{prep}`` is in/on by the place's noun
STAY = (("stay {prep}", "staying {prep}"), ("remain {prep}", "remaining {prep}"),
        ("keep to", "keeping to"), ("stay within", "staying within"), ("remain within", "remaining within"))
#: leave a place, after a negation ("do not X b", "without X b")
LEAVE = (("leave", "leaving"), ("navigate away from", "navigating away from"), ("move away from", "moving away from"),
         ("step outside of", "stepping outside of"), ("move outside of", "moving outside of"),
         ("fly out of", "flying out of"), ("go outside", "going outside"))

#: sequencing connective between two clauses ("A, then B"); order-preserving only
THEN = ("and then", "then", "after that", "and after that", "afterwards", "next", "and next",
        "later", "and later", "subsequently", "and finally")

#: words of a domain's name or description that mark a flying robot: only its commands say "fly"
AERIAL_WORDS = frozenset({"drone", "quadrotor", "quadcopter", "uav", "aerial", "multirotor"})

#: places you are "on" rather than "in" (the head noun of the referring expression)
ON_NOUNS = frozenset({"floor", "level", "storey", "story", "table", "roof", "deck"})
#: storeys: you go up or down to them, and they partition a building, so staying on one is
#: keeping off all the others ("avoid the first and third floors" = stay on the second)
LEVEL_NOUNS = frozenset({"floor", "level", "storey", "story"})
#: places you can "enter"
ENCLOSED_NOUNS = frozenset({"room", "area", "space", "zone", "office", "kitchen", "hall", "region"})

#: closings of a command that ends at a goal ("go to a , then b and stop"); no logic in them
ENDINGS = ("and stop", "and stop there", "and wait there")
#: frames whose commands end at a goal, where an ending may follow
ENDS_AT_GOAL = frozenset({"visit", "sequence", "chain", "visit_within", "visit_while_not",
                          "visit_avoid_always", "either_then"})

#: register wrappers; ``{s}`` is a clause that starts with an imperative verb
POLITE = ("please {s}", "{s} , please", "could you {s}", "can you {s}", "would you {s}",
          "i would like you to {s}", "i need you to {s}", "kindly {s}", "would you please {s}")
NARRATIVE = ("you should {s}", "you need to {s}", "your task is to {s}", "the robot should {s}",
             "you must {s}", "i want you to {s}", "the task is to {s}", "you have to {s}")
#: clause openers that are not verbs: a polite wrapper would read badly before them
NON_VERB_OPENERS = frozenset({
    "before", "after", "once", "without", "first", "the", "your", "a", "an", "if", "while",
    "when", "to", "in", "from", "eventually", "always", "never", "at", "any", "every", "all",
    "landmark", "floor", "level", "do", "don't",
})

#: interchangeable content words of robot commands (meaning-preserving substitutions
#: applied to human-template text); multi-word keys are matched first
SYNONYM_GROUPS = (
    ("pick up", "grab", "collect", "take", "pick"),
    ("put", "place", "drop", "deposit", "move"),
    ("crate", "bin", "basket", "box", "container"),
    ("cubes", "blocks", "objects", "items"),
    ("cube", "block", "object", "item"),
    ("look for", "search for", "find", "seek out", "locate"),
    ("scan", "search", "sweep", "survey"),
    ("the table", "the table surface", "the work area", "the table top"),
    ("go to", "head to", "move to", "proceed to", "travel to", "make your way to", "navigate to"),
    ("push", "move", "bring", "shove"),
)

#: words that carry the formula's logic or order: never typo'd or substituted
LOGIC_WORDS = frozenset({
    "not", "never", "without", "avoid", "avoiding", "until", "before", "after", "then", "first",
    "or", "and", "either", "except", "but", "only", "always", "once", "no", "do", "don't",
    "non", "isn't", "all", "any", "every", "via", "through", "leave", "leaving", "stay",
    "finally", "later", "next", "afterwards",
})
ARTICLES = frozenset({"the", "a", "an"})

#: QWERTY neighbours for substitution typos
KEYBOARD_NEIGHBOURS = {
    "a": "qswz", "b": "vghn", "c": "xdfv", "d": "serfcx", "e": "wsdr", "f": "drtgvc",
    "g": "ftyhbv", "h": "gyujnb", "i": "ujko", "j": "huikmn", "k": "jiolm", "l": "kop",
    "m": "njk", "n": "bhjm", "o": "iklp", "p": "ol", "q": "wa", "r": "edft", "s": "awedxz",
    "t": "rfgy", "u": "yhji", "v": "cfgb", "w": "qase", "x": "zsdc", "y": "tghu", "z": "asx",
}

#: irregular gerunds for AP action phrases ("push the chair …" → "pushing the chair …")
IRREGULAR_GERUNDS = {"put": "putting", "get": "getting", "set": "setting", "run": "running",
                     "stop": "stopping", "drop": "dropping", "cut": "cutting", "be": "being"}


def gerund(verb_phrase: str) -> str:
    """The -ing form of a verb phrase's first word (``bring the chair`` → ``bringing the chair``)."""
    first, _, rest = verb_phrase.partition(" ")
    if first in IRREGULAR_GERUNDS:
        ing = IRREGULAR_GERUNDS[first]
    elif first.endswith("ie"):
        ing = first[:-2] + "ying"
    elif first.endswith("e") and not first.endswith(("ee", "ye", "oe")):
        ing = first[:-1] + "ing"
    else:
        ing = first + "ing"
    return f"{ing} {rest}".strip()


def head_noun(noun_phrase: str) -> str:
    """Last word of a referring expression, the noun that picks in/on and enter."""
    words = noun_phrase.split()
    return words[-1] if words else ""
