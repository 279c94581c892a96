"""planner_node: LTL formulas (``ltl``) → quadrotor trajectories (``plan``).

Subscribes ``ltl`` (the translator's JSON, ``msg_schemas/translation.schema.json``,
or a bare formula string).  Publishes, all latched: ``plan`` (nav_msgs/Path,
frame ``map``, stamps t0 + k·dt, orientation from the attitude state),
``plan_status`` (std_msgs/String, JSON per ``msg_schemas/plan_status.schema.json``,
sent after its Path, which it names by ``path_stamp``) and ``regions``
(visualization_msgs/MarkerArray of the world's APs).  Unreadable input and
translations that are not ``ok`` are answered at once (``io`` group); formulas
queue for the MILP (``work`` group).  Parameters: ``config/planner.yaml``.
"""

from __future__ import annotations

import collections
import sys
import threading
import time
from dataclasses import dataclass
from typing import Any, Optional

import rclpy
from nav_msgs.msg import Path
from rclpy.callback_groups import MutuallyExclusiveCallbackGroup
from rclpy.node import Node
from std_msgs.msg import String
from visualization_msgs.msg import MarkerArray

from . import messages as m
from .convert import plan_to_path, world_markers
from .params import ConfigError, ParamSpec, declare_config, watch_config
from .qos import latched_qos, result_reader_qos
from .spin import spin_until_shutdown


def read_formula(text: str):
    """A formula in Spot syntax (what the translator sends: ``F(a & Fb)``), else our infix."""
    from ..ltl import LTLSyntaxError, from_spot, parse_infix

    try:
        import spot

        return from_spot(spot.formula(text))
    except Exception:  # noqa: BLE001 - Spot's SyntaxError; try ours for a positioned message
        try:
            return parse_infix(text)
        except LTLSyntaxError as e:
            raise m.PayloadError(f"malformed formula: {e.message} at position {e.position}") from None


@dataclass
class PlannerNodeConfig:
    """The node's own settings; the planner's are ``PlannerConfig`` (config/planner.yaml)."""

    frame_id: str = "map"
    queue_size: int = 100
    max_formula_chars: int = 5000

    def __post_init__(self) -> None:
        if self.queue_size < 1 or self.max_formula_chars < 1 or not self.frame_id:
            raise ValueError("queue_size, max_formula_chars must be >= 1 and frame_id non-empty")


NODE_SPECS = {
    "frame_id": ParamSpec("Frame of the Path and the markers", read_only=True),
    "queue_size": ParamSpec("Formulas waiting for the MILP; beyond it new ones get an error", 1, 10_000),
    "max_formula_chars": ParamSpec("Longer ltl messages are answered with an error", 1, 1_000_000),
}
PLANNER_SPECS = {
    "world": ParamSpec("World: config/worlds/<world>.yaml or a path to a world YAML", read_only=True),
    "horizon": ParamSpec("T, the number of time steps of the plan", 1, 400),
    "dt": ParamSpec("Step length [s]", 0.01, 10.0),
    "solver": ParamSpec("MILP solver", choices=("highs", "cbc", "gurobi")),
    "time_limit": ParamSpec("Seconds per plan, model building included", 0.1, 3600.0),
    "start": ParamSpec("Start: [x, y, z] or a 12D state; empty = the world's start"),
    "max_velocity": ParamSpec("Per-axis speed limit [m/s]", 1e-3, 100.0),
    "max_acceleration": ParamSpec("Per-axis acceleration limit [m/s^2]", 1e-3, 100.0),
    "max_attitude": ParamSpec("Roll/pitch/yaw limit [rad]", 1e-3, 3.2),
    "max_attitude_rate": ParamSpec("Attitude rate limit [rad/s]", 1e-3, 100.0),
    "max_attitude_accel": ParamSpec("Attitude acceleration limit [rad/s^2]", 1e-3, 1000.0),
    "margin": ParamSpec("Inside/outside a region counts only this far from its boundary [m]", 0.0, 1.0),
    "mip_gap": ParamSpec("Relative MIP optimality gap", 0.0, 1.0),
    "threads": ParamSpec("Solver threads", 1, 64),
    "dense_samples": ParamSpec("Verifier samples per step between knots", 1, 1000),
    "segment_constraints": ParamSpec("Constrain the straight segments between knots too"),
    "max_improving_solutions": ParamSpec("Stop branch and bound after this many improving plans "
                                         "(0: run to mip_gap)", 0, 1000),
    "loop": ParamSpec("Loop-back step: auto (hover, else free), hover (end hovering), free",
                      choices=("auto", "hover", "free")),
    "polish": ParamSpec("Re-solve the LP with the binaries fixed after an early stop"),
    "continuous_semantics": ParamSpec("X-free formulas: hold the formula on the continuous path between "
                                      "knots too, not only at the knots"),
    "coarse_factor": ParamSpec("Plan first with T/r steps of r*dt and solve the full MILP near that "
                               "schedule (0 or 1: off)", 0, 20),
    "coarse_time_share": ParamSpec("Share of time_limit the coarse plan may use", 0.01, 0.99),
}


