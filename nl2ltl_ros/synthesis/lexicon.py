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
#: ... and after a goal that is a room of a partition (rules paraphraser): stopping once in it
ENDINGS_INSIDE = ("and stop after entering", "and stop once inside", "and stop after you enter it",
                  "and stop as soon as you are in it", "and stop once you are inside")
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
    "landmark", "floor", "level", "do", "don't", "skipping", "ignoring", "leaving", "except",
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
    """The -ing form of a verb phrase's first word (``bring the chair`` → ``bringing the chair``),
    and of the verb after each " and " (``get the chair and push it`` → ``getting … and pushing it``)."""
    if " and " in verb_phrase:
        return " and ".join(gerund(part) for part in verb_phrase.split(" and "))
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


# --- set complements and room partitions (see complements.py) -----------------------------
#: colour adjectives: a room named "the <colour> room" may be called by the colour alone
COLOURS = frozenset({"red", "blue", "green", "yellow", "orange", "purple", "pink", "white", "black",
                     "brown", "grey", "gray", "violet", "cyan", "magenta"})
COLOUR_NOUNS = ("colour", "color")
COLOURED = ("coloured", "colored")
#: "any non {x} {noun}" said by the values it keeps ({rest_and}, {rest_or}) ...
COMPLEMENT_LISTED = (
    "the {rest_and} {noun}", "only the {rest_and} {noun}", "{rest_and} {noun}", "only {rest_and} {noun}",
    "any {rest_or} {one}", "all {noun} that are {rest_or}", "every {one} that is {rest_or}",
    "{noun} that are {rest_or}", "all the {rest_and} {noun}", "all {rest_and} {noun}", "every {rest_or} {one}",
    "any {one} that is {rest_or}", "{rest_and} {noun} only", "just the {rest_and} {noun}",
)
#: ... or by excepting {x}
COMPLEMENT_EXCEPTED = (
    "{noun} of any {colour} but {x}", "{noun} of any {colour} other than {x}", "{noun} of any {colour} except {x}",
    "all the {noun} but the {x} ones", "all {noun} except {x} ones", "everything except the {x} {noun}",
    "all {noun} apart from the {x} ones", "all {noun} save the {x} ones", "all but {x} {noun}",
    "all {noun} that are not {x} in {colour}", "any {one} that is not {x}", "any {one} that isn't {x}",
    "all non {x} {noun}", "every {one} except the {x} ones", "anything that is not {x}",
    "all {noun} other than {x} {noun}", "every {one} whose {colour} is not {x}", "the non {x} {noun}",
    "all {noun} except those that are {x}", "any {one} unless it is {x}",
)
#: "any {noun}" of an attribute with values: every value, or no value singled out
UNIVERSE_NPS = (
    "all the {coloured} {noun}", "any {coloured} {one}", "every {coloured} {one}", "all {coloured} {noun}",
    "{noun} of any {colour}", "{noun} of every {colour}", "{noun} of all {colour}s",
    "any {one} , whatever its {colour}", "the {all_and} {noun}", "all {all_and} {noun}",
    "{coloured} {noun}", "every {one} regardless of {colour}", "all {noun} no matter the {colour}",
)
#: a sentence said of every {noun}, with {x} excepted after it ({s} the sentence) ...
EXCEPTION_CLAUSES = (
    ", but leave the {x} ones", ", except the {x} ones", ", but not the {x} ones", ", ignoring the {x} ones",
    ", and ignore the {x} {noun}", ", skipping the {x} ones", ", apart from the {x} ones",
    ", but leave any {x} {one} alone", ", except for {x} {noun}", ", unless they are {x}",
    ", as long as they are not {x}", ", but not if they are {x}", ". leave the {x} ones", ". ignore any {x} {one}",
    ", but skip the {x} {noun}", ", other than the {x} ones", "but leave the {x} {noun} where they are",
    ". do not touch the {x} ones",
)
#: ... or before it
EXCEPTION_OPENERS = (
    "ignore the {x} {noun} and {s}", "leave the {x} ones and {s}", "skipping the {x} {noun} , {s}",
    "except for the {x} ones , {s}", "ignoring any {x} {one} , {s}", "do not touch the {x} {noun} ; {s}",
    "leaving the {x} ones alone , {s}",
)
#: words that carry an exception's logic: never typo'd in domains that say them
EXCEPTION_WORDS = frozenset({"ignore", "ignoring", "skip", "skipping", "unless", "other", "apart", "save",
                             "except", "ones", "not", "isn't", "only", "but", "alone"})
#: a room of a partition other than b ({b} its referring expression, {c} its colour, {room} its noun)
NOT_ROOM = ("any {room} except {b}", "any {room} other than {b}", "a {room} other than {b}", "any {room} but {b}",
            "any other {room} than {b}", "the {room}s other than {b}")
NOT_ROOM_ADJ = ("the {room} that is not {c}", "the non {c} {room}", "a {room} that is not {c}",
                "the {room} that isn't {c}", "any {room} that is not {c}", "a non {c} {room}",
                "the {room} which is not {c}")
#: generic words for the object an AP's action moves ("push the chair …" → "push the object …")
GENERIC_OBJECTS = ("the object", "the item", "the thing")
