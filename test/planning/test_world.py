import numpy as np
import pytest

from nl2ltl_ros.planning import PlannerConfig, load_world
from nl2ltl_ros.planning.world import Region, World
from nl2ltl_ros.resources import config_dir

DRONE_APS = {"blue_room", "green_room", "red_room", "yellow_room", "purple_room", "orange_room",
             "landmark_1", "landmark_2", "landmark_3", "first_floor", "second_floor", "third_floor"}


def test_drone_world_holds_all_aps_rooms_inside_floors():
    w = load_world("drone")
    assert set(w.atoms) == DRONE_APS
    floors = [w.regions[f] for f in ("first_floor", "second_floor", "third_floor")]
    for name in DRONE_APS - {"first_floor", "second_floor", "third_floor"}:
        c = w.regions[name].center
        assert sum(f.contains(c) for f in floors) == 1, name
        lo, hi = w.regions[name].box
        assert any(f.contains(lo) and f.contains(hi) for f in floors), name
    assert w.in_bounds(w.start) and w.valuation(w.start) == {"first_floor"}


def test_region_contains_and_box():
    r = Region.from_box("r", [0, 0, 0], [1, 2, 3])
    assert r.contains([0.5, 1, 1]) and not r.contains([1.5, 1, 1])
    assert r.contains(np.array([[0.5, 1, 1], [2, 2, 2]])).tolist() == [True, False]
    lo, hi = r.box
    assert lo.tolist() == [0, 0, 0] and hi.tolist() == [1, 2, 3] and r.is_box
    tri = Region("t", [[-1, 0, 0], [0, -1, 0], [1, 1, 0], [0, 0, -1], [0, 0, 1]], [0, 0, 1, 0, 1])
    assert not tri.is_box and np.allclose(tri.box[1], [1, 1, 1], atol=1e-6)


def test_world_from_dict_polytope_and_errors():
    w = World.from_dict({"bounds": {"min": [0, 0, 0], "max": [1, 1, 1]},
                         "regions": {"p": {"A": [[1, 0, 0]], "b": [0.5]}}})
    assert w.valuation([0.2, 0.5, 0.5]) == {"p"}
    with pytest.raises(ValueError):
        World.from_dict({"bounds": {"min": [0, 0, 0], "max": [0, 1, 1]}})
    with pytest.raises(ValueError):
        World.from_dict({"bounds": {"min": [0, 0, 0], "max": [1, 1, 1]}, "regions": {"p": {"b": [1]}}})


def test_planner_yaml_fills_the_config_dataclass():
    cfg = PlannerConfig.from_yaml(config_dir() / "planner.yaml")
    assert cfg.world == "drone" and cfg.horizon == 40 and cfg.solver == "highs" and cfg.start == []
    with pytest.raises(ValueError, match="unknown"):
        PlannerConfig.from_dict({"horizn": 3})
    with pytest.raises(ValueError, match="solver"):
        PlannerConfig(solver="cplex")
