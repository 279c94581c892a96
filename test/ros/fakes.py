"""Small stand-ins for the translator and the planner, injected through the nodes' constructors.

They implement the documented interfaces (``translate(text) -> TranslationResult``-like,
``plan(formula) -> PlanResult`` and ``.world``) so node tests run in milliseconds.  The
multi-process test and the demo use the real components.
"""

from __future__ import annotations

import enum
import threading
from dataclasses import dataclass, field

import numpy as np

from nl2ltl_ros.domain import load_domain
from nl2ltl_ros.ltl import atoms, parse_infix, print_infix, to_spot_string
from nl2ltl_ros.planning import PlanResult, PlanStatus, load_world


class Status(enum.Enum):
    OK = "ok"
    CLARIFY = "clarify"
    ERROR = "error"


@dataclass
class FakeTranslation:
    status: Status
    ltl: str = ""
    canonical: str = ""
    confidence: float = 0.0
    candidates: list = field(default_factory=list)
    latency_ms: float = 0.1
    error: str | None = None
    model: str = "fake"


TABLE = {
    "go to the red room": "F red_room",
    "swing by landmark 1 before ending up in the red room": "F ( landmark_1 & F red_room )",
    "visit the blue room": "F blue_room",
    "go to the kitchen": "F kitchen",  # an AP the world does not have
    "find landmark 2 outside the green room": "F ( landmark_2 & ! green_room )",  # unsatisfiable
}


def _hold(gate: threading.Event | None) -> None:
    """Block until the test opens ``gate``: it decides when the work ends, whatever the machine's load."""
    if gate is not None and not gate.wait(120.0):
        raise RuntimeError("the test never opened the gate")


class FakeTranslator:
    name = "fake-table"

    def __init__(self, gate: threading.Event | None = None) -> None:
        self.domain = load_domain("drone")
        self.gate = gate
        self.calls = 0

    def translate(self, text: str) -> FakeTranslation:
        self.calls += 1
        _hold(self.gate)
        key = text.strip().lower().rstrip(".")
        if key == "crash":
            raise RuntimeError("model exploded")
        if key.startswith("echo "):  # "echo N" -> a valid formula, for bursts
            return FakeTranslation(Status.OK, "F blue_room", "finally ( the blue room )", 0.99)
        if key not in TABLE:
            return FakeTranslation(Status.CLARIFY, "F red_room", "", 0.2,
                                   candidates=[("F red_room", 0.2), ("F blue_room", 0.1)])
        f = parse_infix(TABLE[key])
        return FakeTranslation(Status.OK, to_spot_string(f), "", 0.97, candidates=[(to_spot_string(f), 0.97)])


class FakePlanner:
    """Straight lines start → centre of each AP in order of appearance, then hover (a lasso)."""

    def __init__(self, horizon: int = 12, dt: float = 0.5, gate: threading.Event | None = None) -> None:
        self.world = load_world("drone")
        self.horizon, self.dt, self.gate = horizon, dt, gate
        self.calls = 0

    def plan(self, formula, start=None) -> PlanResult:
        self.calls += 1
        _hold(self.gate)
        f = parse_infix(formula) if isinstance(formula, str) else formula
        text = print_infix(f)
        names = [a for a in dict.fromkeys(text.replace("(", " ").replace(")", " ").split()) if a in atoms(f)]
        unknown = [a for a in names if a not in self.world.regions]
        if unknown:
            return PlanResult(PlanStatus.ERROR, f"unknown atomic proposition(s) {', '.join(unknown)}",
                              formula=text, horizon=self.horizon, dt=self.dt)
        pts = [self.world.start if start is None else np.asarray(start, float)[:3]] + [self.world.regions[a].center for a in names if "!" not in text]
        if "!" in text:
            return PlanResult(PlanStatus.INFEASIBLE, "fake: negations are unsatisfiable here", formula=text)
        T = self.horizon
        seg = np.linspace(0, len(pts) - 1, T)
        pos = np.array([np.interp(seg, range(len(pts)), [p[i] for p in pts]) for i in range(3)]).T
        states = np.zeros((T + 1, 12))
        states[:T, :3] = pos
        states[T] = states[T - 1]
        return PlanResult(PlanStatus.OPTIMAL, "fake plan", formula=text, times=np.arange(T + 1) * self.dt,
                          states=states, inputs=np.zeros((T, 6)), loop_index=T - 1, objective=1.0,
                          solve_time=0.001, verified=True, horizon=T, dt=self.dt)
