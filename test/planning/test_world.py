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


# --- hostile world files (issue 25): one line, exit 2, never a traceback --------------------------

GOOD = "name: w\nbounds: {min: [0, 0, 0], max: [4, 4, 3]}\n"


@pytest.mark.parametrize("body, words", [
    (GOOD + "regions:\n  - {box: {min: [0, 0, 0], max: [1, 1, 1]}}\n", "regions must be a mapping from AP name"),
    ("bounds: {min: [0, 0, 0], max: [.inf, 4, 3]}\n", "finite numbers"),
    ("bounds: {min: [0, 0, 0], max: [1e999, 4, 3]}\n", "finite numbers"),
    (GOOD + "regions:\n  true: {box: {min: [0, 0, 0], max: [1, 1, 1]}}\n", "region True: "),  # YAML reads a bool
    (GOOD + "regions:\n  'true': {box: {min: [0, 0, 0], max: [1, 1, 1]}}\n", "'true' is an LTL constant"),
    (GOOD + "regions:\n  'false': {box: {min: [0, 0, 0], max: [1, 1, 1]}}\n", "'false' is an LTL constant"),
    (GOOD + "regions:\n  U: {box: {min: [0, 0, 0], max: [1, 1, 1]}}\n", "'U' is an LTL constant or operator"),
    (GOOD + "regions:\n  until: {box: {min: [0, 0, 0], max: [1, 1, 1]}}\n", "'until' is an LTL"),
    (GOOD + "regions:\n  F: {box: {min: [0, 0, 0], max: [1, 1, 1]}}\n", "'F' is an LTL"),
    (GOOD + "regions:\n  '1': {box: {min: [0, 0, 0], max: [1, 1, 1]}}\n", "identifier"),
    (GOOD + "regions:\n  my room: {box: {min: [0, 0, 0], max: [1, 1, 1]}}\n", "identifier"),
    (GOOD + "regions:\n  r: {box: {min: [0, 0, 0], max: [.inf, 1, 1]}}\n", "region r: "),
    (GOOD + "regions:\n  r: {A: [[1, 0, 0]], b: [.nan]}\n", "region r: "),
    (GOOD + "regions:\n  r: [1, 2]\n", "region r: give box"),
    (GOOD + "obstacles: {pillar: 1}\n", "obstacles must be a list"),
    (GOOD + "start: [9, 9, 9]\n", "start [9.0, 9.0, 9.0] is outside the bounds"),
    ("- just\n- a list\n", "must hold a mapping"),
    ("bounds: {min: [0, 0, 0], max: [4, 4, 3]\n", "malformed YAML at line"),
    ("a: &a [x, x, x, x, x, x, x, x, x]\n" + "".join(
        f"{chr(98 + i)}: &{chr(98 + i)} [{', '.join(['*' + chr(97 + i)] * 9)}]\n" for i in range(9)) + GOOD,
     "aliases are expanded"),
    ("a: &a [1]\n" + GOOD + "regions: {r: {A: &r [*r], b: [1]}}\n", "recursive alias"),
    ("x: " + "[" * 40 + "]" * 40 + "\n" + GOOD, "nested deeper"),
])
def test_a_bad_world_file_is_one_line(tmp_path, body, words):
    p = tmp_path / "w.yaml"
    p.write_text(body)
    with pytest.raises(ValueError) as e:
        load_world(p)
    assert words in str(e.value) and "\n" not in str(e.value), str(e.value)
    assert str(e.value).startswith("world w: ")


def test_a_huge_world_file_is_refused_unread(tmp_path):
    from nl2ltl_ros.planning.world import MAX_WORLD_BYTES

    p = tmp_path / "big.yaml"
    p.write_text(GOOD + "description: '" + "x" * MAX_WORLD_BYTES + "'\n")
    with pytest.raises(ValueError, match="is over 1024 KiB: not a world file"):
        load_world(p)


def test_ap_names():
    from nl2ltl_ros.planning.world import ap_name_problem

    assert ap_name_problem("blue_room") == "" and ap_name_problem("Room_2") == ""
    for bad in ("true", "False", "0", "X", "G", "U", "R", "W", "M", "xor", "finally", "not", "i", "__end__"):
        assert ap_name_problem(bad), bad


def test_the_cli_answers_a_bad_world_with_exit_2(tmp_path):
    import subprocess
    import sys

    p = tmp_path / "w.yaml"
    p.write_text(GOOD + "regions:\n  - {box: {min: [0, 0, 0], max: [1, 1, 1]}}\n")
    out = subprocess.run([sys.executable, "-m", "nl2ltl_ros.cli", "plan", "--formula", "F a", "--world", str(p)],
                         capture_output=True, text=True, timeout=300)
    assert out.returncode == 2, out.stderr
    assert out.stderr.strip().count("\n") == 0 and "regions must be a mapping" in out.stderr
    assert "Traceback" not in out.stderr
