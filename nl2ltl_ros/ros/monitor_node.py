"""monitor_node: judges the active plan's formula on the flown trajectory, publishes ``monitor``.

Subscribes ``plan_status`` (the planner's answers) and ``odom``.  Each planned answer
(optimal/feasible, with a Path) becomes the active plan: its formula is judged on the AP
valuations of the odometry positions from the plan's first stamp on
(:class:`nl2ltl_ros.flight.TraceMonitor`), and ``monitor`` (std_msgs/String, latched, JSON per
``msg_schemas/monitor.schema.json``) carries ``pending`` first, then every change of verdict,
ending with a final ``satisfied`` or ``violated`` (``preempted`` when another plan became active
first).  Each id gets one final verdict: a replayed status (same id and Path) re-sends it and is
never judged again.  Odometry of the last ``history`` seconds (at most ``history_samples``
samples) is kept, so a status that arrives after its flight began is judged from the start;
odometry stamped 0 or in the future is ignored, never trusted.
Parameters: :class:`nl2ltl_ros.flight.MonitorConfig`.

:class:`MonitorWatcher` (for tests, the demo and ``bringup --sim``) collects verdicts by id;
:func:`add_flight_nodes` adds a sim and a monitor to a running :class:`~.bringup.Session`.
"""

from __future__ import annotations

import collections
import json
import sys
import threading
import time
from typing import Optional, Sequence

import numpy as np
from nav_msgs.msg import Odometry
from rclpy.callback_groups import MutuallyExclusiveCallbackGroup
from rclpy.node import Node
from std_msgs.msg import String

from ..flight import MonitorConfig, TraceMonitor, parse_formula
from ..flight.start import MAX_CLOCK_SKEW_S
from . import messages as m
from .flight_node import FlightNode
from .odom import OdomError, odom_reader_qos, odometry_to_state
from .qos import latched_qos, result_reader_qos
from .sim_node import SimNode
from .spin import run_node

PLANNED = ("optimal", "feasible")
FINALS_KEPT = 1000  # final verdicts remembered by id, re-sent for a replayed plan status
PUBLISHED_KEPT = 1000  # MonitorNode.published: the latest payloads (for tests and tools)


def monitor_payload(active: dict, mon: TraceMonitor) -> dict:
    s = mon.state
    return {"id": active["id"], "formula": active["ltl"], "verdict": s.verdict.value, "time": s.time,
            "final": s.final, "reason": s.reason, "samples": s.samples, "plan_start": mon.start_time,
            "plan_end": mon.end_time, "command": active.get("command", "")}


