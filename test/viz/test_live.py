"""Live streams: the setting's forms, one shared stream per setting, entities on the ros_time timeline."""

from __future__ import annotations

import numpy as np
import pytest

rr = pytest.importorskip("rerun")
from rerun.chunk import RrdReader  # noqa: E402

from nl2ltl_ros.planning import load_world  # noqa: E402
from nl2ltl_ros.viz import open_live, parse_setting  # noqa: E402
from nl2ltl_ros.viz.live import _shared  # noqa: E402


@pytest.mark.parametrize("text, kind, arg", [
    ("off", "off", ""), ("", "off", ""), ("spawn", "spawn", ""), ("connect", "connect", ""),
    ("connect:rerun+http://127.0.0.1:9877/proxy", "connect", "rerun+http://127.0.0.1:9877/proxy"),
    ("save:/tmp/x.rrd", "save", "/tmp/x.rrd"), ("SAVE:a.rrd", "save", "a.rrd"),
])
def test_settings_are_parsed(text, kind, arg):
    t = parse_setting(text)
    assert (t.kind, t.arg) == (kind, arg)


@pytest.mark.parametrize("text", ["on", "save", "save:", "spawn:now", "file:x.rrd"])
def test_bad_settings_are_refused(text):
    with pytest.raises(ValueError, match="off, spawn, connect:URL or save:FILE"):
        parse_setting(text)


def test_off_opens_nothing():
    assert open_live("off") is None


def _entities(path) -> dict[str, str]:
    out: dict[str, str] = {}
    for ln in str(RrdReader(path).store().summary()).splitlines():
        if ln.startswith("/"):
            out[ln.split()[0]] = out.get(ln.split()[0], "") + ln
    return out


def test_nodes_of_one_process_share_one_file(tmp_path, monkeypatch):
    monkeypatch.setenv("RERUN", "off")  # an explicit setting wins over the tests' RERUN=off
    world = load_world("drone")
    setting = f"save:{tmp_path / 'live.rrd'}"
    planner, sim = open_live(setting, world=world), open_live(setting)
    assert planner.rec is sim.rec and _shared[setting][1] == 2
    states = np.zeros((5, 12))
    states[:, 0] = np.linspace(6, 10, 5)
    status = {"id": "c1", "status": "optimal", "reason": "ok", "ltl": "F(red_room)", "command": "go to the red room",
              "solve_time": 0.1, "horizon": 4, "dt": 0.5, "path_stamp": 1000.0, "start": [6.0] + [0.0] * 11,
              "start_source": "odom"}
    planner.log_plan(status, states, 1000.0)
    planner.log_status(status)
    for k, s in enumerate(states):
        sim.log_pose(1000.0 + 0.5 * k, s)
    sim.log_monitor({"id": "c1", "formula": "F(red_room)", "verdict": "satisfied", "time": 1002.0, "final": True,
                     "reason": "reached", "samples": 5})
    planner.close()
    assert setting in _shared  # still used by the sim
    sim.close()
    assert setting not in _shared
    ents = _entities(tmp_path / "live.rrd")
    assert "ViewCoordinates" in ents["/world"] and "/world/regions/red_room" in ents
    assert "'ros_time'" in ents["/world/drone"] and "Transform3D:translation" in ents["/world/drone"]
    assert "LineStrips3D" in ents["/world/plan"] and "TextDocument" in ents["/monitor"]
    assert "TextLog" in ents["/log"] and "TextDocument" in ents["/status"]

