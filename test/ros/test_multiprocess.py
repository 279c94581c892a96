"""The two node executables as separate processes + a test client, over DDS on loopback.

Uses the real translator (a tiny model trained in seconds, so its answers are poor;
``confidence_threshold: 0.0`` makes every answer ``ok``) and the real planner (a short
horizon).  Then kill -9 and restart each node.
"""

from __future__ import annotations

import signal
import subprocess

import pytest
from conftest import STOP_S, WAIT_S, wait_until, write_params

from nl2ltl_ros.ros import messages as m
from nl2ltl_ros.ros.bringup import Session, node_command

pytestmark = [pytest.mark.ros, pytest.mark.slow]


def _satisfies(ltl, path, world, loop):
    import spot

    from nl2ltl_ros.ltl import evaluate, from_spot
    from nl2ltl_ros.ros.convert import path_positions

    return evaluate(from_spot(spot.formula(ltl)), world.valuations(path_positions(path)[:-1]), loop_start=loop)


class Procs:
    def __init__(self, tmp_path, tparams, pparams):
        self.tmp, self.params = tmp_path, {"translator_node": tparams, "planner_node": pparams}
        self.procs: dict[str, subprocess.Popen] = {}
        self.logs: list = []

    def start(self, node: str) -> subprocess.Popen:
        log = open(self.tmp / f"{node}-{len(self.logs)}.log", "w+")
        self.logs.append(log)
        p = subprocess.Popen(node_command(node, str(self.params[node])), stdout=log, stderr=subprocess.STDOUT)
        self.procs[node] = p
        return p

    def kill(self, node: str) -> None:
        p = self.procs.pop(node)
        p.send_signal(signal.SIGKILL)
        p.wait(WAIT_S)

    def stop_all(self) -> None:
        for p in self.procs.values():
            p.send_signal(signal.SIGINT)
        for p in self.procs.values():
            try:
                p.wait(STOP_S)
            except subprocess.TimeoutExpired:
                p.kill()
        for log in self.logs:
            log.close()


@pytest.fixture
def procs(tmp_path, tiny_model):
    tp = write_params(tmp_path / "translator.yaml", "translator_node", model_dir=str(tiny_model),
                      confidence_threshold=0.0)
    pp = write_params(tmp_path / "planner.yaml", "planner_node", horizon=16, time_limit=30.0)
    ps = Procs(tmp_path, tp, pp)
    yield ps
    ps.stop_all()


def test_two_processes_command_to_path_then_kill_and_restart(procs):
    from nl2ltl_ros.planning import load_world

    world = load_world("drone")
    procs.start("translator_node")
    procs.start("planner_node")
    with Session(nodes=()) as s:
        assert s.client.wait_for_nodes(2 * WAIT_S), "nodes did not come up"
        i = s.client.send("swing by landmark 1 before ending up in the red room")
        a = s.client.wait(i, 2 * WAIT_S, resend_every=5.0)
        assert a.translation and m.schema_errors(a.translation, "translation") == []
        assert a.translation["status"] == "ok" and a.translation["model"]
        assert a.status and m.schema_errors(a.status, "plan_status") == []
        assert a.status["status"] in ("optimal", "feasible", "infeasible"), a.status
        if a.status["status"] != "infeasible":
            assert a.path is not None and len(a.path.poses) == 17
            assert _satisfies(a.translation["ltl"], a.path, world, a.status["loop_index"])

        # planner killed and restarted: it gets the latched formula again and re-plans that id
        procs.kill("planner_node")
        before = a.status_count
        procs.start("planner_node")
        assert wait_until(lambda: s.client.answers[i].status_count > before, 2 * WAIT_S), \
            "restarted planner did not resume"

        # translator killed and restarted: new commands are answered again
        procs.kill("translator_node")
        procs.start("translator_node")
        assert s.client.wait_for_nodes(2 * WAIT_S)
        j = s.client.send("go to the blue room")
        b = s.client.wait(j, 2 * WAIT_S, resend_every=2.0)  # the first may reach the dead process
        assert b.translation and b.translation["status"] == "ok" and b.status is not None


def test_model_load_failure_exits_nonzero_with_a_clear_message(tmp_path):
    params = write_params(tmp_path / "bad.yaml", "translator_node", model_dir=str(tmp_path / "no-model"))
    out = subprocess.run(node_command("translator_node", str(params)), capture_output=True, text=True, timeout=240)
    assert out.returncode == 1
    assert "cannot load the translation model" in out.stderr and "no-model" in out.stderr
