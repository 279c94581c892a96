"""The lifted pattern library: the datasets' structures are in it; per-reference-count subsets."""

from __future__ import annotations

import pytest

from nl2ltl_ros.domain import load_domain
from nl2ltl_ros.lifted.patterns import MAX_REFERENCES, PLACEHOLDERS, lifted_domain
from nl2ltl_ros.ltl.ast import atoms, rename_atoms


@pytest.mark.parametrize("k", range(1, MAX_REFERENCES + 1))
def test_k_reference_formulas_use_exactly_the_first_k_placeholders(k):
    forms = lifted_domain(k).formulas
    assert forms
    assert all(atoms(f) == set(PLACEHOLDERS[:k]) for f in forms)


@pytest.mark.parametrize("name", ["drone", "cleanup", "pick"])
def test_every_dataset_structure_is_a_library_pattern(name):
    library = set(lifted_domain().formulas)
    for s in load_domain(name).structures:
        assignment = s.assignments()[0]
        f = s.instantiate(assignment)
        # lift by the formula's own atom order: some renaming onto the placeholders is in the library
        names = sorted(atoms(f))
        import itertools

        assert any(rename_atoms(f, dict(zip(names, perm))) in library
                   for perm in itertools.permutations(PLACEHOLDERS[:MAX_REFERENCES], len(names))), s.name


def test_lifted_is_a_builtin_domain_name():
    assert load_domain("lifted") is lifted_domain()