class MonitorNode(FlightNode):
    """``MonitorNode(*, node_name="monitor_node", namespace=None, context=None, parameter_overrides=None,
    cli_args=None)``."""

    config_class = MonitorConfig

    def __init__(self, *, node_name: str = "monitor_node", **node_args) -> None:
        super().__init__(node_name, **node_args)
        self.settings: MonitorConfig
        # (stamp, state), bounded by count as well as by time (a flood at any rate stays bounded)
        self._history: collections.deque = collections.deque(maxlen=self.settings.history_samples)
        self._active: Optional[dict] = None
        self._monitor: Optional[TraceMonitor] = None
        self._finals: collections.OrderedDict = collections.OrderedDict()  # id -> its one final payload
        self.published: collections.deque = collections.deque(maxlen=PUBLISHED_KEPT)  # the latest payloads
        group = MutuallyExclusiveCallbackGroup()  # one at a time: no locks around the trace
        self._pub = self.create_publisher(String, "monitor", latched_qos())
        self.create_subscription(String, "plan_status", self._on_status, result_reader_qos(), callback_group=group)
        self.create_subscription(Odometry, "odom", self._on_odom, odom_reader_qos(), callback_group=group)
        self.get_logger().info(f"monitoring plans in world {self.world.name} on 'odom'; verdicts on 'monitor'")

    def _on_status(self, msg: String) -> None:
        self.guarded(self._status, msg)

    def _on_odom(self, msg: Odometry) -> None:
        self.guarded(self._odom, msg)

    def _status(self, msg: String) -> None:
        try:
            st = json.loads(msg.data)
        except json.JSONDecodeError:
            return
        if not isinstance(st, dict) or st.get("status") not in PLANNED or st.get("path_stamp") is None:
            return  # nothing new is flown; the active plan stays active
        if self._active is not None and st.get("id") == self._active["id"] and self._monitor is not None:
            return  # a resent answer of the plan being judged
        final = self._finals.get(st.get("id"))
        if final is not None and final["plan_start"] == _number(st.get("path_stamp")):
            self._send(final)  # a replayed status: its one final verdict again, never judged anew
            return
        try:
            formula = parse_formula(st["ltl"], self.settings.max_formula_nodes)
            t0 = float(st["path_stamp"])
            mon = TraceMonitor(formula, self.world, start_time=t0, end_time=t0 + int(st["horizon"]) * float(st["dt"]),
                               substeps=self.settings.substeps, max_nodes=self.settings.max_formula_nodes)
        except Exception as e:  # noqa: BLE001 - a formula we cannot judge must not stop the node
            self.get_logger().error(f"{st.get('id')}: cannot monitor {st.get('ltl')!r}: {e}")
            return
        if self._monitor is not None and self._active is not None:  # undecided: it gets its final answer now
            self._monitor.preempt(f"preempted by plan {st.get('id')} before a verdict")
            self._publish()
        self._active, self._monitor = st, mon
        for stamp, state in list(self._history):
            mon.add(stamp, state)
        self._publish()

    def _odom(self, msg: Odometry) -> None:
        try:
            state, stamp = odometry_to_state(msg, self.settings.frame_id)
        except OdomError as e:
            self.get_logger().warning(f"ignoring odom: {e}", throttle_duration_sec=5.0)
            return
        if not np.all(np.isfinite(state)):
            return
        now = self.get_clock().now().nanoseconds * 1e-9
        if not stamp > 0 or stamp > now + MAX_CLOCK_SKEW_S:  # never trusted: it would never leave the history
            self.get_logger().warning(f"ignoring odom stamped {stamp:.3f} (now {now:.3f}): unstamped or in the "
                                      "future", throttle_duration_sec=5.0)
            return
        self._history.append((stamp, state))
        while self._history and self._history[0][0] < now - self.settings.history:
            self._history.popleft()
        if self._monitor is not None and self._monitor.add(stamp, state):
            self._publish()

    def _publish(self) -> None:
        payload = monitor_payload(self._active, self._monitor)
        if not self._send(payload):
            return
        if payload["final"]:
            self._finals.pop(payload["id"], None)
            self._finals[payload["id"]] = payload
            while len(self._finals) > FINALS_KEPT:
                self._finals.popitem(last=False)
            text = f"{payload['id']}: {payload['verdict']}: {payload['reason']}"
            if payload["verdict"] == "satisfied":  # one call site per severity (rclpy requires it)
                self.get_logger().info(text)
            else:
                self.get_logger().warning(text)
            self._monitor = None  # judged; keep the verdict, stop watching

    def _send(self, payload: dict) -> bool:
        try:
            data = m.dump(payload, "monitor")
        except m.PayloadError as e:
            self.get_logger().error(f"invalid monitor payload: {e.reason}")
            return False
        self._pub.publish(String(data=data))
        self.published.append(payload)
        if self.live is not None:
            self.live.log_monitor(payload)
        return True


def _number(v) -> Optional[float]:
    try:
        return float(v)
    except (TypeError, ValueError, OverflowError):
        return None


