"""The LTL core: immutable formulas, one grammar, parsers and printers for every
syntax, Spot bridge and an independent trace evaluator.  Pure Python (+ Spot)."""

from .ast import (
    FALSE, TRUE, Atom, Binary, Constant, F, Formula, G, Implies, Not, Or, And, Unary, Until, X,
    ac_key, atoms, children, depth, rename_atoms, size, subformulas, substitute,
)
from .canonical import CanonicalStyle, normalize, parse_canonical, print_canonical
from .errors import LTLSyntaxError
from .grammar import OP_SPECS, Op
from .incremental import END
from .infix import SPOT_STYLE, InfixStyle, parse_infix, print_infix
from .prefix import parse_prefix, print_prefix
from .limits import MAX_DEPTH, MAX_NODES, FormulaTooLargeError
from .spot_bridge import equivalent, from_spot, parse_spot, to_spot, to_spot_string
from .trace import evaluate, evaluate_positions

__all__ = [
    "MAX_DEPTH", "MAX_NODES", "FormulaTooLargeError", "parse_spot",
    "And", "Atom", "Binary", "CanonicalStyle", "Constant", "END", "F", "FALSE", "Formula", "G",
    "Implies", "InfixStyle", "LTLSyntaxError", "Not", "OP_SPECS", "Op", "Or", "SPOT_STYLE", "TRUE",
    "Unary", "Until", "X", "ac_key", "atoms", "children", "depth", "equivalent", "evaluate",
    "evaluate_positions", "from_spot", "normalize", "parse_canonical", "parse_infix",
    "parse_prefix", "print_canonical", "print_infix", "print_prefix", "rename_atoms", "size",
    "subformulas", "substitute", "to_spot", "to_spot_string",
]
