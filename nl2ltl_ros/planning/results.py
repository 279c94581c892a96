"""Typed planner results.

A :class:`PlanResult` always carries arrays of fixed rank, empty when there is
no plan: ``times (T+1,)``, ``states (T+1, 12)``, ``inputs (T, 6)``.  The plan is
a lasso: knots ``0..T-1`` are the trace positions and ``states[T] ==
states[loop_index]``, so the trajectory repeats ``loop_index..T`` forever.
"""

from __future__ import annotations

import enum
import math
import time
from contextlib import contextmanager
from dataclasses import asdict, dataclass, field
from typing import Optional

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


class ErrorKind(enum.Enum):
    """Why a call ended in ERROR: the first four are the caller's request, the rest ours."""

    MALFORMED_FORMULA = "malformed_formula"
    NOT_A_FORMULA = "not_a_formula"
    UNKNOWN_ATOM = "unknown_atom"
    BAD_START = "bad_start"
    BUILD_FAILED = "build_failed"
    SOLVER_FAILED = "solver_failed"
    VERIFICATION_FAILED = "verification_failed"

    @property
    def is_request_error(self) -> bool:
        return self in (ErrorKind.MALFORMED_FORMULA, ErrorKind.NOT_A_FORMULA, ErrorKind.UNKNOWN_ATOM,
                        ErrorKind.BAD_START)


@dataclass
class Timing:
    """Wall seconds per stage of one call; ``coarse`` is the whole coarse-to-fine pre-plan."""

    parse: float = 0.0
    precheck: float = 0.0
    coarse: float = 0.0
    build: float = 0.0
    solve: float = 0.0
    verify: float = 0.0
    total: float = 0.0

    @contextmanager
    def stage(self, name: str):
        t0 = time.perf_counter()
        try:
            yield
        finally:
            setattr(self, name, getattr(self, name) + time.perf_counter() - t0)

    def where(self, elapsed: Optional[float] = None) -> str:
        """Where the time went, e.g. ``3.00 s coarse plan, 0.40 s building the MILP, 6.60 s in the
        solver``; with ``elapsed`` (the call's wall time so far) the rest is named too."""
        parts = [(self.parse, "parsing"), (self.precheck, "pre-checks"), (self.coarse, "coarse plan"),
                 (self.build, "building the MILP"), (self.solve, "in the solver"), (self.verify, "verifying")]
        if elapsed is not None:
            parts.append((elapsed - sum(t for t, _ in parts), "elsewhere (loading the solver, bookkeeping)"))
        return ", ".join(f"{t:.2f} s {what}" for t, what in parts if t >= 0.005) or "under 5 ms"

    def to_dict(self) -> dict:
        return asdict(self)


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
    error_kind: Optional[ErrorKind] = None  # set exactly when status is ERROR
    timing: Timing = field(default_factory=Timing)
    lower_bound: float = math.nan  # a proven lower bound on the objective (effort bound or solver's dual bound)
    # achieved space robustness [m] of the plan for the formula (NaN without a plan): every steady offset
    # of the whole path shorter than it keeps the formula true (STL robustness, verify.plan_robustness)
    robustness: float = math.nan

    @property
    def ok(self) -> bool:
        return self.status.ok

    @property
    def certified_gap(self) -> float:
        """``objective / lower_bound - 1`` (NaN without a plan or a positive bound)."""
        if not self.ok or not self.lower_bound > 0 or not math.isfinite(self.objective):
            return math.nan
        return max(self.objective / self.lower_bound - 1.0, 0.0)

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
            f"  robust    {self.robustness:.3f} m (space robustness: the steady offset the plan tolerates)",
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
            "error_kind": self.error_kind.value if self.error_kind else None,
            "timing": self.timing.to_dict(),
            "lower_bound": num(float(self.lower_bound)),
            "robustness": num(float(self.robustness)),
            "verified": self.verified,
            "violations": list(self.violations),
            "times": np.asarray(self.times).tolist(),
            "states": np.asarray(self.states).tolist(),
            "inputs": np.asarray(self.inputs).tolist(),
        }
