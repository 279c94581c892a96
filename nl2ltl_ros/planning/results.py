"""Typed planner results.

A :class:`PlanResult` always carries arrays of fixed rank, empty when there is
no plan: ``times (T+1,)``, ``states (T+1, 12)``, ``inputs (T, 6)``.  The plan is
a lasso: knots ``0..T-1`` are the trace positions and ``states[T] ==
states[loop_index]``, so the trajectory repeats ``loop_index..T`` forever.
"""

from __future__ import annotations

import enum
import math
from dataclasses import dataclass, field

import numpy as np


class PlanStatus(enum.Enum):
    OPTIMAL = "optimal"  # solved to the configured MIP gap and verified
    FEASIBLE = "feasible"  # a verified plan, optimality not proven (time limit)
    INFEASIBLE = "infeasible"  # no plan exists (pre-check or solver proof)
    TIMEOUT = "timeout"  # time limit hit before any plan was found
    ERROR = "error"  # bad request, solver failure, or a plan that failed verification

    @property
    def ok(self) -> bool:
        return self in (PlanStatus.OPTIMAL, PlanStatus.FEASIBLE)


def _empty(*shape: int) -> np.ndarray:
    return np.zeros(shape)


@dataclass
class PlanResult:
    """Outcome of one :meth:`Planner.plan` call."""

    status: PlanStatus
    reason: str
    formula: str = ""
    times: np.ndarray = field(default_factory=lambda: _empty(0))
    states: np.ndarray = field(default_factory=lambda: _empty(0, 12))
    inputs: np.ndarray = field(default_factory=lambda: _empty(0, 6))
    loop_index: int = -1
    objective: float = math.nan
    solve_time: float = 0.0
    build_time: float = 0.0
    num_binaries: int = 0
    num_variables: int = 0
    num_constraints: int = 0
    verified: bool = False
    violations: list = field(default_factory=list)
    horizon: int = 0
    dt: float = 0.0

    @property
    def ok(self) -> bool:
        return self.status.ok

    @property
    def positions(self) -> np.ndarray:
        """``(T+1, 3)`` knot positions."""
        return self.states[:, :3]

    def summary(self) -> str:
        head = f"{self.status.value.upper()}: {self.reason}"
        if not self.ok:
            return head
        lines = [
            head,
            f"  formula   {self.formula}",
            f"  horizon   T={self.horizon} x dt={self.dt:g} s, loop back to step {self.loop_index}",
            f"  objective {self.objective:.4g} (L1 control effort)",
            f"  solver    {self.solve_time:.3f} s solve + {self.build_time:.3f} s build, "
            f"{self.num_binaries} binaries, {self.num_variables} variables",
            f"  verified  {self.verified}",
            f"  start     {np.round(self.positions[0], 3).tolist()}",
            f"  end       {np.round(self.positions[-1], 3).tolist()}",
        ]
        return "\n".join(lines)

    def to_dict(self) -> dict:
        """JSON-ready dict (arrays as nested lists, NaN as None)."""
        def num(x):
            return None if x is None or (isinstance(x, float) and not math.isfinite(x)) else x

        return {
            "status": self.status.value,
            "reason": self.reason,
            "formula": self.formula,
            "horizon": self.horizon,
            "dt": self.dt,
            "loop_index": self.loop_index,
            "objective": num(float(self.objective)),
            "solve_time": self.solve_time,
            "build_time": self.build_time,
            "num_binaries": self.num_binaries,
            "num_variables": self.num_variables,
            "num_constraints": self.num_constraints,
            "verified": self.verified,
            "violations": list(self.violations),
            "times": np.asarray(self.times).tolist(),
            "states": np.asarray(self.states).tolist(),
            "inputs": np.asarray(self.inputs).tolist(),
        }
