"""The demo: model (cached) → nodes in this process → a handful of commands → table + .rrd."""

from __future__ import annotations

import math
import os
import random
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Optional

import numpy as np

COMMANDS = (
    "swing by landmark 1 before ending up in the red room",
    "go to the blue room",
    "reach the red room while always staying on the first floor",
    "stay out of the green room until you reach landmark 3",
    "head to the third landmark but not through the purple room",
)


def demo_env() -> None:
    """Loopback DDS and a random domain id, unless the user chose them."""
    os.environ.setdefault("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
    os.environ.setdefault("ROS_DOMAIN_ID", str(random.SystemRandom().randint(1, 100)))
    os.environ.setdefault("HF_HUB_OFFLINE", "1")
    os.environ.setdefault("TRANSFORMERS_OFFLINE", "1")


@dataclass
class PathPlan:
    """What a subscriber knows about a plan: the Path's poses + the plan_status payload."""

    status: str
    reason: str
    times: np.ndarray = field(default_factory=lambda: np.zeros(0))
    states: np.ndarray = field(default_factory=lambda: np.zeros((0, 12)))
    solve_time: float = 0.0
    loop_index: int = -1
    verified: bool = False


def _rpy(x: float, y: float, z: float, w: float) -> tuple[float, float, float]:
    roll = math.atan2(2 * (w * x + y * z), 1 - 2 * (x * x + y * y))
    pitch = math.asin(max(-1.0, min(1.0, 2 * (w * y - z * x))))
    yaw = math.atan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z))
    return roll, pitch, yaw


def plan_from_answer(status: Optional[dict], path) -> PathPlan:
    if status is None:
        return PathPlan("none", "no plan status received")
    plan = PathPlan(status["status"], status["reason"], solve_time=status["solve_time"],
                    loop_index=status["loop_index"], verified=status["verified"])
    if path is not None and path.poses:
        t0 = path.poses[0].header.stamp.sec + path.poses[0].header.stamp.nanosec * 1e-9
        plan.times = np.array([p.header.stamp.sec + p.header.stamp.nanosec * 1e-9 - t0 for p in path.poses])
        plan.states = np.zeros((len(path.poses), 12))
        for k, p in enumerate(path.poses):
            o = p.pose.orientation
            plan.states[k, :3] = (p.pose.position.x, p.pose.position.y, p.pose.position.z)
            plan.states[k, 3:6] = _rpy(o.x, o.y, o.z, o.w)
    return plan


def print_table(rows: list[dict], out=sys.stdout) -> None:
    head = ("command", "LTL", "conf.", "plan", "solve s")
    cells = [(r["command"], r["ltl"] or "-", "-" if r["confidence"] is None else f"{r['confidence']:.2f}",
              r["plan"], "-" if r["solve_time"] is None else f"{r['solve_time']:.2f}") for r in rows]
    widths = [min(max(len(h), *(len(c[i]) for c in cells)), 64) for i, h in enumerate(head)]

    def line(vals):
        return "  ".join(str(v)[:w].ljust(w) for v, w in zip(vals, widths))

    print(line(head), file=out)
    print("  ".join("-" * w for w in widths), file=out)
    for c in cells:
        print(line(c), file=out)


