"""planner_node: LTL formulas (``ltl``) → quadrotor trajectories (``plan``).

Subscribes ``ltl`` (the translator's JSON, ``msg_schemas/translation.schema.json``,
or a bare formula string) twice, volatile and transient-local, so default-QoS
publishers (``ros2 topic pub``, scripts) and the latched translator are both
heard.  Publishes, all latched: ``plan`` (nav_msgs/Path, frame ``map``, stamps
t0 + k·dt, orientation from the attitude state), ``plan_status`` (std_msgs/String,
JSON per ``msg_schemas/plan_status.schema.json``, sent after its Path, which it
names by ``path_stamp``) and ``regions`` (visualization_msgs/MarkerArray).
Subscribes ``odom`` too (nav_msgs/Odometry): a fresh, valid state is the next plan's start
(``odom_timeout``), unless the translation carries a ``start`` (it wins; an invalid one is
answered with an error), and ``plan_status`` says which start was used and why (``flight/start.py``).
Unreadable input, translations that are not ``ok`` and formulas over the size
bounds are answered at once (``io`` group); formulas queue for the MILP
(``work`` group).  A translation already planned (same id and formula, e.g. a
replayed or resent one) is answered from memory, not re-planned.
Parameters: ``config/planner.yaml``.
"""

from __future__ import annotations

import sys
import time
from dataclasses import dataclass, field
from typing import Any, Optional

from nav_msgs.msg import Path
from std_msgs.msg import String
from visualization_msgs.msg import MarkerArray

from . import messages as m
from ..config_meta import meta
from .convert import plan_to_path, world_markers
from .odom import OdomCache
from .params import declare_config, watch_config
from .qos import latched_qos
from .replay import CONFLICT, NEW, PENDING, REPLAY
from .spin import run_node
from .worker_node import QueuedWorkerNode


def read_formula(text: str, max_nodes: int = 500):
    """A formula in Spot syntax (``F(a & Fb)``) or our infix, through the LTL core's Spot bridge,
    bounded in size; PayloadError with a one-line reason otherwise."""
    from ..ltl import FormulaTooLargeError, LTLSyntaxError, parse_spot

    try:
        return parse_spot(text, max_nodes=max_nodes)
    except LTLSyntaxError as e:
        raise m.PayloadError(f"malformed formula: {e.message} at position {e.position}") from None
    except FormulaTooLargeError as e:
        raise m.PayloadError(f"formula too large: {e}") from None
    except ValueError as e:  # Spot operators outside LTL
        raise m.PayloadError(f"unsupported formula: {e}") from None


@dataclass
class PlannerNodeConfig:
    """The node's own settings; the planner's are ``PlannerConfig`` (config/planner.yaml)."""

    frame_id: str = field(default="map", metadata=meta("Frame of the Path and the markers", read_only=True))
    queue_size: int = field(default=100, metadata=meta(
        "Formulas waiting for the MILP; beyond it new ones get an error", 1, 10_000))
    max_formula_chars: int = field(default=5000, metadata=meta(
        "Longer formulas are answered with an error, under their id (the formula is counted, not the JSON "
        "translation around it)", 1, 1_000_000))
    max_formula_nodes: int = field(default=500, metadata=meta(
        "Formulas with more nodes after rewriting (<->, xor, W, M, R) are answered with an error", 1, 5000))
    odom_timeout: float = field(default=1.0, metadata=meta(
        "Plan from odom when its latest state is at most this old [s], else from the configured start (0: never)",
        0.0, 3600.0))
    rerun: str = field(default="off", metadata=meta(
        "Live rerun stream: off, spawn, connect:URL (rr.connect_grpc) or save:FILE", read_only=True))
    # RViz subscribes volatile by default, and a latched sample reaches only transient-local
    # subscribers: republishing lets a viewer that starts later see the world too
    regions_period: float = field(default=2.0, metadata=meta(
        "Republish the regions markers every this many seconds, for volatile subscribers such as RViz's "
        "default (0: once, latched only)", 0.0, 3600.0, read_only=True))

    def __post_init__(self) -> None:
        if self.queue_size < 1 or self.max_formula_chars < 1 or not self.frame_id:
            raise ValueError("queue_size, max_formula_chars must be >= 1 and frame_id non-empty")
        from ..flight.config import rerun_problem

        if rerun_problem(self.rerun):
            raise ValueError(rerun_problem(self.rerun))


