"""The colcon route: build the package as ament_python in a scratch workspace and run the
installed executables from ``install/nl2ltl_ros/lib/nl2ltl_ros/`` with a params file.

Here ROS comes from PyPI wheels and colcon from ``colcon-common-extensions`` (pip); on a
ROS install the same ``colcon build`` + ``ros2 run nl2ltl_ros translator_node --ros-args
--params-file ...`` applies.
"""

from __future__ import annotations

import os
import shutil
import signal
import subprocess
import sys
from pathlib import Path

import pytest
from conftest import STOP_S, WAIT_S, write_params

pytestmark = [pytest.mark.ros, pytest.mark.slow]

REPO = Path(__file__).resolve().parents[2]
COLCON = Path(sys.executable).with_name("colcon")
KEEP = ("setup.py", "setup.cfg", "package.xml", "README.md", "resource", "config", "msg_schemas", "nl2ltl_ros")


@pytest.fixture(scope="module")
def workspace(tmp_path_factory):
    if not COLCON.exists() and not shutil.which("colcon"):
        pytest.skip("colcon not installed (pip install colcon-common-extensions)")
    ws = tmp_path_factory.mktemp("ws")
    src = ws / "src" / "nl2ltl_ros"
    src.mkdir(parents=True)
    for name in KEEP:
        p = REPO / name
        if p.is_dir():
            shutil.copytree(p, src / name, ignore=shutil.ignore_patterns("__pycache__", "*.pyc"))
        else:
            shutil.copy2(p, src / name)
    exe = str(COLCON) if COLCON.exists() else shutil.which("colcon")
    out = subprocess.run([exe, "build", "--packages-select", "nl2ltl_ros", "--event-handlers", "console_direct-"],
                         cwd=ws, capture_output=True, text=True, timeout=600)
    assert out.returncode == 0, out.stdout[-3000:] + out.stderr[-3000:]
    return ws


def _env(ws: Path) -> dict:
    prefix = ws / "install" / "nl2ltl_ros"
    site = next(prefix.glob("lib/python3*/site-packages"))
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join([str(site), env.get("PYTHONPATH", "")]).rstrip(os.pathsep)
    env["AMENT_PREFIX_PATH"] = os.pathsep.join([str(prefix), env.get("AMENT_PREFIX_PATH", "")]).rstrip(os.pathsep)
    env.pop("NL2LTL_ROS_SHARE", None)
    env["PYTHONFAULTHANDLER"] = "1"
    return env


def test_colcon_installs_executables_and_share(workspace):
    prefix = workspace / "install" / "nl2ltl_ros"
    for exe in ("translator_node", "planner_node", "nl2ltl-ros"):
        assert (prefix / "lib" / "nl2ltl_ros" / exe).is_file(), exe
    share = prefix / "share" / "nl2ltl_ros"
    for f in ("package.xml", "config/translator.yaml", "config/planner.yaml", "msg_schemas/translation.schema.json",
              "msg_schemas/plan_status.schema.json"):
        assert (share / f).is_file(), f
    assert (prefix.parent.parent / "install" / "setup.bash").is_file()
    code = ("import nl2ltl_ros.resources as r, nl2ltl_ros.ros.translator_node as t, nl2ltl_ros.viz as v; "
            "print(t.__file__); print(v.__file__); print(r.share_dir())")
    out = subprocess.run([sys.executable, "-c", code], cwd="/", env=_env(workspace),
                         capture_output=True, text=True, timeout=180)
    assert out.returncode == 0, out.stderr
    node_file, viz_file, share_line = out.stdout.splitlines()
    for f in (node_file, viz_file):
        assert f.startswith(str(workspace / "install")), f"the installed copy must be imported, got {f}"
    assert str(share) in share_line


def test_installed_translator_node_runs_with_a_params_file(workspace, tiny_model, tmp_path):
    from nl2ltl_ros.ros.bringup import Session

    exe = workspace / "install" / "nl2ltl_ros" / "lib" / "nl2ltl_ros" / "translator_node"
    share = workspace / "install" / "nl2ltl_ros" / "share" / "nl2ltl_ros"
    proc = subprocess.Popen([str(exe), "--ros-args", "--params-file", str(share / "config" / "translator.yaml"),
                             "-p", f"model_dir:={tiny_model}", "-p", "confidence_threshold:=0.0"],
                            cwd="/", env=_env(workspace), stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    try:
        with Session(nodes=()) as s:
            assert s.client.wait_for_nodes(2 * WAIT_S, planner=False), "installed translator_node did not come up"
            i = s.client.send("go to the blue room")
            a = s.client.wait(i, 2 * WAIT_S, plan=False, resend_every=3.0)
            assert a.translation and a.translation["status"] == "ok"
            assert a.translation["model"] == str(tiny_model)
    finally:
        proc.terminate()
        try:
            log = proc.communicate(timeout=STOP_S)[0]
        except subprocess.TimeoutExpired:  # SIGABRT: PYTHONFAULTHANDLER prints where every thread is
            proc.send_signal(signal.SIGABRT)
            log = proc.communicate(timeout=STOP_S)[0]
            pytest.fail(f"translator_node did not stop on SIGTERM within {STOP_S:g} s:\n{log[-6000:]}")
    assert "translating commands with" in log


def test_installed_planner_node_refuses_bad_params(workspace, tmp_path):
    exe = workspace / "install" / "nl2ltl_ros" / "lib" / "nl2ltl_ros" / "planner_node"
    bad = write_params(tmp_path / "p.yaml", "planner_node", world="atlantis")
    out = subprocess.run([str(exe), "--ros-args", "--params-file", str(bad)], env=_env(workspace), cwd="/",
                         capture_output=True, text=True, timeout=240)
    assert out.returncode == 1 and "atlantis" in out.stderr
