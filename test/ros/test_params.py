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
from nl2ltl_ros.config_meta import field_meta, fields_meta, load_params_file, meta, value_problem
from nl2ltl_ros.ros.params import ConfigError, declare_config
from nl2ltl_ros.ros.planner_node import PlannerNode, PlannerNodeConfig
from nl2ltl_ros.ros.translator_node import TranslatorNodeConfig


@pytest.fixture
def ctx():
    c = rclpy.Context()
    rclpy.init(context=c)
    yield c
    rclpy.shutdown(context=c)


def _yaml(name):
    return load_params_file(config_dir() / f"{name}.yaml", f"{name}_node")


def test_translator_yaml_matches_the_dataclasses():
    from nl2ltl_ros.translation import TranslatorConfig

    fields = {f.name: f for f in dataclasses.fields(TranslatorNodeConfig) + dataclasses.fields(TranslatorConfig)}
    values = _yaml("translator")
    assert set(values) <= set(fields), "config/translator.yaml holds only real fields"
    for k, v in values.items():  # the shipped values may differ from the defaults, but must be valid
        assert value_problem(k, v, field_meta(fields[k])) is None, k


@pytest.mark.parametrize("cls", [PlannerConfig, PlannerNodeConfig, TranslatorNodeConfig, "TranslatorConfig"])
def test_every_field_carries_its_help_in_metadata(cls):
    if cls == "TranslatorConfig":
        from nl2ltl_ros.translation import TranslatorConfig as cls
    for name, meta in fields_meta(cls).items():
        assert meta.help and "undocumented" not in meta.help, name


def test_descriptors_come_from_the_metadata(ctx):
    node = PlannerNode(context=ctx, cli_args=params_args(str(config_dir() / "planner.yaml")))
    try:
        metas = fields_meta(PlannerConfig)
        for d in node.describe_parameters([f.name for f in dataclasses.fields(PlannerConfig)]):
            meta = metas[d.name]
            assert d.description == meta.help and d.read_only == meta.read_only, d.name
            rng = list(d.integer_range) or list(d.floating_point_range)
            if meta.min is not None:
                assert (rng[0].from_value, rng[0].to_value) == (meta.min, meta.max), d.name
            if meta.choices:
                assert all(c in d.additional_constraints for c in meta.choices)
    finally:
        node.destroy_node()


def test_planner_yaml_fills_planner_config(ctx, tmp_path):
    data = yaml.safe_load((config_dir() / "planner.yaml").read_text())
    data["/**"]["ros__parameters"].update(horizon=17, dt=0.25, time_limit=3.5, start=[6.0, 4.0, 1.5])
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


@pytest.mark.parametrize("name, value, words", [
    ("horizon", 500, "horizon=500 is out of range [1, 400]"),
    ("horizon", 0, "horizon=0 is out of range [1, 400]"),
    ("dt", float("nan"), "dt=nan must be finite, in [0.01, 10]"),
    ("start", [float("nan")] * 3, "start=[nan, nan, nan] must be finite"),
    ("solver", "simplex", "solver='simplex' must be one of highs, cbc, gurobi"),
    ("horizon", "forty", "horizon='forty' must be an integer (e.g. 40)"),
    ("max_formula_nodes", 0, "max_formula_nodes=0 is out of range [1, 5000]"),
])
def test_bad_parameters_are_one_line_config_errors(ctx, name, value, words):
    with pytest.raises(ConfigError) as e:
        PlannerNode(context=ctx, parameter_overrides=[Parameter(name, value=value)])
    assert str(e.value) == words


def test_run_time_out_of_range_is_refused_with_the_range(ctx):
    node = PlannerNode(context=ctx)
    try:
        for name, value, words in [("start", [float("nan")] * 3, "start=[nan, nan, nan] must be finite"),
                                   ("horizon", 500, "Max: 400"), ("mip_gap", -1.0, "Min: 0")]:
            res = node.set_parameters([Parameter(name, value=value)])[0]
            assert not res.successful and name in res.reason and words in res.reason, (name, res.reason)
        assert node.planner.config.start == [] and node.planner.config.horizon == 40
    finally:
        node.destroy_node()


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
            declare_config(node, C)

        @dataclasses.dataclass
        class D:
            threads: int | None = dataclasses.field(default=None, metadata=meta("t", 0, 8, none_as=0))

        assert declare_config(node, D) == D(None)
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


def test_start_parameter_outside_the_map_or_the_limits_is_refused(ctx):
    """The configured start goes through the start validator: at start-up (exit 2) and at run time
    (refused, so later config-start plans do not all fail)."""
    with pytest.raises(ConfigError, match=r"start parameter position .* outside the map bounds .*x = 50 is above"):
        PlannerNode(context=ctx, parameter_overrides=[Parameter("start", value=[50.0, 4.0, 1.0])])
    node = PlannerNode(context=ctx)
    try:
        res = node.set_parameters([Parameter("start", value=[6.0, 4.0, -3.0])])[0]
        assert not res.successful and "z = -3 is below the map's min z 0" in res.reason, res.reason
        over = [6.0, 4.0, 1.0] + [0.0] * 8 + [9.0]
        res = node.set_parameters([Parameter("start", value=over)])[0]
        assert not res.successful and "outside the limits: yaw rate 9 rad/s exceeds max_attitude_rate 2" in res.reason
        res = node.set_parameters([Parameter("max_attitude_rate", value=1.0), Parameter("start", value=[6.0, 4.0, 1.0])])[0]
        assert res.successful and node.planner.config.start == [6.0, 4.0, 1.0]
    finally:
        node.destroy_node()
