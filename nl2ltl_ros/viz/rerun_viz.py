"""rerun recordings of a world and its plans (``.rrd`` written offline, or a spawned viewer).

Entities::

    world                     ViewCoordinates, right-handed Z-up (static)
    world/regions/<ap>        Boxes3D, labelled, coloured (static)
    world/obstacles/<name>    Boxes3D (static)
    world/start               Points3D (static)
    world/plan                LineStrips3D of the current plan's knots
    world/drone               Transform3D (position + attitude) over the ``time`` timeline
    world/drone/body          Boxes3D, the drone itself (static, moves with its transform)
    command                   TextDocument: the command, its LTL and confidence
    status                    TextDocument: plan status, solve time, verification
    log                       TextLog: one line per command

Timelines: ``time`` (seconds; plans follow each other) and ``command`` (index).
The default blueprint shows a 3D view beside a status panel.  No network
traffic: recordings go to a file unless ``spawn=True``.
"""

from __future__ import annotations

import math
import os
from pathlib import Path
from typing import Any, Optional, Union

import numpy as np
import rerun as rr
import rerun.blueprint as rrb

APP_ID = "nl2ltl_ros"


def blueprint(monitor: bool = False) -> rrb.Blueprint:
    """A 3D view beside the text panels: status, command and log; ``monitor``: the live
    monitor's verdicts on top (the running nodes' streams)."""
    panels = [rrb.TextDocumentView(origin="status", name="Status"),
              rrb.TextDocumentView(origin="command", name="Command"),
              rrb.TextLogView(origin="log", name="Log")]
    shares = [2, 2, 3]
    if monitor:
        panels, shares = [rrb.TextDocumentView(origin="monitor", name="Monitor"), *panels], [1, *shares]
    return rrb.Blueprint(
        rrb.Horizontal(rrb.Spatial3DView(origin="world", name="3D"), rrb.Vertical(*panels, row_shares=shares),
                       column_shares=[3, 1]),
        collapse_panels=False,
    )


def quat_xyzw(roll: float, pitch: float, yaw: float) -> list[float]:
    cr, sr = math.cos(roll / 2), math.sin(roll / 2)
    cp, sp = math.cos(pitch / 2), math.sin(pitch / 2)
    cy, sy = math.cos(yaw / 2), math.sin(yaw / 2)
    return [sr * cp * cy - cr * sp * sy, cr * sp * cy + sr * cp * sy,
            cr * cp * sy - sr * sp * cy, cr * cp * cy + sr * sp * sy]


def log_world(rec: rr.RecordingStream, w: Any) -> None:
    """Static entities: Z-up view coordinates, regions, obstacles, start, bounds, the drone's body."""
    rec.log("world", rr.ViewCoordinates.RIGHT_HAND_Z_UP, static=True)
    for name, region in w.regions.items():
        lo, hi = region.box
        rec.log(f"world/regions/{name}", rr.Boxes3D(mins=[lo], sizes=[hi - lo], labels=[name],
                                                    colors=[region.color or (128, 128, 128)],
                                                    show_labels=True), static=True)
    for o in w.obstacles:
        lo, hi = o.box
        rec.log(f"world/obstacles/{o.name}", rr.Boxes3D(mins=[lo], sizes=[hi - lo], labels=[o.name],
                                                        colors=[(60, 60, 60)], fill_mode="solid"), static=True)
    rec.log("world/start", rr.Points3D([w.start], radii=0.12, colors=[(255, 255, 255)], labels=["start"]),
            static=True)
    lo, hi = w.bounds
    rec.log("world/bounds", rr.Boxes3D(mins=[lo], sizes=[hi - lo], colors=[(90, 90, 90)]), static=True)
    rec.log("world/drone/body", rr.Boxes3D(half_sizes=[[0.3, 0.3, 0.08]], colors=[(250, 250, 250)],
                                           fill_mode="solid"), static=True)


def _status_of(result: Any) -> str:
    return str(getattr(getattr(result, "status", None), "value", getattr(result, "status", "none")))


