"""Fixtures for the ROS tests: tiny real model, sessions with fakes, helpers.

Every test builds its own ``rclpy.Context`` (through :class:`Session`) with an
executor bound to it; DDS stays on loopback with the run's random domain id
(``test/conftest.py``).
"""

from __future__ import annotations

import json
import os
import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).parent))
try:
    import rclpy  # noqa: F401
except ImportError:  # no ROS 2 here: skip this folder instead of failing collection
    collect_ignore_glob = ["test_*.py"]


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
        assert s.client is None or s.client.wait_for_nodes(10.0, planner="planner" in nodes,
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
    """A ROS params file ``node: ros__parameters: values``."""
    import yaml

    path.write_text(yaml.safe_dump({node: {"ros__parameters": values}}))
    return path


def rss_mb() -> float:
    for line in Path(f"/proc/{os.getpid()}/status").read_text().splitlines():
        if line.startswith("VmRSS:"):
            return int(line.split()[1]) / 1024
    return 0.0
