"""Parameters: declared with descriptions and ranges, filled from config/*.yaml into the dataclasses."""

from __future__ import annotations

import dataclasses

import pytest
import rclpy
import yaml
from fakes import FakePlanner, FakeTranslator
from rclpy.parameter import Parameter

from nl2ltl_ros.planning import PlannerConfig
from nl2ltl_ros.resources import config_dir
from nl2ltl_ros.ros.bringup import params_args
from nl2ltl_ros.ros.params import ConfigError, ParamSpec, declare_config
from nl2ltl_ros.ros.planner_node import PLANNER_SPECS, PlannerNode, PlannerNodeConfig
from nl2ltl_ros.ros.translator_node import NODE_SPECS, TRANSLATOR_SPECS, TranslatorNodeConfig


@pytest.fixture
def ctx():
    c = rclpy.Context()
    rclpy.init(context=c)
    yield c
    rclpy.shutdown(context=c)


def _yaml(name):
    data = yaml.safe_load((config_dir() / f"{name}.yaml").read_text())
    return data[f"{name}_node"]["ros__parameters"]


def test_translator_yaml_matches_the_dataclasses():
    from nl2ltl_ros.translation import TranslatorConfig

    fields = {f.name: f for f in dataclasses.fields(TranslatorNodeConfig) + dataclasses.fields(TranslatorConfig)}
    values = _yaml("translator")
    assert set(values) == set(fields), "config/translator.yaml must list every field"
    node_cfg, model_cfg = TranslatorNodeConfig(), TranslatorConfig()
    for k, v in values.items():
        default = getattr(node_cfg if hasattr(node_cfg, k) else model_cfg, k)
        assert v == default or (default is None and v == TRANSLATOR_SPECS[k].none_as), k
    assert set(NODE_SPECS) | set(TRANSLATOR_SPECS) == set(fields)


def test_every_planner_field_has_a_spec():
    assert set(PLANNER_SPECS) == {f.name for f in dataclasses.fields(PlannerConfig)}
    assert all(s.description for s in PLANNER_SPECS.values())


def test_planner_yaml_fills_planner_config(ctx, tmp_path):
    data = yaml.safe_load((config_dir() / "planner.yaml").read_text())
    data["planner_node"]["ros__parameters"].update(horizon=17, dt=0.25, time_limit=3.5, start=[6.0, 4.0, 1.5])
    f = tmp_path / "planner.yaml"
    f.write_text(yaml.safe_dump(data))
    node = PlannerNode(context=ctx, cli_args=params_args(str(f)))
    try:
        cfg = node.planner.config
        assert (cfg.horizon, cfg.dt, cfg.time_limit, list(cfg.start)) == (17, 0.25, 3.5, [6.0, 4.0, 1.5])
        d = node.describe_parameters(["horizon"])[0]
        assert "steps" in d.description and d.integer_range[0].to_value == 400
        assert node.get_parameter("solver").value == "highs"
    finally:
        node.destroy_node()


def test_shipped_planner_yaml_gives_the_defaults(ctx):
    node = PlannerNode(context=ctx, cli_args=params_args(str(config_dir() / "planner.yaml")))
    try:
        assert node.planner.config == PlannerConfig.from_yaml(config_dir() / "planner.yaml")
    finally:
        node.destroy_node()


def test_out_of_range_and_bad_choice_are_refused(ctx):
    with pytest.raises(Exception, match="horizon"):
        PlannerNode(context=ctx, parameter_overrides=[Parameter("horizon", value=0)])
    with pytest.raises(ConfigError, match="solver"):
        PlannerNode(context=ctx, parameter_overrides=[Parameter("solver", value="simplex")])


def test_translator_node_settings_from_overrides(ctx):
    from nl2ltl_ros.ros.translator_node import TranslatorNode

    node = TranslatorNode(FakeTranslator(), context=ctx,
                          parameter_overrides=[Parameter("max_command_chars", value=50),
                                               Parameter("queue_size", value=7)])
    try:
        assert node.settings == TranslatorNodeConfig(max_command_chars=50, queue_size=7)
        assert node.describe_parameters(["queue_size"])[0].description
    finally:
        node.destroy_node()


def test_none_defaults_need_a_stand_in(ctx):
    @dataclasses.dataclass
    class C:
        threads: int | None = None

    node = rclpy.create_node("p", context=ctx)
    try:
        with pytest.raises(ConfigError, match="none_as"):
            declare_config(node, C, {})
        assert declare_config(node, C, {"threads": ParamSpec("t", 0, 8, none_as=0)}) == C(None)
    finally:
        node.destroy_node()


def test_run_time_change_applies_when_valid(ctx):
    node = PlannerNode(FakePlanner(), context=ctx)
    try:
        assert node.settings == PlannerNodeConfig()
        res = node.set_parameters([Parameter("queue_size", value=5)])
        assert res[0].successful and node.settings.queue_size == 5
    finally:
        node.destroy_node()


def test_domain_must_match_the_model(ctx):
    from nl2ltl_ros.ros.translator_node import TranslatorNode

    with pytest.raises(ConfigError, match="trained for 'drone'"):
        TranslatorNode(FakeTranslator(), context=ctx, parameter_overrides=[Parameter("domain", value="cleanup")])
