"""Domain files: a template may use only slot letters and the domain's APs; membership without
enumerating the formula set; commands naming five places lift to five placeholders."""

from __future__ import annotations

import subprocess
import sys

import pytest

from nl2ltl_ros.domain import DomainError, domain_from_dict, load_domain
from nl2ltl_ros.lifted.domain_patterns import allowed_lifted
from nl2ltl_ros.lifted.grounding import lift
from nl2ltl_ros.lifted.patterns import PLACEHOLDERS

BAD = """
name: bad
atomic_propositions:
  - {name: pier, phrase: the pier}
  - {name: chapel, phrase: the chapel}
structures:
  - {name: visit, template: "F a"}
  - {name: glued, template: "Fa"}
"""


def test_a_template_atom_that_is_neither_a_slot_nor_an_ap_is_refused_by_name():
    import yaml

    with pytest.raises(DomainError, match=r"structure 'glued': template atom 'Fa' is neither a slot letter"):
        domain_from_dict(yaml.safe_load(BAD))


def test_the_cli_refuses_a_bad_domain_file_in_one_line_with_exit_2(tmp_path):
    p = tmp_path / "bad.yaml"
    p.write_text(BAD)
    out = subprocess.run([sys.executable, "-m", "nl2ltl_ros.cli", "ltl", "--domain", str(p), "F pier"],
                         capture_output=True, text=True)
    assert out.returncode == 2
    lines = out.stderr.strip().splitlines()
    assert len(lines) == 1 and "glued" in lines[0] and "'Fa'" in lines[0]


@pytest.mark.parametrize("name", ["drone", "cleanup", "pick", "office"])
def test_membership_by_matching_agrees_with_the_formula_set(name):
    d = load_domain(name)
    assert all(d.contains(f) for f in d.formulas)
    lifted_other = [s.instantiate(dict(zip(s.placeholders, reversed(d.atom_names)))) for s in d.structures]
    for f in lifted_other:
        assert d.contains(f) == (f in d.formula_set)


def test_five_places_lift_to_five_placeholders_and_the_domain_allows_them():
    harbour = load_domain("harbour")
    cmd = lift("visit the pier , the chapel , the lighthouse , the boathouse and the dry dock in any order", harbour)
    assert not cmd.problems and cmd.references == 5
    assert list(cmd.mapping) == list(PLACEHOLDERS)
    assert cmd.mapping["alpha"] == "pier" and cmd.mapping["echo"] == "dry_dock"
    assert allowed_lifted(harbour, 5).from_domain