def run_demo(*, model_dir: Optional[Path], commands=COMMANDS, rrd: Optional[Path], spawn: bool = False,
             max_minutes: float, max_steps: Optional[int] = None, time_limit: Optional[float] = None,
             timeout: float = 120.0, log=print) -> tuple[int, list[dict]]:
    demo_env()
    t_start = time.perf_counter()
    from ..planning import Planner, PlannerConfig
    from ..resources import config_dir
    from ..ros.bringup import Session
    from ..translation import ModelLoadError, Translator, TranslatorConfig
    from .model import ensure_model

    if model_dir is None:
        report = ensure_model("drone", max_minutes=max_minutes, max_steps=max_steps, log=log)
        model_dir = report.model_dir
        if report.trained:
            log(f"      trained in {report.train_seconds / 60:.1f} min; cached for later runs")
    from .model import torch_threads

    try:
        translator = Translator.load(model_dir, TranslatorConfig(num_threads=torch_threads()))
    except ModelLoadError as e:
        log(f"error: {e}")
        return 1, []
    pcfg = PlannerConfig.from_yaml(config_dir() / "planner.yaml")
    if time_limit:
        pcfg = pcfg.replace(time_limit=float(time_limit))
    planner = Planner(pcfg)
    log(f"model {model_dir}; planner T={pcfg.horizon} x {pcfg.dt:g} s, limit {pcfg.time_limit:g} s; "
        f"starting the nodes (ROS_DOMAIN_ID={os.environ['ROS_DOMAIN_ID']})")
    rows = []
    with Session(translator=translator, planner=planner, translator_params="", planner_params="") as s:
        if not s.client.wait_for_nodes(10.0):
            log("error: the nodes did not come up")
            return 1, []
        ids = [s.client.send(c) for c in commands]
        for c, i in zip(commands, ids):
            a = s.client.wait(i, timeout)
            t = a.translation or {}
            plan = plan_from_answer(a.status, a.path)
            if t.get("status") not in (None, "ok"):
                plan.status = f"({t['status']})"
            rows.append({"id": i, "command": c, "ltl": t.get("ltl", ""), "confidence": t.get("confidence"),
                         "translation": t.get("status", "none"), "plan": plan.status,
                         "solve_time": a.status["solve_time"] if a.status else None, "_plan": plan,
                         "latency_s": (a.planned_at or a.translated_at or a.sent_at) - a.sent_at})
    print_table(rows)
    unsure = sum(r["translation"] == "clarify" for r in rows)
    if unsure > len(rows) // 2:
        steps = _trained_steps(Path(model_dir))
        log(f"note: the model was unsure of {unsure} of {len(rows)} commands (status clarify: the robot asks "
            f"instead of acting){f'; it trained only {steps} steps' if steps is not None else ''}. "
            "Train longer on an idle machine: nl2ltl-ros demo --retrain --max-minutes 14")
    if rrd or spawn:
        from ..viz import PlanRecording

        if spawn and not rrd:
            _analytics_off()
        rec = PlanRecording(planner.world, rrd, spawn=spawn and not rrd)
        for r in rows:
            rec.add_plan(r["command"], r["ltl"], r["_plan"], confidence=r["confidence"],
                         translation_status=r["translation"])
        rec.close()
        if rrd:
            log(f"rerun recording: {rrd}  (view: rerun {rrd})")
        if spawn and rrd:
            _spawn_viewer(rrd, log)
    log(f"demo finished in {time.perf_counter() - t_start:.0f} s")
    ok = all(r["plan"] in ("optimal", "feasible") for r in rows)
    return (0 if ok else 1), rows


def _trained_steps(model_dir: Path) -> Optional[int]:
    import json

    try:
        return int(json.loads((model_dir / "demo_model.json").read_text())["steps"])
    except (OSError, ValueError, KeyError, TypeError):
        return None


def _spawn_viewer(rrd: Path, log) -> None:
    import shutil
    import subprocess

    exe = shutil.which("rerun") or str(Path(sys.executable).with_name("rerun"))
    if not Path(exe).exists() or not (os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY")):
        log("no rerun viewer / display here; open the recording elsewhere with `rerun FILE`")
        return
    _analytics_off()
    subprocess.Popen([exe, str(rrd)], start_new_session=True)


def _analytics_off() -> None:
    """rerun's viewer collects usage analytics unless opted out; `rerun analytics disable` opts out."""
    import shutil
    import subprocess

    exe = shutil.which("rerun") or str(Path(sys.executable).with_name("rerun"))
    if Path(exe).exists():
        subprocess.run([exe, "analytics", "disable"], capture_output=True, timeout=30)
