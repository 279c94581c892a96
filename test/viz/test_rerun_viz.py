"""The .rrd recording is written and holds the expected entities, timelines and blueprint."""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import pytest

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "ros"))

rr = pytest.importorskip("rerun")
from rerun.chunk import RrdReader  # noqa: E402

from nl2ltl_ros.planning import PlanResult, PlanStatus, load_world  # noqa: E402
from nl2ltl_ros.viz import PlanRecording, write_plan_recording  # noqa: E402


def _plan(T=6):
    states = np.zeros((T + 1, 12))
    states[:, 0] = np.linspace(6, 10, T + 1)
    states[:, 1], states[:, 2] = 4.0, 1.0
    states[:, 5] = 0.3  # yaw
    return PlanResult(PlanStatus.OPTIMAL, "ok", formula="F red_room", times=np.arange(T + 1) * 0.5,
                      states=states, inputs=np.zeros((T, 6)), loop_index=T - 1, solve_time=0.4,
                      verified=True, horizon=T, dt=0.5)


def _summary(path: Path) -> dict[str, str]:
    reader = RrdReader(path)
    assert reader.blueprints(), "no blueprint stored"
    lines = str(reader.store().summary()).splitlines()
    return {ln.split()[0]: ln for ln in lines if ln.startswith("/")}


def test_write_plan_recording_entities(tmp_path):
    world = load_world("drone")
    out = write_plan_recording(tmp_path / "plan.rrd", world, _plan(), "F(red_room)")
    assert out.is_file() and out.stat().st_size > 1000
    ents = _summary(out)
    for name in world.regions:
        assert f"/world/regions/{name}" in ents and "Boxes3D:labels" in ents[f"/world/regions/{name}"]
    assert "LineStrips3D:strips" in ents["/world/plan"]
    assert "rows=7" in ents["/world/drone"] and "Transform3D:quaternion" in ents["/world/drone"]
    assert "'time'" in ents["/world/drone"]
    assert "TextDocument:text" in ents["/command"] and "TextDocument:text" in ents["/status"]


def test_recording_of_several_commands_and_a_failed_plan(tmp_path):
    world = load_world("drone")
    rec = PlanRecording(world, tmp_path / "demo.rrd")
    rec.add_plan("go to the red room", "F red_room", _plan(), confidence=0.9)
    rec.add_plan("go to the kitchen", "F kitchen", PlanResult(PlanStatus.ERROR, "unknown AP kitchen"))
    rec.add_plan("again", "F red_room", _plan(4))
    rec.close()
    ents = _summary(tmp_path / "demo.rrd")
    assert "rows=3" in ents["/log"] and "rows=3" in ents["/command"]
    assert "rows=12" in ents["/world/drone"]  # 7 + 5 poses; the failed plan adds none


def test_rerun_off_does_not_block_an_explicit_file(tmp_path, monkeypatch):
    monkeypatch.setenv("RERUN", "off")
    out = write_plan_recording(tmp_path / "x.rrd", load_world("drone"), _plan(), "F red_room")
    assert "/world/plan" in _summary(out)


def test_needs_a_target(tmp_path):
    with pytest.raises(ValueError):
        PlanRecording(load_world("drone"), None)


def test_one_blueprint_with_the_monitor_panel_for_live_streams():
    from nl2ltl_ros.viz.rerun_viz import blueprint

    def panels(bp):
        view3d, texts = bp.root_container.contents
        return view3d.origin, [(p.name, p.origin) for p in texts.contents], texts.row_shares

    offline = [("Status", "status"), ("Command", "command"), ("Log", "log")]
    assert panels(blueprint()) == ("world", offline, [2, 2, 3])
    assert panels(blueprint(monitor=True)) == ("world", [("Monitor", "monitor"), *offline], [1, 2, 2, 3])
