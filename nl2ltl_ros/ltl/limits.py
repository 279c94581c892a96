"""Size bounds of every LTL stage (parsing, rewriting, printing, encoding).

The formulas a robot gets are small (the datasets' largest has 15 nodes), but
a hostile or broken sender can nest thousands of brackets or chain ``<->``,
whose rewriting into the core grammar doubles the formula at every level.  Every
parser and the Spot bridge check these bounds *before* building anything, so no
stage can recurse past Python's stack or grow exponentially.
"""

from __future__ import annotations

#: deepest parse nesting (brackets, operator chains): well below Python's recursion limit,
#: which every recursive stage downstream (printing, evaluation, the MILP encoding) shares
MAX_DEPTH = 100
#: most nodes a formula may have after rewriting into the core grammar
MAX_NODES = 5000


class FormulaTooLargeError(ValueError):
    """A formula over :data:`MAX_DEPTH` or :data:`MAX_NODES` (or a caller's smaller bound)."""


def too_deep(limit: int) -> str:
    return f"formula nested deeper than {limit} levels"


def too_large(nodes: int, limit: int) -> str:
    return f"formula has {nodes} nodes after rewriting into the core grammar (limit {limit})"
