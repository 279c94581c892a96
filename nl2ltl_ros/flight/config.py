"""Settings of the simulator and the monitor (ROS parameters of sim_node / monitor_node).

Each field carries its help and range in ``field(metadata=meta(...))`` (:mod:`nl2ltl_ros.config_meta`),
the one place a setting is described.  ``rerun`` is checked here without importing rerun.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Sequence

from ..config_meta import check, meta

RERUN_HELP = "Live rerun stream: off, spawn, connect:URL (rr.connect_grpc) or save:FILE"


def rerun_problem(text: str) -> str:
    """Empty when ``text`` is a valid rerun setting (off | spawn | connect[:URL] | save:FILE)."""
    kind, sep, arg = (text or "").strip().partition(":")
    kind = kind.lower()
    ok = (kind in ("off", "spawn") and not sep) or kind == "connect" or (kind == "save" and arg.strip())
    return "" if ok else f"rerun={text!r} must be off, spawn, connect:URL or save:FILE"


@dataclass
class SimConfig:
    """sim_node: follow the latest ``plan`` by its stamps, publish ``odom``, hold at the end."""

    rate: float = field(default=30.0, metadata=meta("odom messages per second", 1.0, 1000.0))
    world: str = field(default="drone", metadata=meta("World (for the start): config/worlds/<world>.yaml or a path",
                                                      read_only=True))
    start: Sequence[float] = field(default_factory=list, metadata=meta(
        "Where the drone starts: [x, y, z] or a 12D state; empty = the world's start", read_only=True))
    frame_id: str = field(default="map", metadata=meta("Frame of the Path and of odom", read_only=True))
    child_frame_id: str = field(default="base_link", metadata=meta("Body frame of odom (its twist is in it)",
                                                                   read_only=True))
    rerun: str = field(default="off", metadata=meta(RERUN_HELP, read_only=True))

    def __post_init__(self) -> None:
        self.start = [float(v) for v in (self.start or [])]
        self.validate()

    def validate(self) -> None:
        check(self)
        if self.start and len(self.start) not in (3, 12):
            raise ValueError(f"start must hold 3 (position) or 12 (state) numbers, got {len(self.start)}")
        if not self.frame_id:
            raise ValueError("frame_id must not be empty")
        if rerun_problem(self.rerun):
            raise ValueError(rerun_problem(self.rerun))


@dataclass
class MonitorConfig:
    """monitor_node: judge the active plan's formula on the flown trace, publish ``monitor``."""

    world: str = field(default="drone", metadata=meta("World whose regions give the APs (as the planner's)",
                                                      read_only=True))
    frame_id: str = field(default="map", metadata=meta("Frame odom must be in", read_only=True))
    substeps: int = field(default=10, metadata=meta(
        "Interpolated positions judged per odom interval (a region crossed between samples counts)", 1, 1000))
    history: float = field(default=30.0, metadata=meta(
        "Seconds of odom kept, for a plan whose status arrives after its flight began", 1.0, 3600.0))
    history_samples: int = field(default=20_000, metadata=meta(
        "Most odom samples kept (the history is bounded by count as well as by time)", 10, 1_000_000))
    max_formula_nodes: int = field(default=500, metadata=meta(
        "Formulas with more nodes after rewriting are not monitored (as the planner's max_formula_nodes)", 1, 5000))
    rerun: str = field(default="off", metadata=meta(RERUN_HELP, read_only=True))

    def __post_init__(self) -> None:
        self.validate()

    def validate(self) -> None:
        check(self)
        if rerun_problem(self.rerun):
            raise ValueError(rerun_problem(self.rerun))
