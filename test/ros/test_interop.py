"""Working with the rest of ROS (issue 11 §2): namespaces, `/**` params files, restarts, supervision.

Real DDS on loopback; the node executables run as processes where the point is a
process boundary (a latched bad sample and a restarted planner, exit codes,
``bringup --processes`` under kill -9).
"""

from __future__ import annotations

import json
import os
import re
import signal
import subprocess

import pytest
from conftest import CLI, WAIT_S, translation_payload, wait_until, write_params
from std_msgs.msg import String

from nl2ltl_ros.ros.bringup import Session, node_command
from nl2ltl_ros.ros.qos import latched_qos

pytestmark = [pytest.mark.ros]


def _catches_sigint(pid: int) -> bool:
    """Whether process ``pid`` has a SIGINT handler (Python installs one early in its start-up)."""
    try:
        status = open(f"/proc/{pid}/status").read()
    except OSError:
        return False
    caught = next(int(ln.split()[1], 16) for ln in status.splitlines() if ln.startswith("SigCgt"))
    return bool(caught & 1 << (signal.SIGINT - 1))


def _wildcard_params(path, **values):
    """A params file in the shipped form: ``/**: ros__parameters: values``."""
    return write_params(path, "/**", **values)


@pytest.mark.timeout(300)
def test_two_namespaced_robots_each_plan_with_their_own_params_file(session_factory, tmp_path):
    robots = {"/r1": 10, "/r2": 14}
    sessions = {ns: session_factory(namespace=ns, real_planner=True,
                                    planner_params=str(_wildcard_params(tmp_path / f"{ns[1:]}.yaml", horizon=T,
                                                                        time_limit=30.0)))
                for ns, T in robots.items()}
    assert sessions["/r1"].planner_node.get_fully_qualified_name() == "/r1/planner_node"
    ids = {ns: s.client.send("visit the blue room") for ns, s in sessions.items()}
    for ns, s in sessions.items():
        a = s.client.wait(ids[ns], 2 * WAIT_S)
        assert a.status["status"] in ("optimal", "feasible"), a.status
        assert a.status["horizon"] == robots[ns] and len(a.path.poses) == robots[ns] + 1
        other = ids["/r2" if ns == "/r1" else "/r1"]
        assert other not in s.client.answers  # each robot hears only its own topics


@pytest.mark.timeout(400)
def test_planner_process_survives_a_latched_bad_sample_and_a_restart(tmp_path):
    """A latched sample the planner cannot read is answered as an error, and the planner keeps planning;
    a planner restarted after kill -9 gets the (again) latched bad sample first and survives it too.

    Each planner process meets a participant of its own: with Fast DDS's shared-memory transport a
    peer of a process killed with SIGKILL can keep writing into the dead process's port, and so never
    reach the process that takes the port over (eProsima/Fast-DDS#5469, open upstream).  What this
    test is about is the planner, not that transport bug, which CI once hit here (the restarted
    planner heard nothing for 120 s)."""
    pp = _wildcard_params(tmp_path / "p.yaml", horizon=10, time_limit=30.0)
    bad = ('{"id":"bad1","command":"c","status":"ok","ltl":"F \\ud800","canonical":"","confidence":1,'
           '"candidates":[],"model":"","latency_ms":0,"error":null}')
    for attempt in range(2):  # the second is the restart after kill -9
        with Session(nodes=()) as s:
            pub = s.client.create_publisher(String, "ltl", latched_qos())
            pub.publish(String(data=bad))  # latched: the planner that starts gets it first
            log = open(tmp_path / f"planner-{attempt}.log", "w+")
            proc = subprocess.Popen(node_command("planner_node", str(pp)), stdout=log, stderr=subprocess.STDOUT)
            try:
                heard = wait_until(lambda: s.client.answers.get("bad1") and s.client.answers["bad1"].status, 2 * WAIT_S)
                assert heard, (f"ltl subscribers seen {pub.get_subscription_count()}, plan_status publishers seen "
                               f"{s.client.count_publishers('plan_status')}\n" + open(log.name).read()[-2000:])
                assert "surrogate" in s.client.answers["bad1"].status["reason"]
                assert proc.poll() is None, "the planner died on the latched sample"
                ident = f"good{attempt}"
                pub.publish(String(data=json.dumps(translation_payload(ident, "F(blue_room)"))))
                assert wait_until(lambda: s.client.answers.get(ident) and s.client.answers[ident].status)
                assert s.client.answers[ident].status["status"] in ("optimal", "feasible")
                pub.publish(String(data=bad))  # the bad sample is the latched one again when it is killed
            finally:
                proc.send_signal(signal.SIGKILL)
                proc.wait(WAIT_S)
                log.close()


@pytest.mark.timeout(300)
@pytest.mark.parametrize("node, arg, words", [
    ("planner_node", "horizon:=500", "horizon=500 is out of range [1, 400]"),
    ("planner_node", "start:=[.nan, .nan, .nan]", "start=[nan, nan, nan] must be finite"),
    ("translator_node", "beam_size:=10000", "beam_size=10000 is out of range [1, 64]"),
])
def test_out_of_range_parameter_exits_2_with_one_line(node, arg, words):
    out = subprocess.run(node_command(node, "", ["-p", arg]), capture_output=True, text=True, timeout=240)
    assert out.returncode == 2, out.stderr[-2000:]
    lines = [ln for ln in out.stderr.splitlines() if ln.strip()]
    assert lines == [f"{node}: error: invalid parameter: {words}"], out.stderr[-2000:]