class PlanRecording:
    """``rec = PlanRecording(world, path="demo.rrd"); rec.add_plan(cmd, ltl, result); rec.close()``."""

    def __init__(self, world: Any, path: Union[str, Path, None] = None, *, spawn: bool = False,
                 application_id: str = APP_ID) -> None:
        # RERUN=off (as test/conftest.py sets) disables every stream; asking for a file
        # or a viewer here is explicit, so this stream (and its blueprint) are enabled.
        saved = os.environ.get("RERUN")
        os.environ["RERUN"] = "on"
        try:
            self.rec = rr.RecordingStream(application_id, default_enabled=True)
            self.path = Path(path) if path else None
            if self.path:
                self.path.parent.mkdir(parents=True, exist_ok=True)
                self.rec.save(self.path, default_blueprint=blueprint())
            elif spawn:
                self.rec.spawn(default_blueprint=blueprint())
            else:
                raise ValueError("give a path for the .rrd file, or spawn=True")
        finally:
            if saved is None:
                os.environ.pop("RERUN", None)
            else:
                os.environ["RERUN"] = saved
        self.world = world
        self.t = 0.0
        self.count = 0
        self._log_world()

    def _log_world(self) -> None:
        log_world(self.rec, self.world)

    def add_plan(self, command: str, ltl: str, result: Any, *, confidence: Optional[float] = None,
                 translation_status: str = "ok") -> None:
        """Log one command: texts at its start time, then the drone along the plan."""
        rec, status = self.rec, _status_of(result)
        rec.set_time("command", sequence=self.count)
        rec.set_time("time", duration=self.t)
        conf = "" if confidence is None else f" (confidence {confidence:.2f})"
        rec.log("command", rr.TextDocument(
            f"### Command {self.count + 1}\n\n> {command}\n\n**LTL** `{ltl or '-'}`{conf}\n\n"
            f"translation: {translation_status}", media_type=rr.MediaType.MARKDOWN))
        states = np.asarray(getattr(result, "states", np.zeros((0, 12))), float).reshape(-1, 12)
        times = np.asarray(getattr(result, "times", np.zeros(0)), float).reshape(-1)
        solve = float(getattr(result, "solve_time", 0.0) or 0.0)
        rec.log("status", rr.TextDocument(
            f"### {status.upper()}\n\n{getattr(result, 'reason', '')}\n\n"
            f"- solve time: {solve:.2f} s\n- knots: {len(states)}\n"
            f"- loop index: {getattr(result, 'loop_index', -1)}\n- verified: {getattr(result, 'verified', False)}",
            media_type=rr.MediaType.MARKDOWN))
        level = "INFO" if status in ("optimal", "feasible") else "WARN"
        rec.log("log", rr.TextLog(f"[{self.count + 1}] {status}: {command} -> {ltl}", level=level))
        if len(states):
            rec.log("world/plan", rr.LineStrips3D([states[:, :3]], radii=0.05, colors=[(255, 80, 200)],
                                                  labels=[f"{self.count + 1}: {ltl}"]))
            for t, s in zip(times, states):
                rec.set_time("time", duration=self.t + float(t))
                rec.log("world/drone", rr.Transform3D(translation=s[:3],
                                                      quaternion=rr.Quaternion(xyzw=quat_xyzw(*s[3:6]))))
            self.t += float(times[-1]) if len(times) else 0.0
        else:
            rec.log("world/plan", rr.Clear(recursive=False))
        self.t += 1.0
        self.count += 1

    def close(self) -> None:
        self.rec.flush()
        self.rec.disconnect()


def write_plan_recording(path: Union[str, Path], world: Any, result: Any, formula_text: str,
                         command: str = "") -> Path:
    """One plan as an ``.rrd`` file (``nl2ltl-ros plan --rrd``)."""
    rec = PlanRecording(world, path)
    rec.add_plan(command or formula_text, formula_text, result)
    rec.close()
    return Path(path)
