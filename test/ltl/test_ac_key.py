"""ac_key: equal exactly up to the order, grouping and repetition of ∧ / ∨ operands."""

from __future__ import annotations

from nl2ltl_ros.ltl import ac_key, equivalent, parse_infix


def _same(a: str, b: str) -> bool:
    return ac_key(parse_infix(a)) == ac_key(parse_infix(b))


def test_commuted_regrouped_and_repeated_operands_share_a_key():
    assert _same("F((a | b) & F c)", "F(F c & (b | a))")
    assert _same("(a & b) & c", "c & (b & a)")
    assert _same("G(a | a | b)", "G(b | a)")
    assert _same("!(x & y) U z", "!(y & x) U z")


def test_different_meanings_never_share_a_key():
    for a, b in [("a U b", "b U a"), ("F(a & F b)", "F(b & F a)"), ("a & (b | c)", "(a & b) | c"),
                 ("a -> b", "b -> a"), ("F a & G b", "F b & G a"), ("X a", "F a"), ("a & b", "a | b")]:
        assert not _same(a, b), (a, b)
        assert not equivalent(parse_infix(a), parse_infix(b))  # the key never joins what Spot parts


def test_equal_keys_are_spot_equivalent_on_random_reorderings():
    import random

    rng = random.Random(0)
    atoms = ["a", "b", "c", "d"]
    for _ in range(40):
        ops = [rng.choice(["&", "|"]) for _ in range(3)]
        xs = rng.sample(atoms, 4)
        f = f"F({xs[0]} {ops[0]} ({xs[1]} {ops[0]} G {xs[2]})) {ops[1]} {xs[3]}"
        g = f"{xs[3]} {ops[1]} F((G {xs[2]} {ops[0]} {xs[1]}) {ops[0]} {xs[0]})"
        assert _same(f, g)
        assert equivalent(parse_infix(f), parse_infix(g))
