"""Planner settings: one dataclass, filled from YAML (ROS params file) or CLI.

The field names are the ROS parameter names of ``config/planner.yaml``
(``planner_node: ros__parameters: {...}``), so a node can copy its parameters
straight into :class:`PlannerConfig` with :meth:`PlannerConfig.from_dict`.
ROS parameters cannot be ``None``; an empty ``start`` list means "the world's
default start".
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Mapping, Optional, Sequence, Union

from ..config_meta import load_params_file, meta
from ..config_meta import problems as range_problems

SOLVERS = ("highs", "cbc", "gurobi")
LOOPS = ("auto", "hover", "free")


@dataclass
class PlannerConfig:
    """Settings of :class:`~nl2ltl_ros.planning.planner.Planner`.

    Horizon and time: ``horizon`` = T steps of ``dt`` seconds (plan duration
    ``T·dt``).  Limits are per axis (box bounds, ∞-norm): ``max_velocity`` [m/s],
    ``max_acceleration`` [m/s²] on the position channels; ``max_attitude``
    [rad], ``max_attitude_rate`` [rad/s], ``max_attitude_accel`` [rad/s²] on
    the three attitude angles.  Regions are closed (a point on a face two
    regions share is in both); ``margin`` [m]: a knot counts as outside a
    region (or obstacle) only ``margin`` away from it, so small solver
    tolerances never flip an AP.  ``dense_samples``: samples per step used by
    the verifier between knots.  ``time_limit`` [s] bounds the whole call
    (model building included); ``mip_gap`` is the relative optimality gap.
    ``max_improving_solutions`` > 0 stops branch and bound after that many
    improving incumbents (0: run to ``mip_gap``), ``max_nodes`` > 0 after that many
    nodes (HiGHS, Gurobi); ``polish`` then re-solves the
    LP with all binaries fixed, i.e. the best trajectory for the discrete
    schedule found (which regions when, which loop).  Such plans are FEASIBLE,
    not OPTIMAL: the time-indexed encoding's LP bound is weak (0 effort until
    the visit times are branched on), so proofs of optimality cost seconds.
    ``continuous_semantics`` (X-free formulas): evaluate the formula on the
    knots *and* the open steps between them, so a plan cannot satisfy it only
    at the sampling instants (see :mod:`.encoding`).
    ``coarse_factor`` r > 1: plan first over the same duration with T/r steps
    of r·dt, resample that plan to the fine steps, and improve it with fine
    MILPs whose binaries stay within ``refine_window`` steps of the best
    schedule so far (local search), falling back to the unrestricted MILP only
    when there is no coarse plan (see :mod:`.refine`); ``coarse_time_share`` of
    ``time_limit`` bounds the coarse plan (a second try, without the node limit, runs until
    0.6 of the limit has passed when the first found none) and ``refine_time_share``, plus what the coarse plan
    left of its share, the fine passes (the best plan at that point is
    returned, FEASIBLE unless a bound certifies it).  0 or 1: off.  The effort, not the
    shares, decides the plan unless the machine is very slow: the coarse MILP stops after
    ``coarse_max_nodes`` nodes, each fine pass after ``pass_max_nodes`` and the local search
    after ``refine_passes`` passes, so the plan is the same on any CPU and load (HiGHS with one
    thread is deterministic); the shares are the backstop.  ``coarser_first`` (no
    obstacles): first a plan of T/(2r) steps ending hovering, then the T/r one when that finds
    none (see :func:`~.refine.coarse_configs`).
    ``robustness`` ρ [m]: positive atom occurrences are planned against their regions shrunk by
    ρ, negative ones and obstacles against them grown by ρ (see :mod:`.robust`); ρ/2 and then 0
    when that has no plan, said in the reason.  The plan's achieved space robustness is in
    :attr:`~.results.PlanResult.robustness`.
    ``loop``: ``free`` lets the solver pick the loop-back step (λ, T binaries);
    ``hover`` fixes it to T-1 (the plan ends hovering); ``auto`` tries
    ``hover`` first and falls back to ``free`` when that is infeasible.
    """

    world: str = field(default="drone", metadata=meta("World: config/worlds/<world>.yaml or a path to a world YAML", read_only=True))
    horizon: int = field(default=40, metadata=meta("T, the number of time steps of the plan", 1, 400))
    dt: float = field(default=0.5, metadata=meta("Step length [s]", 0.01, 10.0))
    solver: str = field(default="highs", metadata=meta("MILP solver", choices=SOLVERS))
    time_limit: float = field(default=10.0, metadata=meta("Seconds per plan, model building included", 0.1, 3600.0))
    start: Sequence[float] = field(default_factory=list, metadata=meta(
        "Start: [x, y, z] or a 12D state; empty = the world's start"))
    max_velocity: float = field(default=2.0, metadata=meta("Per-axis speed limit [m/s]", 1e-3, 100.0))
    max_acceleration: float = field(default=3.0, metadata=meta("Per-axis acceleration limit [m/s^2]", 1e-3, 100.0))
    max_attitude: float = field(default=0.5, metadata=meta("Roll/pitch/yaw limit [rad]", 1e-3, 3.2))
    max_attitude_rate: float = field(default=2.0, metadata=meta("Attitude rate limit [rad/s]", 1e-3, 100.0))
    max_attitude_accel: float = field(default=6.0, metadata=meta("Attitude acceleration limit [rad/s^2]", 1e-3, 1000.0))
    margin: float = field(default=0.02, metadata=meta("Outside a region counts only this far from it (regions are closed) [m]", 0.0, 1.0))
    mip_gap: float = field(default=0.2, metadata=meta("Relative MIP optimality gap", 0.0, 1.0))
    max_improving_solutions: int = field(default=0, metadata=meta("Stop branch and bound after this many improving plans (0: run to mip_gap)", 0, 1000))
    max_nodes: int = field(default=0, metadata=meta("Stop branch and bound after this many nodes, a limit of effort rather than time (0: none)", 0, 10_000_000))
    loop: str = field(default="auto", metadata=meta("Loop-back step: auto (hover, else free), hover (end hovering), free", choices=LOOPS))
    polish: bool = field(default=True, metadata=meta("Re-solve the LP with the binaries fixed after an early stop"))
    threads: int = field(default=1, metadata=meta("Solver threads", 1, 64))
    dense_samples: int = field(default=10, metadata=meta("Verifier samples per step between knots", 1, 1000))
    segment_constraints: bool = field(default=True, metadata=meta("Constrain the straight segments between knots too"))
    continuous_semantics: bool = field(default=True, metadata=meta("X-free formulas: hold the formula on the continuous path between knots too, not only at the knots"))
    coarse_factor: int = field(default=4, metadata=meta("Plan first with T/r steps of r*dt and solve the full MILP near that schedule (0 or 1: off)", 0, 20))
    coarse_time_share: float = field(default=0.2, metadata=meta("Share of time_limit the coarse plan may use at most (coarse_max_nodes ends it first on most tasks; once more, without the node limit, until 0.6 of time_limit since the coarse stage began, when it found none)", 0.01, 0.99))
    refine_time_share: float = field(default=0.2, metadata=meta("Share of time_limit the fine MILPs near the coarse plan's schedule may use at most (plus what the coarse plan left of its share; pass_max_nodes and refine_passes end them first on most tasks) before the best plan is taken", 0.01, 0.99))
    coarser_first: bool = field(default=True, metadata=meta("Without obstacles, plan first with twice the coarse step (T/(2r) steps, when at least 5) and fall back to T/r steps when that finds none"))
    refine_window: int = field(default=2, metadata=meta("Local search: fine steps each binary may move from the best plan's schedule per pass", 1, 20))
    coarse_max_nodes: int = field(default=50, metadata=meta("Branch-and-bound nodes of the coarse MILP: its effort, the same on any CPU (0: only coarse_time_share)", 0, 10_000_000))
    pass_max_nodes: int = field(default=1, metadata=meta("Branch-and-bound nodes of each fine pass near the schedule (1: the root, with its heuristics; 0: only the time shares)", 0, 10_000_000))
    refine_passes: int = field(default=2, metadata=meta("Local search: at most this many windowed passes after the snap", 0, 100))
    schedule_window: int = field(default=2, metadata=meta("Obstacle worlds (free cells): first a schedule from a graph search over the cells and the formula's automaton, then the fine MILP with every binary within this many steps of it (0: off, straight to the coarse plans)", 0, 40))
    robustness: float = field(default=0.2, metadata=meta("Robust satisfaction [m]: regions the formula needs are entered this deep and avoided regions and obstacles kept this far away, on the whole path (landmarks are 1 m cubes); when no plan meets it, half of it, then 0, and the reason says so (0: off)", 0.0, 2.0))
    snap_hold: int = field(default=4, metadata=meta("Snap: the coarse plan's region memberships stay fixed at fine steps where they hold for this many steps on either side, so only its switch times move (a faster first MILP; snapped again without it when that has no plan). 0: the snap may drop any membership", 0, 400))

    def __post_init__(self) -> None:
        self.start = [float(v) for v in (self.start or [])]
        problems = self.problems()
        if problems:
            raise ValueError("invalid planner config: " + "; ".join(problems))

    def problems(self) -> list[str]:
        out = []
        if int(self.horizon) != self.horizon or self.horizon < 1:
            out.append(f"horizon must be a positive integer, got {self.horizon!r}")
        for name in ("dt", "time_limit", "max_velocity", "max_acceleration", "max_attitude",
                     "max_attitude_rate", "max_attitude_accel"):
            if not float(getattr(self, name)) > 0:
                out.append(f"{name} must be > 0, got {getattr(self, name)!r}")
        if self.margin < 0 or self.mip_gap < 0:
            out.append("margin and mip_gap must be >= 0")
        if self.solver not in SOLVERS:
            out.append(f"solver must be one of {', '.join(SOLVERS)}, got {self.solver!r}")
        if self.start and len(self.start) not in (3, 12):
            out.append(f"start must hold 3 (position) or 12 (state) numbers, got {len(self.start)}")
        if self.loop not in LOOPS:
            out.append(f"loop must be one of {', '.join(LOOPS)}, got {self.loop!r}")
        if int(self.coarse_factor) != self.coarse_factor or self.coarse_factor < 0:
            out.append(f"coarse_factor must be an integer >= 0, got {self.coarse_factor!r}")
        for share in ("coarse_time_share", "refine_time_share"):
            if not 0 < getattr(self, share) < 1:
                out.append(f"{share} must be in (0, 1), got {getattr(self, share)!r}")
        if self.dense_samples < 1:
            out.append("dense_samples must be >= 1")
        named = {q.split(" ")[0] for q in out}  # fields the checks above already reported
        return out + [p for p in range_problems(self) if p.split("=")[0] not in named]  # field metadata

    def replace(self, **changes: Any) -> "PlannerConfig":
        return dataclasses.replace(self, **changes)

    def to_dict(self) -> dict:
        d = dataclasses.asdict(self)
        d["start"] = list(self.start)
        return d

    @classmethod
    def from_dict(cls, d: Mapping[str, Any]) -> "PlannerConfig":
        """Build from a mapping; unknown keys are an error (typos must not pass)."""
        names = {f.name for f in dataclasses.fields(cls)}
        unknown = sorted(set(d) - names)
        if unknown:
            raise ValueError(f"unknown planner setting(s): {', '.join(unknown)}")
        return cls(**dict(d))

    @classmethod
    def from_yaml(cls, path: Union[str, Path], node: Optional[str] = "planner_node") -> "PlannerConfig":
        """Read a ROS params file (``node:`` or ``/**:`` with ``ros__parameters: {...}``) or a flat mapping."""
        return cls.from_dict(load_params_file(path, node or "planner_node"))  # node: or /**: forms
