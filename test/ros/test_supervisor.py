"""Ctrl-C while a node starts or stops, and the supervisor of ``bringup --processes`` (sigint.py).

A CI run saw ``bringup --processes`` exit 1 on Ctrl-C after a restart: a SIGINT that reaches a
node while it imports can come out as another error (numpy's C-extension import turns it into an
ImportError, exit 1).  Each script below is a node process (``sys.argv[0]`` is a node's name)
that sends itself SIGINT at a chosen point of its life, with a "loader" that turns
KeyboardInterrupt into another error the way numpy does, so the outcome does not depend on timing.
"""

from __future__ import annotations

import signal
import subprocess
import sys
import textwrap

import pytest
from conftest import WAIT_S

from nl2ltl_ros.ros.sigint import node_process
from nl2ltl_ros.ros.supervisor import CLEAN_EXITS, Supervisor

pytestmark = [pytest.mark.ros]

HEAD = """
import os, signal, sys, time
sys.argv[0] = "planner_node"  # a node process (sigint.node_process)
import nl2ltl_ros.ros
def interrupted_load(what):
    # sends itself Ctrl-C, then "loads" for a while; turns KeyboardInterrupt into another error
    try:
        os.kill(os.getpid(), signal.SIGINT)
        time.sleep(0.5)
        print("loaded", flush=True)
    except BaseException as e:
        raise what("the load was interrupted") from e
"""


def _node_script(body: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-c", HEAD + textwrap.dedent(body)], capture_output=True, text=True,
                          timeout=4 * WAIT_S)


@pytest.mark.timeout(300)
def test_a_node_interrupted_while_importing_exits_0_without_a_traceback():
    out = _node_script("""
        interrupted_load(ImportError)  # numpy: "PyCapsule_Import could not import module datetime"
        from nl2ltl_ros.ros.planner_node import main
        sys.exit(main())
    """)
    assert out.returncode == 0, out.stderr[-3000:]
    assert "Traceback" not in out.stderr and "planning in world" not in out.stderr, out.stderr[-3000:]


@pytest.mark.timeout(300)
def test_a_node_interrupted_while_it_is_built_exits_0_without_spinning():
    out = _node_script("""
        import rclpy
        from rclpy.node import Node
        from nl2ltl_ros.ros.spin import run_node
        # rclpy's handler shuts the context down from a thread of its own, late at load (2 of 30 times
        # rclpy.ok() was still true right after the KeyboardInterrupt): here it is always late
        rclpy.ok = lambda context=None: True
        class Probe(Node):
            def __init__(self):
                interrupted_load(RuntimeError)  # e.g. a model load
                super().__init__("probe_node")
                self.create_timer(0.05, lambda: print("spinning", flush=True))
        sys.exit(run_node(Probe, "probe_node"))
    """)
    assert out.returncode == 0, out.stderr[-3000:]
    assert "cannot start" not in out.stderr and "Traceback" not in out.stderr, out.stderr[-3000:]
    assert "loaded" not in out.stdout and "spinning" not in out.stdout  # the load was cut short


@pytest.mark.timeout(300)
def test_a_ctrl_c_that_invalidates_the_context_before_the_executor_exists_is_a_stop():
    out = _node_script("""
        from rclpy.node import Node
        from nl2ltl_ros.ros.spin import run_node
        class Probe(Node):
            def __init__(self):
                super().__init__("probe_node")
                self.create_timer(0.05, lambda: print("spinning", flush=True))
                try:  # as the node is done: rclpy's thread shuts the context down
                    os.kill(os.getpid(), signal.SIGINT)
                    time.sleep(0.5)
                except KeyboardInterrupt:
                    pass  # a library that swallows it
                end = time.monotonic() + 60
                while self.context.ok() and time.monotonic() < end:
                    time.sleep(0.01)
        sys.exit(run_node(Probe, "probe_node"))
    """)
    assert out.returncode == 0, out.stderr[-3000:]  # was 1: "failed to create guard_condition", a traceback
    assert "Traceback" not in out.stderr and "spinning" not in out.stdout, out.stderr[-3000:]


