"""The demo: a three-command mission, each planned from where the simulated drone is, flown and monitored.

Model (cached) → translator, planner, sim and monitor nodes in this process → the commands one
after another: each is translated, planned from the drone's odometry, flown by sim_node and
judged by monitor_node; the next is sent once the drone holds at the end of the previous plan.
Prints a table (command, LTL, confidence, plan, start, solve time, verdict) and, when asked,
streams everything live to rerun (``save:FILE`` by default: ``nl2ltl_demo.rrd``).
"""

from __future__ import annotations

import os
import random
import sys
import time
from pathlib import Path
from typing import Any, Optional

COMMANDS = (  # a mission through the building: each leg starts where the previous one ended
    "swing by landmark 1 before ending up in the red room",
    "go to the blue room",
    "head to the third landmark but not through the purple room",
)
PLANNED = ("optimal", "feasible")
FLIGHT_GRACE_S = 30.0  # beyond the plan's duration, how long to wait for the final verdict


def demo_env() -> None:
    """Loopback DDS and a random domain id, unless the user chose them."""
    os.environ.setdefault("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
    os.environ.setdefault("ROS_DOMAIN_ID", str(random.SystemRandom().randint(1, 100)))
    os.environ.setdefault("HF_HUB_OFFLINE", "1")
    os.environ.setdefault("TRANSFORMERS_OFFLINE", "1")


def rerun_setting(rerun: Optional[str], rrd: Optional[Path], spawn: bool) -> str:
    """``rerun`` as given, else a live viewer (``spawn``), else the file (``save:rrd``), else off."""
    if rerun:
        return rerun
    if spawn:
        return "spawn"
    return f"save:{rrd}" if rrd else "off"


def print_table(rows: list[dict], out=sys.stdout) -> None:
    head = ("command", "LTL", "conf.", "plan", "from", "solve s", "monitor")
    cells = [(r["command"], r["ltl"] or "-", "-" if r["confidence"] is None else f"{r['confidence']:.2f}",
              r["plan"], r["start_source"] or "-", "-" if r["solve_time"] is None else f"{r['solve_time']:.2f}",
              r["verdict"] or "-") for r in rows]
    widths = [min(max(len(h), *(len(c[i]) for c in cells)), 64) for i, h in enumerate(head)]

    def line(vals):
        return "  ".join(str(v)[:w].ljust(w) for v, w in zip(vals, widths))

    print(line(head), file=out)
    print("  ".join("-" * w for w in widths), file=out)
    for c in cells:
        print(line(c), file=out)


def fly_command(session, watcher, text: str, timeout: float, log) -> dict:
    """Send one command; when it is planned, wait until it is judged and the drone holds at the end."""
    i = session.client.send(text)
    a = session.client.wait(i, timeout)
    t, st = a.translation or {}, a.status
    row = {"id": i, "command": text, "ltl": t.get("ltl", ""), "confidence": t.get("confidence"),
           "translation": t.get("status", "none"), "plan": st["status"] if st else "none",
           "start_source": st.get("start_source") if st else None, "start": st.get("start") if st else None,
           "solve_time": st["solve_time"] if st else None, "verdict": None, "monitor": None,
           "latency_s": (a.planned_at or a.translated_at or a.sent_at) - a.sent_at}
    if t.get("status") not in (None, "ok"):
        row["plan"] = f"({t['status']})"
    if st and st["status"] in PLANNED:
        log(f"  {i}: {row['ltl']} planned from {row['start_source']}; flying {st['horizon'] * st['dt']:g} s")
        v = watcher.wait_final(i, st["horizon"] * st["dt"] + FLIGHT_GRACE_S)
        row["monitor"], row["verdict"] = v, (v["verdict"] if v else "none")
        if v:  # let the drone arrive: the next leg starts where this one holds
            time.sleep(max(0.0, min(v["plan_end"] - time.time(), st["horizon"] * st["dt"])) + 0.2)
    return row


def run_demo(*, model_dir: Optional[Path], commands=COMMANDS, rrd: Optional[Path], spawn: bool = False,
             rerun: Optional[str] = None, max_minutes: Optional[float], max_steps: Optional[int] = None,
             time_limit: Optional[float] = None, horizon: Optional[int] = None, translator: Any = None,
             timeout: float = 120.0, log=print) -> tuple[int, list[dict]]:
    """The mission; exit code 0 when every command was flown and judged ``satisfied``.

    ``translator``: an object with ``translate(text)`` instead of the model (tests)."""
    demo_env()
    t_start = time.perf_counter()
    from ..planning import Planner, PlannerConfig
    from ..resources import config_dir
    from ..ros.bringup import Session
    from ..ros.monitor_node import add_flight_nodes

    if translator is None:
        translator, model_dir = _load_translator(model_dir, max_minutes, max_steps, log)
        if translator is None:
            return 1, []
    pcfg = PlannerConfig.from_yaml(config_dir() / "planner.yaml")
    if time_limit:
        pcfg = pcfg.replace(time_limit=float(time_limit))
    if horizon:
        pcfg = pcfg.replace(horizon=int(horizon))
    planner = Planner(pcfg)
    setting = rerun_setting(rerun, rrd, spawn)
    live = ["-p", f"rerun:={setting}"] if setting != "off" else []  # every node of the session that has it
    log(f"model {model_dir or getattr(translator, 'name', 'given')}; planner T={pcfg.horizon} x {pcfg.dt:g} s, "
        f"limit {pcfg.time_limit:g} s; rerun {setting}; starting translator, planner, sim and monitor nodes "
        f"(ROS_DOMAIN_ID={os.environ['ROS_DOMAIN_ID']})")
    rows = []
    with Session(translator=translator, planner=planner, translator_params="", planner_params="",
                 ros_args=live) as s:
        watcher = add_flight_nodes(s, rerun=setting)
        if not (s.client.wait_for_nodes(10.0) and watcher.wait_odom(10.0, count=3)):
            log("error: the nodes did not come up")
            return 1, []
        for c in commands:
            rows.append(fly_command(s, watcher, c, timeout, log))
    print_table(rows)
    _explain(rows, model_dir, log)
    if setting.startswith("save:"):
        log(f"rerun recording: {setting[5:]}  (view: rerun {setting[5:]})")
    log(f"demo finished in {time.perf_counter() - t_start:.0f} s")
    ok = bool(rows) and all(r["verdict"] == "satisfied" for r in rows)
    return (0 if ok else 1), rows


def _load_translator(model_dir: Optional[Path], max_minutes, max_steps, log):
    from ..translation import ModelLoadError, Translator, TranslatorConfig
    from .model import ensure_model, torch_threads

    if model_dir is None:
        report = ensure_model("drone", max_minutes=max_minutes, max_steps=max_steps, log=log)
        model_dir = report.model_dir
        if report.trained:
            log(f"      trained in {report.train_seconds / 60:.1f} min; cached for later runs")
    try:
        return Translator.load(model_dir, TranslatorConfig(num_threads=torch_threads())), model_dir
    except ModelLoadError as e:
        log(f"error: {e}")
        return None, model_dir


def _explain(rows: list[dict], model_dir: Optional[Path], log) -> None:
    unsure = sum(r["translation"] == "clarify" for r in rows)
    if model_dir is not None and unsure > len(rows) // 2:
        steps = _trained_steps(Path(model_dir))
        log(f"note: the model was unsure of {unsure} of {len(rows)} commands (status clarify: the robot asks "
            f"instead of acting){f'; it trained only {steps} steps' if steps is not None else ''}. "
            "Train again on an idle machine: nl2ltl-ros demo --retrain")
    for r in rows:
        if r["verdict"] not in (None, "satisfied"):
            why = r["monitor"]["reason"] if r["monitor"] else "no verdict came"
            log(f"note: {r['id']} was {r['verdict']} in flight: {why}")


def _trained_steps(model_dir: Path) -> Optional[int]:
    import json

    try:
        return int(json.loads((model_dir / "demo_model.json").read_text())["steps"])
    except (OSError, ValueError, KeyError, TypeError):
        return None
