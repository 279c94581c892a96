"""A generic list of referring expressions for lifted synthesis.

Lifted training needs commands about many kinds of places and things, not one
domain's: these pseudo-domain APs (a house, a hospital, a warehouse yard, a
campus) give the synthesizer names with colours, numbers, ordinals and
descriptions.  They are deliberately disjoint from every shipped domain and from
``config/domains/office.yaml`` (the held-out test domain), so a held-out figure
never benefits from a name seen in training.
"""

from __future__ import annotations

#: (name, head phrase, extra descriptions, tag)
GENERIC_REFERENCES: tuple[tuple[str, str, tuple[str, ...], str], ...] = (
    ("garage", "the garage", ("the car garage",), "place"),
    ("garden", "the garden", ("the back garden", "the yard"), "place"),
    ("basement", "the basement", ("the cellar", "the lowest level"), "floor"),
    ("roof", "the roof", ("the rooftop", "the roof deck"), "floor"),
    ("pharmacy", "the pharmacy", ("the drug store",), "place"),
    ("ward_4", "ward 4", ("ward four", "the fourth ward"), "place"),
    ("loading_dock", "the loading dock", ("the dock", "the truck bay"), "place"),
    ("aisle_7", "aisle 7", ("aisle seven", "the seventh aisle"), "place"),
    ("cold_storage", "the cold storage", ("the freezer room", "the refrigerated zone"), "place"),
    ("white_tent", "the white tent", ("the tent painted white",), "place"),
    ("black_gate", "the black gate", ("the gate painted black",), "place"),
    ("silver_van", "the silver van", ("the van",), "object"),
    ("brown_box", "the brown box", ("the cardboard box",), "object"),
    ("pink_zone", "the pink zone", ("the pink area", "the zone marked pink"), "place"),
    ("cyan_room", "the cyan room", ("the cyan area", "the room painted cyan"), "place"),
    ("helipad", "the helipad", ("the landing pad",), "place"),
    ("level_5", "level 5", ("level five", "the fifth level"), "floor"),
    ("tower_2", "tower 2", ("tower two", "the second tower"), "place"),
    ("parking_lot", "the parking lot", ("the car park",), "place"),
    ("fountain", "the fountain", ("the water fountain",), "place"),
)


def generic_domain_dict(structures: list[dict], name: str = "generic") -> dict:
    """A pseudo-domain file over the generic references with the given structures."""
    aps = [{"name": n, "phrase": phrase, "descriptions": [phrase, *extra], "tags": [tag]}
           for n, phrase, extra, tag in GENERIC_REFERENCES]
    return {"name": name, "description": "generic referring expressions for lifted synthesis",
            "raw_syntax": "infix", "atomic_propositions": aps, "structures": structures}