@pytest.mark.timeout(300)
def test_a_second_sigint_does_not_interrupt_a_node_that_is_stopping():
    out = _node_script("""
        from rclpy.node import Node
        from nl2ltl_ros.ros.spin import run_node
        class Probe(Node):
            def __init__(self):
                super().__init__("probe_node")
                self.create_timer(0.05, lambda: os.kill(os.getpid(), signal.SIGINT))  # Ctrl-C while spinning
            def destroy_node(self):
                os.kill(os.getpid(), signal.SIGINT)  # the bringup forwarding a terminal's Ctrl-C
                time.sleep(0.5)
                print("destroyed", flush=True)
                super().destroy_node()
        sys.exit(run_node(Probe, "probe_node"))
    """)
    assert out.returncode == 0 and "destroyed" in out.stdout, out.stderr[-3000:]
    assert "Traceback" not in out.stderr, out.stderr[-3000:]


def test_node_process_names_the_node_executables_only():
    py = sys.executable
    assert node_process([py, "/ws/install/lib/nl2ltl_ros/planner_node", "--ros-args"], "/ws/lib/planner_node")
    assert node_process([py, "-m", "nl2ltl_ros.ros.translator_node"], "-m")
    assert node_process([py, "-c", "..."], "sim_node")
    assert not node_process([py, "-m", "pytest", "test/ros"], "-m")
    assert not node_process([py, "-m", "nl2ltl_ros.cli", "bringup"], "-m")
    assert not node_process([py, "/usr/bin/nl2ltl-ros", "bringup"], "/usr/bin/nl2ltl-ros")


def _mask(label: str, path) -> str:
    """Python that appends ``label`` and its blocked-signal mask to ``path``."""
    return (f"print({label!r}, int(next(l.split()[1] for l in open('/proc/self/status') "
            f"if l.startswith('SigBlk')), 16), file=open({str(path)!r}, 'a'))")


@pytest.mark.timeout(300)
def test_children_start_with_sigint_blocked_and_a_node_unblocks_it(tmp_path):
    out = tmp_path / "masks.txt"
    node = f"import sys; sys.argv[0] = 'monitor_node'; import nl2ltl_ros.ros; {_mask('node', out)}"
    with open(tmp_path / "log.txt", "w") as log:
        sup = Supervisor({"plain": [sys.executable, "-c", _mask("plain", out)],
                          "node": [sys.executable, "-c", node]}, out=log)
        sup.start()
        codes = [c.proc.wait(4 * WAIT_S) for c in sup.children]
    assert codes == [0, 0]
    masks = dict(line.split() for line in out.read_text().splitlines())
    sigint = 1 << (signal.SIGINT - 1)
    assert int(masks["plain"]) & sigint  # a Ctrl-C before the child can take one waits in the kernel
    assert not int(masks["node"]) & sigint  # the node took it over


@pytest.mark.timeout(300)
def test_poll_restarts_a_dead_child_but_not_while_stopping(tmp_path):
    with open(tmp_path / "out.txt", "w") as log:
        sup = Supervisor({"quick": [sys.executable, "-c", "pass"]}, out=log, min_uptime_s=0.0,
                         block_sigint=False)
        sup.start()
        first = sup.children[0].proc
        first.wait(4 * WAIT_S)
        assert sup.poll(stopping=lambda: True) is None and sup.children[0].proc is first
        assert sup.poll() is None and sup.children[0].proc is not first
        sup.stop()
    assert "restarted it as pid" in (tmp_path / "out.txt").read_text()


def test_clean_exits_are_a_stop_and_the_rest_are_named():
    sup = Supervisor({"a": ["x"], "b": ["y"], "c": ["z"]})
    for c in sup.children:
        c.proc = object()  # started (stop's codes are in the order of the started children)
    assert set(CLEAN_EXITS) == {0, 130, -signal.SIGINT, -signal.SIGTERM}
    assert sup.unclean([0, -signal.SIGINT, 130]) == []
    assert sup.unclean([1, 0, -signal.SIGKILL]) == [("a", 1), ("c", -signal.SIGKILL)]