def _configured_start_problem(config, world) -> str:
    """Why the ``start`` parameter cannot start a plan (empty when it can, or is empty: the world's)."""
    from ..flight.start import start_problem

    start = list(getattr(config, "start", None) or [])
    return start_problem(start, world, config, what="start parameter") if start else ""


@dataclass(frozen=True)
class PlanJob:
    req: m.LtlRequest
    formula: Any
    t0: float


class PlannerNode(QueuedWorkerNode):
    """``PlannerNode(planner=None, *, namespace=None, context=None, parameter_overrides=None, cli_args=None)``."""

    def __init__(self, planner: Any = None, *, node_name: str = "planner_node",
                 namespace: Optional[str] = None, context=None, parameter_overrides=None,
                 cli_args=None) -> None:
        super().__init__(node_name, namespace=namespace, context=context, cli_args=cli_args,
                         parameter_overrides=parameter_overrides)
        self.settings = declare_config(self, PlannerNodeConfig)
        watch_config(self, PlannerNodeConfig, lambda: self.settings, lambda c: setattr(self, "settings", c))
        if planner is None:
            from ..planning import Planner, PlannerConfig

            planner = Planner(declare_config(self, PlannerConfig))
            problem = _configured_start_problem(planner.config, planner.world)
            if problem:
                from .params import ConfigError

                raise ConfigError(problem)
            watch_config(self, PlannerConfig, lambda: self.planner.config,
                         lambda c: setattr(self.planner, "config", c),  # used from the next plan on
                         check=lambda c: _configured_start_problem(c, self.world))
        self.planner = planner
        self.world = planner.world
        self._path_pub = self.create_publisher(Path, "plan", latched_qos())
        self._status_pub = self.create_publisher(String, "plan_status", latched_qos())
        self._regions_pub = self.create_publisher(MarkerArray, "regions", latched_qos())
        self.add_text_input("ltl", latched_too=True)
        self.odom = OdomCache(self, frame_id=self.settings.frame_id, callback_group=self.io_group)
        self.live = None
        if self.settings.rerun != "off":  # rerun loads only when asked for
            from ..viz import open_live

            self.live = open_live(self.settings.rerun, world=self.world)
        self._publish_regions()
        if self.settings.regions_period > 0:
            self._regions_timer = self.create_timer(self.settings.regions_period, self._publish_regions,
                                                    callback_group=self.io_group)
        self.get_logger().info(f"planning in world {self.world.name} ({len(self.world.regions)} regions); "
                               "listening on 'ltl'")

    def _publish_regions(self) -> None:
        self.publish(self._regions_pub, world_markers(self.world, self.settings.frame_id,
                                                      self.get_clock().now().to_msg()))

    # --- io group ---------------------------------------------------------------------------------
    def on_text(self, text: str) -> None:
        t0 = time.perf_counter()
        req = m.parse_ltl(text, max_chars=self.settings.max_formula_chars)
        if req.status != "ok":
            if self.replay.known(req.id):  # e.g. the translator refusing a reused id: it answered that
                self.counts["ignored"] += 1
                return
            self._answer(m.plan_error_payload(req.id, f"nothing to plan: {self._why_not(req)}",
                                              ltl=req.ltl, command=req.command))
            return
        problem = self._start_problem(req)
        if problem:
            self._answer(m.plan_error_payload(req.id, f"invalid start: {problem}", ltl=req.ltl, command=req.command))
            return
        verdict, stored = self.replay.claim(req.id, req.replay_key)
        if verdict == REPLAY:
            self.counts["replayed"] += 1
            self._answer(stored)
            return
        if verdict == PENDING:
            self.counts["resent"] += 1
            return
        if verdict == CONFLICT:
            self.reject(req.id, req.ltl, "id reused with a different formula")
            return
        try:
            job = PlanJob(req, read_formula(req.ltl, self.settings.max_formula_nodes), t0)
        except m.PayloadError as e:
            self.replay.finish(req.id, req.replay_key, None)
            self._answer(m.plan_error_payload(req.id, e.reason, ltl=req.ltl, command=req.command))
            return
        if verdict == NEW and not self.enqueue(job):
            self.replay.finish(req.id, req.replay_key, None)
            self._answer(m.plan_error_payload(req.id, f"planner busy: {self.settings.queue_size} formulas queued",
                                              ltl=req.ltl, command=req.command))

    def _start_problem(self, req: m.LtlRequest) -> str:
        """Why the start sent with the request cannot be used (empty if none was sent or it can)."""
        from ..flight.start import requested_start_problem

        limits = getattr(self.planner, "config", None)
        return "" if req.start is None else requested_start_problem(req.start, self.world, limits)

    @staticmethod
    def _why_not(req: m.LtlRequest) -> str:
        if req.status == "clarify":
            conf = "?" if req.confidence is None else f"{req.confidence:.2f}"
            return f"translator not confident (confidence {conf}), best guess {req.ltl or '-'}; please rephrase"
        return f"translation failed: {req.error or 'no formula'}"

    def reject(self, ident: str, text: str, reason: str) -> None:
        self._answer(m.plan_error_payload(ident, reason, ltl=text))

    # --- work group -------------------------------------------------------------------------------
    def work(self, job: PlanJob) -> None:
        req = job.req
        start = self._start(req.start)
        result = self.planner.plan(job.formula, start=start.state)
        stamp = None
        if result.ok:
            now = self.get_clock().now().nanoseconds * 1e-9
            path = plan_to_path(result, now, self.settings.frame_id)
            stamp = path.header.stamp.sec + path.header.stamp.nanosec * 1e-9
            self.publish(self._path_pub, path)
        payload = m.plan_status_payload(req.id, result, ltl=req.ltl, command=req.command, path_stamp=stamp,
                                        latency_ms=(time.perf_counter() - job.t0) * 1e3)
        rob = float(getattr(result, "robustness", float("nan")))  # achieved space robustness [m]; NaN: no plan
        payload["robustness"] = rob if -1e300 < rob < 1e300 else None
        payload.update(start.to_payload())
        m.validate(payload, "plan_status")
        if self.live is not None and result.ok:
            self.live.log_plan(payload, result.states, stamp)
        self._answer(payload)
        self.replay.finish(req.id, req.replay_key, payload)

    def _start(self, requested=None):
        """The request's start (checked in on_text), else fresh, valid odometry, else the configured
        start, with the reason (flight.start)."""
        from ..flight.start import choose_start

        config = getattr(self.planner, "config", None)
        return choose_start(odom=self.odom.latest, now=self.odom.now(), timeout=self.settings.odom_timeout,
                            world=self.world, configured=getattr(config, "start", None) or (),
                            requested=requested, limits=config)

    def destroy_node(self) -> None:
        if getattr(self, "live", None) is not None:
            self.live.close()
        super().destroy_node()

    def work_failed(self, job: PlanJob, exc: BaseException) -> None:
        self.replay.finish(job.req.id, job.req.replay_key, None)
        self._answer(m.plan_error_payload(job.req.id, f"planning failed: {exc}", ltl=job.req.ltl,
                                          command=job.req.command))

    def _answer(self, payload: dict) -> None:
        self.counts[payload["status"]] += 1
        if payload["status"] not in ("optimal", "feasible"):
            self.log_warning(f"{payload['id']}: {payload['status']}: {payload['reason']}")
        try:
            data = m.dump(payload, "plan_status")
        except m.PayloadError as e:  # our bug, not the sender's: still answer, with a valid payload
            self.log_error(f"invalid outgoing plan_status payload: {e.reason}")
            data = m.dump(m.plan_error_payload(e.id, f"internal error: {e.reason}"), "plan_status")
        self.publish_text(self._status_pub, data)
        self.counts["answered"] += 1
        if getattr(self, "live", None) is not None:
            self.live.log_status(payload)


def main(args=None) -> int:
    return run_node(PlannerNode, "planner_node", args)


if __name__ == "__main__":
    sys.exit(main())
