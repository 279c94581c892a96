"""Live rerun streams from the running nodes: ``rerun: off | spawn | connect:URL | save:FILE``.

The planner node streams the world, each plan, its formula and status; the simulator the
drone's pose; the monitor its verdicts.  Everything is logged on the ``ros_time`` timeline
(the ROS clock, as a timestamp), so plan, flight and verdicts line up in the viewer.

* ``spawn``: start a viewer (or reuse the one on port 9876) and stream to it;
* ``connect:URL``: stream to a running viewer, ``rr.connect_grpc(URL)``
  (``connect:`` alone: the default ``rerun+http://127.0.0.1:9876/proxy``);
* ``save:FILE``: write an ``.rrd`` file while the nodes run.

Nodes of one process asking for the same setting share one stream (one file, one
connection).  Nodes in several processes join one recording through the recording id:
``$NL2LTL_RERUN_RECORDING``, else one per ROS domain.  rerun's analytics are switched off
before the first stream opens.
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
import threading
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Optional

import numpy as np
import rerun as rr

from ..flight.config import rerun_problem
from .rerun_viz import APP_ID, quat_xyzw, blueprint, log_world

TIMELINE = "ros_time"
FLUSH_TIMEOUT_S = 3.0  # on close: how long to wait for a viewer to take what is buffered


@dataclass(frozen=True)
class LiveTarget:
    kind: str  # off | spawn | connect | save
    arg: str = ""  # the URL or the file


def parse_setting(text: str) -> LiveTarget:
    """``off``, ``spawn``, ``connect[:URL]`` or ``save:FILE``; ValueError for anything else."""
    if rerun_problem(text or "off"):
        raise ValueError(rerun_problem(text))
    kind, _, arg = (text or "off").strip().partition(":")
    return LiveTarget(kind.lower(), arg.strip())


_lock = threading.Lock()
_shared: dict[str, list] = {}  # setting -> [RecordingStream, users]
_analytics_done = False


def analytics_off() -> None:
    """Opt out of rerun's usage analytics (``rerun analytics disable``), once per process."""
    global _analytics_done
    if _analytics_done:
        return
    _analytics_done = True
    exe = shutil.which("rerun") or str(Path(sys.executable).with_name("rerun"))
    if Path(exe).exists():
        try:
            subprocess.run([exe, "analytics", "disable"], capture_output=True, timeout=30)
        except (OSError, subprocess.SubprocessError):
            pass


def recording_id() -> str:
    return os.environ.get("NL2LTL_RERUN_RECORDING") or f"nl2ltl_ros-domain{os.environ.get('ROS_DOMAIN_ID', '0')}"


def _open(target: LiveTarget) -> rr.RecordingStream:
    analytics_off()
    saved = os.environ.get("RERUN")
    os.environ["RERUN"] = "on"  # an explicit setting wins over RERUN=off (as the tests set)
    try:
        rec = rr.RecordingStream(APP_ID, recording_id=recording_id(), default_enabled=True)
    finally:
        if saved is None:
            os.environ.pop("RERUN", None)
        else:
            os.environ["RERUN"] = saved
    if target.kind == "save":
        Path(target.arg).parent.mkdir(parents=True, exist_ok=True)
        rec.save(target.arg, default_blueprint=blueprint(monitor=True))
    elif target.kind == "spawn":
        rec.spawn(default_blueprint=blueprint(monitor=True))
    else:
        rec.connect_grpc(target.arg or None, default_blueprint=blueprint(monitor=True))
    return rec


class LiveStream:
    """One node's handle on a (shared) live stream; :func:`open_live` makes them."""

    def __init__(self, setting: str, target: LiveTarget) -> None:
        self.setting, self.target = setting, target
        with _lock:
            entry = _shared.get(setting)
            if entry is None:
                entry = _shared[setting] = [_open(target), 0]
            entry[1] += 1
        self.rec: rr.RecordingStream = entry[0]
        self._closed = False

    def _at(self, stamp: float) -> None:
        self.rec.set_time(TIMELINE, timestamp=float(stamp))

    def log_world(self, world: Any) -> None:
        log_world(self.rec, world)

    def log_plan(self, status: dict, states, stamp: float) -> None:
        """A plan's knots as a line strip, at its Path's stamp."""
        self._at(stamp)
        pts = np.asarray(states, float).reshape(-1, 12)[:, :3]
        self.rec.log("world/plan", rr.LineStrips3D([pts], radii=0.05, colors=[(255, 80, 200)],
                                                   labels=[status.get("ltl") or "-"]))

    def log_status(self, status: dict) -> None:
        """One plan_status answer (any status): the command, formula and status panels, a log line."""
        stamp = status.get("path_stamp")
        self._at(stamp if stamp is not None else _now())
        ident, st, ltl = status.get("id", "?"), status.get("status", "?"), status.get("ltl") or "-"
        self.rec.log("command", rr.TextDocument(
            f"### {ident}\n\n> {status.get('command') or '(formula sent directly)'}\n\n**LTL** `{ltl}`",
            media_type=rr.MediaType.MARKDOWN))
        start = status.get("start")
        where = f"\n- start: {np.round(start[:3], 2).tolist()} from {status.get('start_source')}" if start else ""
        self.rec.log("status", rr.TextDocument(
            f"### {st.upper()}\n\n{status.get('reason', '')}\n\n- solve time: {status.get('solve_time', 0):.2f} s"
            f"\n- horizon: {status.get('horizon', 0)} x {status.get('dt', 0)} s{where}",
            media_type=rr.MediaType.MARKDOWN))
        level = "INFO" if st in ("optimal", "feasible") else "WARN"
        self.rec.log("log", rr.TextLog(f"{ident}: plan {st}: {ltl}", level=level))

    def log_pose(self, stamp: float, state) -> None:
        x = np.asarray(state, float).reshape(-1)
        self._at(stamp)
        self.rec.log("world/drone", rr.Transform3D(translation=x[:3],
                                                   quaternion=rr.Quaternion(xyzw=quat_xyzw(*x[3:6]))))

    def log_monitor(self, payload: dict) -> None:
        self._at(payload["time"])
        v = payload["verdict"]
        self.rec.log("monitor", rr.TextDocument(
            f"### {v.upper()}\n\n`{payload['formula']}`\n\n{payload['reason']}\n\n- plan: {payload['id']}"
            f"\n- samples: {payload['samples']}", media_type=rr.MediaType.MARKDOWN))
        level = {"satisfied": "INFO", "violated": "ERROR"}.get(v, "DEBUG")
        self.rec.log("log", rr.TextLog(f"{payload['id']}: monitor {v}", level=level))

    def close(self) -> None:
        if self._closed:
            return
        self._closed = True
        with _lock:
            entry = _shared.get(self.setting)
            if entry is None:
                return
            entry[1] -= 1
            last = entry[1] == 0
            if last:
                del _shared[self.setting]
        try:  # a viewer that went away (or never came) must not fail a node's shutdown
            self.rec.flush(timeout_sec=FLUSH_TIMEOUT_S)
            if last:
                self.rec.disconnect()
        except Exception:  # noqa: BLE001 - rerun's RuntimeError "gRPC has been unable to connect"
            pass


def _now() -> float:
    import time

    return time.time()


def open_live(setting: str, world: Any = None) -> Optional[LiveStream]:
    """A stream for the setting (ValueError when malformed), or None for ``off``; logs ``world`` if given."""
    target = parse_setting(setting)
    if target.kind == "off":
        return None
    live = LiveStream(setting.strip(), target)
    if world is not None:
        live.log_world(world)
    return live