def test_send_refuses_text_that_is_not_utf8():
    out = subprocess.run([os.fsencode(a) for a in CLI] + [b"send", b"caf\xe9"], capture_output=True, timeout=120)
    assert out.returncode == 2 and b"not valid UTF-8 (byte 0xe9 at position 3)" in out.stderr
    assert b"Traceback" not in out.stderr


@pytest.mark.slow
@pytest.mark.timeout(600)
def test_bringup_processes_restarts_a_killed_child_and_keeps_the_other(bringup, tiny_model, tmp_path):
    tp = _wildcard_params(tmp_path / "t.yaml", model_dir=str(tiny_model), confidence_threshold=0.0)
    pp = _wildcard_params(tmp_path / "p.yaml", horizon=16, time_limit=5.0)
    b = bringup("--processes", "--namespace", "sup", "--translator-params", str(tp), "--planner-params", str(pp),
                "--ros-args", "-p", "horizon:=12")
    assert wait_until(lambda: b.find("started translator_node")), b.log()
    tpid, ppid = map(int, re.findall(r"pid (\d+)", b.find("started translator_node")))
    with Session(nodes=(), namespace="/sup") as s:
        assert s.client.wait_for_nodes(2 * WAIT_S), b.log()[-3000:]
        os.kill(ppid, signal.SIGKILL)
        assert wait_until(lambda: b.find("restarted it as pid")), b.log()[-3000:]
        assert wait_until(lambda: s.client.count_publishers("plan_status") > 0, 2 * WAIT_S)
        os.kill(tpid, 0)  # the translator was kept (raises if it is gone)
    sent = subprocess.run(CLI + ["send", "go to the blue room", "--json", "--namespace", "/sup", "--timeout", "120"],
                          capture_output=True, text=True, timeout=240)
    assert sent.returncode in (0, 1), sent.stderr  # 1: the tiny model's formula may be infeasible
    status = json.loads(sent.stdout.splitlines()[1])
    assert status["horizon"] in (0, 12)  # --ros-args -p horizon:=12 reached the restarted planner
    assert b.proc.poll() is None
    assert b.stop() == 0, b.log()[-2000:]


@pytest.mark.slow
@pytest.mark.timeout(600)
def test_bringup_processes_stops_cleanly_on_ctrl_c_right_after_a_restart(bringup, tiny_model, tmp_path):
    """Ctrl-C while the restarted planner imports (once its Python handles SIGINT: before that the
    signal kills it silently, which is clean).  Before sigint.py the interrupted import printed a
    KeyboardInterrupt traceback or, inside numpy, exited 1; test_supervisor.py has the deterministic
    cases."""
    tp = _wildcard_params(tmp_path / "t.yaml", model_dir=str(tiny_model))
    b = bringup("--processes", "--translator-params", str(tp))
    assert wait_until(lambda: b.find("started translator_node")), b.log()
    ppid = int(re.findall(r"pid (\d+)", b.find("started translator_node"))[1])
    assert wait_until(lambda: b.find("planning in world"), 2 * WAIT_S), b.log()[-3000:]
    os.kill(ppid, signal.SIGKILL)
    assert wait_until(lambda: b.find("restarted it as pid")), b.log()[-3000:]
    new = int(b.find("restarted it as pid").split()[-1])
    assert wait_until(lambda: _catches_sigint(new), every=0.005), b.log()[-3000:]
    assert b.stop() == 0, b.log()[-3000:]
    assert "Traceback" not in b.log() and "on shutdown" not in b.log(), b.log()[-3000:]
    assert b.log().count("restarted it as pid") == 1


@pytest.mark.slow
@pytest.mark.timeout(300)
@pytest.mark.parametrize("mode", [[], ["--processes"]], ids=["one-process", "processes"])
def test_bringup_passes_ros_args_and_stops_with_2_on_a_bad_parameter(mode, tiny_model, tmp_path):
    tp = _wildcard_params(tmp_path / "t.yaml", model_dir=str(tiny_model))
    out = subprocess.run(CLI + ["bringup", *mode, "--translator-params", str(tp), "--ros-args", "-p", "horizon:=500"],
                         capture_output=True, text=True, timeout=240)
    assert out.returncode == 2, out.stdout[-2000:] + out.stderr[-2000:]
    assert "horizon=500 is out of range [1, 400]" in out.stdout + out.stderr
    assert "Traceback" not in out.stdout + out.stderr


@pytest.mark.timeout(300)
def test_bringup_processes_stops_when_a_node_cannot_start(tmp_path):
    out = subprocess.run(CLI + ["bringup", "--processes", "--model-dir", str(tmp_path / "no-model")],
                         capture_output=True, text=True, timeout=240)
    assert out.returncode == 1, out.stdout[-2000:] + out.stderr[-2000:]
    assert "translator_node could not start (exit code 1" in out.stdout and "no-model" in out.stderr
    assert out.stdout.count("started translator_node") == 1 and "restarted" not in out.stdout
