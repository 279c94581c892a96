"""Pure parts of the ROS layer: the replay memory's window and the params-file forms."""

from __future__ import annotations

import pytest

from nl2ltl_ros.config_meta import load_params_file, params_section
from nl2ltl_ros.planning import PlannerConfig
from nl2ltl_ros.ros.replay import CONFLICT, NEW, PENDING, REPLAY, ReplayMemory


class Clock:
    t = 0.0

    def __call__(self) -> float:
        return self.t


def test_replay_memory_answers_once_then_replays_within_its_window():
    clock = Clock()
    mem = ReplayMemory(window_s=600.0, max_entries=3, clock=clock)
    assert mem.claim("a", "go") == (NEW, None)
    assert mem.claim("a", "go") == (PENDING, None)
    assert mem.claim("a", "stop") == (CONFLICT, None)
    mem.finish("a", "go", {"answer": 1})
    assert mem.claim("a", "go") == (REPLAY, {"answer": 1})
    assert mem.claim("a", "stop") == (CONFLICT, None)
    clock.t = 601.0  # past the window: the id is free again
    assert mem.claim("a", "stop") == (NEW, None)


def test_replay_memory_forgets_failures_and_keeps_the_last_entries():
    mem = ReplayMemory(max_entries=3, clock=Clock())
    mem.claim("x", "t")
    mem.finish("x", "t", None)  # an error answer: a retry redoes the work
    assert mem.claim("x", "t") == (NEW, None)
    for k in range(5):
        mem.claim(f"k{k}", "t")
        mem.finish(f"k{k}", "t", k)
    assert mem.claim("k0", "t") == (NEW, None) and mem.claim("k4", "t") == (REPLAY, 4)


@pytest.mark.parametrize("data, want", [
    ({"planner_node": {"ros__parameters": {"horizon": 12}}}, {"horizon": 12}),
    ({"/**": {"ros__parameters": {"horizon": 12}}}, {"horizon": 12}),
    ({"/robot1/planner_node": {"ros__parameters": {"horizon": 12}}}, {"horizon": 12}),
    ({"/**": {"ros__parameters": {"horizon": 12, "dt": 0.2}}, "planner_node": {"ros__parameters": {"horizon": 9}}},
     {"horizon": 9, "dt": 0.2}),  # the node's own section wins over the wildcard, as in rcl
    ({"translator_node": {"ros__parameters": {"beam_size": 3}}}, {}),  # another node's section
    ({"horizon": 12}, {"horizon": 12}),  # a flat mapping
    (None, {}),
])
def test_params_section_reads_every_form(data, want):
    assert params_section(data, "planner_node") == want


def test_params_files_that_are_not_mappings_are_one_line_errors(tmp_path):
    f = tmp_path / "p.yaml"
    f.write_text("- horizon\n- 12\n")
    with pytest.raises(ValueError, match="must hold a mapping, not a list"):
        load_params_file(f, "planner_node")
    f.write_text("/**:\n  ros__parameters: [1]\n")
    with pytest.raises(ValueError, match="ros__parameters must be a mapping"):
        load_params_file(f, "planner_node")


def test_plan_config_accepts_both_forms(tmp_path):
    a, b = tmp_path / "a.yaml", tmp_path / "b.yaml"
    a.write_text("/**:\n  ros__parameters:\n    horizon: 17\n")
    b.write_text("planner_node:\n  ros__parameters:\n    horizon: 17\n")
    assert PlannerConfig.from_yaml(a) == PlannerConfig.from_yaml(b) == PlannerConfig(horizon=17)


def test_argparse_flags_come_from_the_same_metadata():
    import argparse

    from nl2ltl_ros.config_meta import add_arguments, problems

    p = argparse.ArgumentParser()
    add_arguments(p, PlannerConfig, ["horizon", "solver", "polish", "start"])
    args = p.parse_args(["--horizon", "500", "--solver", "cbc", "--no-polish"])
    assert (args.horizon, args.solver, args.polish, args.start) == (500, "cbc", False, None)
    assert "[1, 400]" in p.format_help() and "T, the number of time steps" in p.format_help()
    with pytest.raises(SystemExit):
        p.parse_args(["--solver", "simplex"])
    cfg = PlannerConfig().replace(horizon=20)
    assert problems(cfg) == [] and problems(dataclasses_replace_unchecked(cfg, horizon=500)) == [
        "horizon=500 is out of range [1, 400]"]


def dataclasses_replace_unchecked(cfg, **changes):
    """A copy with ``changes`` that skips __post_init__'s checks (to test the checker itself)."""
    import copy

    out = copy.copy(cfg)
    for k, v in changes.items():
        object.__setattr__(out, k, v)
    return out
