"""Fixtures for the ROS tests: tiny real model, sessions with fakes, bringup processes, helpers.

Every test builds its own ``rclpy.Context`` (through :class:`Session`) with an
executor bound to it; DDS stays on loopback with the run's random domain id
(``test/conftest.py``).

CI runs on a loaded 2-core machine: tests wait on conditions (:func:`wait_until`,
``client.wait``) with generous timeouts (:data:`WAIT_S`), never on a sleep; a timeout
is only reached when something is broken, so a long one costs nothing when all is well.
"""

from __future__ import annotations

import itertools
import json
import os
import random
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).parent))
try:
    import rclpy  # noqa: F401
except ImportError:  # no ROS 2 here: skip this folder instead of failing collection
    collect_ignore_glob = ["test_*.py"]

CLI = [sys.executable, "-m", "nl2ltl_ros.cli"]
WAIT_S = 60.0  # how long a test waits for what must come (discovery, an answer, a process starting)
STOP_S = 120.0  # how long a process gets to stop on Ctrl-C (a supervisor: 60 s per child)


_domains = itertools.count(random.SystemRandom().randrange(100))


@pytest.fixture(autouse=True)
def fresh_domain(monkeypatch):
    """A ROS domain of its own for every test (its sessions, the processes it starts): what an earlier
    test left behind is not heard here.  Under load a Session's close can time out before its nodes
    are destroyed, and a latched writer that lingers would answer the next test's late joiner."""
    monkeypatch.setenv("ROS_DOMAIN_ID", str(next(_domains) % 100 + 1))


def wait_until(pred, timeout: float = WAIT_S, every: float = 0.05) -> bool:
    """Poll ``pred()`` until it is true (True) or ``timeout`` seconds pass (False)."""
    end = time.monotonic() + timeout
    while True:
        if pred():
            return True
        if time.monotonic() >= end:
            return False
        time.sleep(every)


def translation_payload(ident: str, ltl: str, **kw) -> dict:
    """A valid ``ltl`` message (what translator_node publishes) for formula ``ltl``."""
    p = {"id": ident, "command": "c", "status": "ok", "ltl": ltl, "canonical": "", "confidence": 1.0,
         "candidates": [], "model": "test", "latency_ms": 0.0, "error": None}
    p.update(kw)
    return p


class Bringup:
    """``nl2ltl-ros bringup ARGS`` as a child process; its output lines are collected in a thread
    (so the pipe never fills)."""

    def __init__(self, args) -> None:
        self.proc = subprocess.Popen(CLI + ["bringup", *args], stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                                     text=True)
        self.lines: list[str] = []
        self._reader = threading.Thread(target=self._read, daemon=True)
        self._reader.start()

    def _read(self) -> None:
        for line in self.proc.stdout:
            self.lines.append(line)

    def log(self) -> str:
        return "".join(self.lines)

    def find(self, words: str):
        return next((ln for ln in list(self.lines) if words in ln), None)

    def halt(self) -> bool:
        """Ctrl-C (SIGINT; a supervisor stops its children), else kill; whether Ctrl-C was enough."""
        stopped = True
        if self.proc.poll() is None:
            self.proc.send_signal(signal.SIGINT)
            try:
                self.proc.wait(timeout=STOP_S)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.wait()
                stopped = False
        self._reader.join(10)
        return stopped

    def stop(self) -> int:
        """Ctrl-C and the exit code; fails the test when it does not stop within STOP_S."""
        if not self.halt():
            pytest.fail("bringup did not stop on Ctrl-C:\n" + self.log()[-2000:])
        return self.proc.returncode


@pytest.fixture
def bringup():
    """``bringup(*args) -> Bringup``; whatever is still running at the end is stopped."""
    started: list[Bringup] = []

    def start(*args) -> Bringup:
        b = Bringup(args)
        started.append(b)
        return b

    yield start
    for b in started:
        b.halt()


@pytest.fixture
def session_factory():
    from fakes import FakePlanner, FakeTranslator

    from nl2ltl_ros.ros.bringup import Session

    made = []

    def make(**kw):
        kw.setdefault("translator_params", "")
        kw.setdefault("planner_params", "")
        nodes = kw.get("nodes", ("translator", "planner"))
        if "translator" in nodes and kw.get("translator") is None and not kw.get("real_translator"):
            kw["translator"] = FakeTranslator()
        if "planner" in nodes and kw.get("planner") is None and not kw.get("real_planner"):
            kw["planner"] = FakePlanner()
        kw.pop("real_translator", None)
        kw.pop("real_planner", None)
        s = Session(**kw).start()
        made.append(s)
        assert s.client is None or s.client.wait_for_nodes(WAIT_S, planner="planner" in nodes,
                                                                   translator="translator" in nodes)
        return s

    yield make
    for s in made:
        s.close()


@pytest.fixture(scope="session")
def tiny_model(tmp_path_factory) -> Path:
    """A real translation model trained for a few steps (seconds; its answers are poor)."""
    pytest.importorskip("torch")
    from nl2ltl_ros.domain import load_domain
    from nl2ltl_ros.translation import TrainConfig, train

    out = tmp_path_factory.mktemp("tiny_model")
    dom = load_domain("drone")
    rows = [{"natural": dom.print(f, "canonical"), "raw_ltl": dom.print(f, "raw")} for f in dom.formulas[::6]]
    (out / "train.jsonl").write_text("".join(json.dumps(r) + "\n" for r in rows))
    train(TrainConfig(domain="drone", train_file=out / "train.jsonl", out_dir=out / "model", max_steps=4,
                      encoder_layers=1, decoder_layers=1, batch_size=8, learning_rate=1e-3, progress=False))
    return out / "model"


def write_params(path: Path, node: str, **values) -> Path:
    """A ROS params file ``node: ros__parameters: values`` (``node="/**"``: the shipped form, any node)."""
    import yaml

    path.write_text(yaml.safe_dump({node: {"ros__parameters": values}}))
    return path


def rss_mb() -> float:
    for line in Path(f"/proc/{os.getpid()}/status").read_text().splitlines():
        if line.startswith("VmRSS:"):
            return int(line.split()[1]) / 1024
    return 0.0
