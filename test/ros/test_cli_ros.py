"""`nl2ltl-ros send`, `bringup` and `demo` as a user runs them (subprocesses, DDS on loopback)."""

from __future__ import annotations

import subprocess

import pytest
from conftest import CLI

pytestmark = pytest.mark.ros


def test_send_prints_formula_and_plan(session_factory):
    session_factory()
    out = subprocess.run(CLI + ["send", "swing by landmark 1 before ending up in the red room", "--timeout", "60"],
                         capture_output=True, text=True, timeout=180)
    assert out.returncode == 0, out.stderr
    assert "ltl: F(landmark_1 & F(red_room))" in out.stdout
    assert "plan        optimal" in out.stdout and "poses" in out.stdout


def test_send_json_and_exit_codes(session_factory):
    session_factory()
    out = subprocess.run(CLI + ["send", "go to the kitchen", "--json", "--id", "k1", "--timeout", "60"],
                         capture_output=True, text=True, timeout=180)
    assert out.returncode == 1 and '"id": "k1"' in out.stdout and "unknown atomic proposition" in out.stdout
    out = subprocess.run(CLI + ["send", "   "], capture_output=True, text=True, timeout=120)
    assert out.returncode == 2


def test_send_without_nodes_fails_clearly():
    out = subprocess.run(CLI + ["send", "go", "--timeout", "2"], capture_output=True, text=True, timeout=120)
    assert out.returncode == 1 and "nl2ltl-ros bringup" in out.stderr


def test_bringup_help_lists_modes():
    out = subprocess.run(CLI + ["bringup", "--help"], capture_output=True, text=True, timeout=120)
    assert out.returncode == 0 and "--processes" in out.stdout


def test_demo_with_a_given_model_writes_table_and_recording(tiny_model, tmp_path):
    rrd = tmp_path / "demo.rrd"
    out = subprocess.run(CLI + ["demo", "--model-dir", str(tiny_model), "--time-limit", "5", "--rrd", str(rrd),
                                "go to the blue room", "swing by landmark 1 before ending up in the red room"],
                         capture_output=True, text=True, timeout=480)
    assert out.returncode in (0, 1), out.stderr[-2000:]  # 1: the tiny model's answers fall below the threshold
    lines = out.stdout.splitlines()
    head = next(i for i, ln in enumerate(lines) if ln.startswith("command"))
    assert all(w in lines[head] for w in ("LTL", "conf.", "plan", "from", "solve s", "monitor"))
    assert lines[head + 2].startswith("go to the blue room") and lines[head + 3].startswith("swing by")
    from rerun.chunk import RrdReader

    summary = str(RrdReader(rrd).store().summary())  # streamed live by the nodes; a chunk per line
    logged = sum(int(ln.split("rows=")[1].split()[0]) for ln in summary.splitlines() if ln.startswith("/log "))
    assert "/world/regions/red_room" in summary and logged >= 2  # a plan_status per command, and verdicts


def test_cached_model_is_not_retrained(tmp_path, monkeypatch):
    from nl2ltl_ros.demo import model

    d = tmp_path / "m"
    d.mkdir()
    (d / model.STAMP).write_text("{}")
    rep = model.ensure_model("drone", d, max_minutes=0.01)
    assert rep.trained is False and rep.model_dir == d


@pytest.mark.slow
@pytest.mark.parametrize("mode", [[], ["--processes"]], ids=["one-process", "two-processes"])
def test_bringup_then_send_then_ctrl_c(mode, bringup, tiny_model, tmp_path):
    from conftest import write_params

    tp = write_params(tmp_path / "t.yaml", "translator_node", model_dir=str(tiny_model), confidence_threshold=0.0)
    pp = write_params(tmp_path / "p.yaml", "planner_node", horizon=12, time_limit=5.0)
    b = bringup("--translator-params", str(tp), "--planner-params", str(pp), *mode)
    out = subprocess.run(CLI + ["send", "go to the blue room", "--timeout", "120"], capture_output=True,
                         text=True, timeout=240)
    assert "translation ok" in out.stdout, out.stdout + out.stderr + b.log()[-2000:]
    assert out.returncode in (0, 1) and "plan        " in out.stdout  # 1: the tiny model's formula may be infeasible
    assert b.stop() == 0, b.log()[-2000:]


def test_cli_does_not_import_rclpy():
    """cli/ goes through nl2ltl_ros.ros for everything ROS (send, bringup, demo)."""
    import ast
    from pathlib import Path

    import nl2ltl_ros.cli as cli

    ros_roots = {"rclpy", "std_msgs", "nav_msgs", "visualization_msgs", "rcl_interfaces", "geometry_msgs"}
    offenders = []
    for path in Path(cli.__file__).parent.glob("*.py"):
        for node in ast.walk(ast.parse(path.read_text())):
            names = [a.name for a in node.names] if isinstance(node, ast.Import) else (
                [node.module or ""] if isinstance(node, ast.ImportFrom) and not node.level else [])
            offenders += [f"{path.name}: {n}" for n in names if n.split(".")[0] in ros_roots]
    assert offenders == []


def test_the_dds_domain_and_discovery_range_are_said():
    from nl2ltl_ros.ros.bringup import describe_dds

    line = describe_dds({"ROS_DOMAIN_ID": "42", "ROS_AUTOMATIC_DISCOVERY_RANGE": "LOCALHOST"})
    assert "ROS_DOMAIN_ID=42" in line and "this machine only" in line and "SUBNET" in line
    assert "ROS's default" in describe_dds({}) and "other machines" in describe_dds({})