class PlannerNode(Node):
    """``PlannerNode(planner=None, *, context=None, parameter_overrides=None, cli_args=None)``."""

    def __init__(self, planner: Any = None, *, node_name: str = "planner_node",
                 namespace: Optional[str] = None, context=None, parameter_overrides=None,
                 cli_args=None) -> None:
        super().__init__(node_name, namespace=namespace, context=context, cli_args=cli_args,
                         parameter_overrides=parameter_overrides or [])
        self.settings = declare_config(self, PlannerNodeConfig, NODE_SPECS)
        watch_config(self, PlannerNodeConfig, NODE_SPECS, lambda: self.settings,
                     lambda c: setattr(self, "settings", c))
        if planner is None:
            from ..planning import Planner, PlannerConfig

            planner = Planner(declare_config(self, PlannerConfig, PLANNER_SPECS))
            watch_config(self, PlannerConfig, PLANNER_SPECS, lambda: self.planner.config,
                         lambda c: setattr(self.planner, "config", c))  # used from the next plan on
        self.planner = planner
        self.world = planner.world
        self._queue: collections.deque = collections.deque()
        self._lock, self._pub_lock = threading.Lock(), threading.Lock()
        self.counts = collections.Counter()
        io, work = MutuallyExclusiveCallbackGroup(), MutuallyExclusiveCallbackGroup()
        self._path_pub = self.create_publisher(Path, "plan", latched_qos())
        self._status_pub = self.create_publisher(String, "plan_status", latched_qos())
        self._regions_pub = self.create_publisher(MarkerArray, "regions", latched_qos())
        self._sub = self.create_subscription(String, "ltl", self._on_ltl, result_reader_qos(),
                                             callback_group=io, raw=True)
        self._wake = self.create_guard_condition(self._drain, callback_group=work)
        self._regions_pub.publish(world_markers(self.world, self.settings.frame_id,
                                                self.get_clock().now().to_msg()))
        self.get_logger().info(f"planning in world {self.world.name} ({len(self.world.regions)} regions); "
                               "listening on 'ltl'")

    def _on_ltl(self, raw: bytes) -> None:
        self.counts["received"] += 1
        try:
            self._accept(raw)
        except Exception as e:  # noqa: BLE001 - never let one message stop the executor
            self.counts["internal_errors"] += 1
            self.get_logger().error(f"unexpected error handling an ltl message: {e!r}")

    def _accept(self, raw: bytes) -> None:
        t0 = time.perf_counter()
        try:
            req = m.parse_ltl(m.decode_string_cdr(raw), max_chars=self.settings.max_formula_chars)
        except m.PayloadError as e:
            self._answer(m.plan_error_payload(e.id, e.reason))
            return
        if req.status != "ok":
            if req.status == "clarify":
                conf = "?" if req.confidence is None else f"{req.confidence:.2f}"
                why = f"translator not confident (confidence {conf}), best guess {req.ltl or '-'}; please rephrase"
            else:
                why = f"translation failed: {req.error or 'no formula'}"
            self._answer(m.plan_error_payload(req.id, f"nothing to plan: {why}", ltl=req.ltl, command=req.command))
            return
        with self._lock:
            full = len(self._queue) >= self.settings.queue_size
            if not full:
                self._queue.append((req, t0))
        if full:
            self._answer(m.plan_error_payload(req.id, f"planner busy: {self.settings.queue_size} formulas queued",
                                              ltl=req.ltl, command=req.command))
        else:
            self._wake.trigger()

    def _drain(self) -> None:
        while True:
            with self._lock:
                if not self._queue:
                    return
                req, t0 = self._queue.popleft()
            try:
                try:
                    formula = read_formula(req.ltl)
                except m.PayloadError as e:
                    self._answer(m.plan_error_payload(req.id, e.reason, ltl=req.ltl, command=req.command))
                    continue
                result = self.planner.plan(formula)
                stamp = None
                if result.ok:
                    now = self.get_clock().now().nanoseconds * 1e-9
                    path = plan_to_path(result, now, self.settings.frame_id)
                    stamp = path.header.stamp.sec + path.header.stamp.nanosec * 1e-9
                    with self._pub_lock:
                        self._path_pub.publish(path)
                payload = m.plan_status_payload(req.id, result, ltl=req.ltl, command=req.command,
                                                path_stamp=stamp, latency_ms=(time.perf_counter() - t0) * 1e3)
                m.validate(payload, "plan_status")
            except Exception as e:  # noqa: BLE001 - a planner bug must not stop the node
                self.get_logger().error(f"formula {req.id}: planning failed: {e!r}")
                payload = m.plan_error_payload(req.id, f"planning failed: {e}", ltl=req.ltl, command=req.command)
            self._answer(payload)

    def _answer(self, payload: dict) -> None:
        self.counts[payload["status"]] += 1
        if payload["status"] not in ("optimal", "feasible"):
            self.get_logger().warning(f"{payload['id']}: {payload['status']}: {payload['reason']}")
        try:
            data = m.dump(payload, "plan_status")
        except m.PayloadError as e:  # our bug, not the sender's: still answer, with a valid payload
            self.get_logger().error(f"invalid outgoing plan_status payload: {e.reason}")
            data = m.dump(m.plan_error_payload(e.id, f"internal error: {e.reason}"), "plan_status")
        with self._pub_lock:
            self._status_pub.publish(String(data=data))
        self.counts["answered"] += 1

    def pending(self) -> int:
        with self._lock:
            return len(self._queue)


def main(args=None) -> int:
    rclpy.init(args=args)
    try:
        try:
            node = PlannerNode()
        except (ConfigError, FileNotFoundError, ValueError) as e:
            rclpy.logging.get_logger("planner_node").fatal(f"cannot start: {e}")
            print(f"planner_node: cannot start: {e}", file=sys.stderr)
            return 1
        return spin_until_shutdown(node)
    finally:
        if rclpy.ok():
            rclpy.shutdown()


if __name__ == "__main__":
    sys.exit(main())
