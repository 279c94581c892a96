"""The target domain's own structures decide between the library's readings."""

from __future__ import annotations

from nl2ltl_ros.domain import load_domain
from nl2ltl_ros.lifted.domain_patterns import allowed_lifted
from nl2ltl_ros.lifted.patterns import lifted_domain
from nl2ltl_ros.ltl.infix import parse_infix


def _printed(domain: str, k: int) -> set[str]:
    lib = lifted_domain()
    return {lib.print(f, "infix") for f in allowed_lifted(load_domain(domain), k).formulas}


def test_each_dataset_keeps_its_own_convention_for_go_without():
    drone, cleanup = _printed("drone", 2), _printed("cleanup", 2)
    assert "F ( alpha & ! ( bravo ) )" in drone and "F ( alpha ) & G ( ! ( bravo ) )" not in drone
    assert "F ( alpha ) & G ( ! ( bravo ) )" in cleanup and "F ( alpha & ! ( bravo ) )" not in cleanup
    # mention order is free: both orders of a sequence are allowed
    assert {"F ( alpha & F ( bravo ) )", "F ( bravo & F ( alpha ) )"} <= drone


def test_a_fixed_ap_left_unsaid_gets_the_next_placeholder():
    allowed = allowed_lifted(load_domain("pick"), 1)
    (f,) = allowed.formulas
    assert f == parse_infix("G((bravo U !alpha) & F alpha)")
    assert allowed.implicit[f] == {"bravo": "scan"}


def test_no_structure_for_k_falls_back_to_the_library():
    allowed = allowed_lifted(load_domain("drone"), 3)
    assert not allowed.from_domain
    assert set(allowed.formulas) == set(lifted_domain(3).formulas)


def test_refinements_map_the_library_reading_onto_the_domain_convention():
    from nl2ltl_ros.lifted.domain_patterns import refinements

    cleanup = allowed_lifted(load_domain("cleanup"), 2).formulas
    # drone's "go to a without b" is cleanup's F a & G !b, never the sequence
    assert refinements(parse_infix("F(alpha & !bravo)"), cleanup) == [parse_infix("F alpha & G !bravo")]
    # an allowed formula refines itself (equivalent first)
    seq = parse_infix("F(alpha & F bravo)")
    assert refinements(seq, cleanup) == [seq]
    # unordered visits are refined by both orders of the sequence; nothing refines a patrol
    both = set(refinements(parse_infix("F alpha & F bravo"), cleanup))
    assert both == {seq, parse_infix("F(bravo & F alpha)")}
    assert refinements(parse_infix("G F alpha & G F bravo"), cleanup) == []


def test_an_equivalent_structure_written_in_another_shape_is_found():
    """A domain may write ordered visit as (!b U a) & F b; the catalogue's
    F(a & F b) & (!b U a) is found equivalent (lasso-word filter, then Spot)."""
    from nl2ltl_ros.domain import domain_from_dict
    from nl2ltl_ros.lifted.domain_patterns import refinements

    dom = domain_from_dict({"name": "two", "atomic_propositions": [{"name": "pier", "phrase": "the pier"},
                                                                    {"name": "chapel", "phrase": "the chapel"}],
                            "structures": [{"name": "ordered", "template": "(!b U a) & F b"},
                                           {"name": "sequence", "template": "F(a & F b)"}]})
    allowed = allowed_lifted(dom, 2).formulas
    reading = parse_infix("F(alpha & F bravo) & (!bravo U alpha)")
    equal, stronger = refinements(reading, allowed, split=True)
    assert equal == [parse_infix("(!bravo U alpha) & F bravo")]
    assert parse_infix("F(alpha & F bravo)") not in equal + stronger  # weaker: never a refinement