class MonitorWatcher(Node):
    """Collects ``monitor`` verdicts by id and the latest ``odom`` state (some executor spins it)."""

    def __init__(self, *, node_name: str = "monitor_watcher", context=None, namespace: Optional[str] = None) -> None:
        super().__init__(node_name, context=context, namespace=namespace)
        self._cv = threading.Condition()
        self.verdicts: dict[str, list[dict]] = collections.defaultdict(list)
        self.odom_state: Optional[np.ndarray] = None
        self.odom_count = 0
        self.create_subscription(String, "monitor", self._on_monitor, result_reader_qos())
        self.create_subscription(Odometry, "odom", self._on_odom, odom_reader_qos())

    def _on_monitor(self, msg: String) -> None:
        payload = json.loads(msg.data)
        with self._cv:
            self.verdicts[payload["id"]].append(payload)
            self._cv.notify_all()

    def _on_odom(self, msg: Odometry) -> None:
        try:
            state, _ = odometry_to_state(msg)
        except OdomError:
            return
        with self._cv:
            self.odom_state, self.odom_count = state, self.odom_count + 1
            self._cv.notify_all()

    def wait_final(self, ident: str, timeout: float) -> Optional[dict]:
        """The final verdict for plan ``ident``, or the latest one by ``timeout`` (None if none came)."""
        end = time.monotonic() + timeout
        with self._cv:
            while not (self.verdicts.get(ident) and self.verdicts[ident][-1]["final"]):
                left = end - time.monotonic()
                if left <= 0:
                    break
                self._cv.wait(min(left, 0.1))
            got = self.verdicts.get(ident)
            return got[-1] if got else None

    def wait_odom(self, timeout: float, count: int = 1) -> bool:
        end = time.monotonic() + timeout
        with self._cv:
            while self.odom_count < count and time.monotonic() < end:
                self._cv.wait(0.05)
            return self.odom_count >= count


def add_flight_nodes(session, *, sim_params: Sequence[str] = (), monitor_params: Sequence[str] = (),
                     sim_overrides: Sequence = (), monitor_overrides: Sequence = (), rerun: str = "off",
                     namespace: Optional[str] = None, watcher: bool = True) -> Optional[MonitorWatcher]:
    """Add sim_node and monitor_node (and a :class:`MonitorWatcher`) to a Session.

    ``*_params``: ``--ros-args`` arguments (e.g. a params file); ``*_overrides``: Parameters;
    ``rerun``: both nodes' live stream.  The session destroys them on close."""
    from rclpy.parameter import Parameter

    live = [Parameter("rerun", value=rerun)] if rerun and rerun != "off" else []
    made: list = [SimNode(context=session.context, namespace=namespace, cli_args=list(sim_params),
                          parameter_overrides=live + list(sim_overrides)),
                  MonitorNode(context=session.context, namespace=namespace, cli_args=list(monitor_params),
                              parameter_overrides=live + list(monitor_overrides))]
    w = MonitorWatcher(context=session.context, namespace=namespace) if watcher else None
    if w is not None:
        made.append(w)
    session.sim_node, session.monitor_node = made[0], made[1]
    for n in made:
        session.nodes.append(n)
        session.executor.add_node(n)
    return w


def process_rerun(setting: str, node: str) -> str:
    """A node process's own rerun setting: ``save:FILE`` becomes ``save:FILE-<node>.rrd`` (processes
    cannot share one file; ``rerun`` opens the files together as one recording)."""
    kind, _, arg = (setting or "off").partition(":")
    if kind.strip().lower() != "save":
        return setting or "off"
    stem = arg.strip()[:-4] if arg.strip().endswith(".rrd") else arg.strip()
    return f"save:{stem}-{node}.rrd"


def flight_processes(namespace: Optional[str], ros_args: Sequence[str], rerun: str = "off") -> dict[str, list[str]]:
    """argv of sim_node and monitor_node for ``bringup --sim --processes``."""
    from .bringup import node_command

    out = {}
    for node in ("sim_node", "monitor_node"):
        live = ["-p", f"rerun:={process_rerun(rerun, node)}"] if rerun and rerun != "off" else []
        out[node] = node_command(node, "", [*ros_args, *live], namespace)
    return out


def main(args=None) -> int:
    return run_node(MonitorNode, "monitor_node", args, num_threads=1)


if __name__ == "__main__":
    sys.exit(main())
