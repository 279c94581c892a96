"""The flags of ``plan``, ``translate`` and ``evaluate`` are generated from the config fields' metadata."""

from __future__ import annotations

import dataclasses
import subprocess
import sys

import pytest

from nl2ltl_ros.cli import build_parser, main
from nl2ltl_ros.config_meta import field_meta, range_text
from nl2ltl_ros.planning.config import PlannerConfig
from nl2ltl_ros.translation.config import TranslatorConfig


def _subparser(name):
    parser = build_parser()
    sub = next(a for a in parser._actions if a.dest == "command")
    return sub.choices[name]


@pytest.mark.parametrize("command,cls", [("plan", PlannerConfig), ("translate", TranslatorConfig),
                                         ("evaluate", TranslatorConfig)])
def test_every_documented_field_has_a_flag_with_the_metadatas_help_and_range(command, cls):
    actions = {a.dest: a for a in _subparser(command)._actions}
    documented = [f for f in dataclasses.fields(cls) if "nl2ltl" in f.metadata]
    assert len(documented) >= 10
    for f in documented:
        m = field_meta(f)
        action = actions.get(f.name)
        assert action is not None, f"{command}: no flag for {f.name}"
        assert "--" + f.name.replace("_", "-") in action.option_strings
        assert m.help in action.help
        if m.choices:
            assert list(action.choices) == list(m.choices)
        if m.choices or m.min is not None or m.max is not None:
            assert range_text(m) in action.help, (f.name, action.help)


def test_readme_flag_names_keep_working():
    plan = _subparser("plan").parse_args(["--formula", "F ( a )", "--horizon", "30", "--dt", "0.25",
                                          "--start", "6,4,1", "--solver", "cbc", "--coarse-factor", "0",
                                          "--threads", "2", "--no-polish", "--time-limit", "5"])
    assert (plan.horizon, plan.dt, plan.start, plan.solver, plan.coarse_factor, plan.threads, plan.polish,
            plan.time_limit) == (30, 0.25, [6.0, 4.0, 1.0], "cbc", 0, 2, False, 5.0)
    tr = _subparser("translate").parse_args(["--model", "m", "--decoding", "grammar", "--top-k", "3",
                                             "--threads", "1", "--threshold", "0.3", "--batch-size", "8", "go"])
    assert (tr.decoding, tr.top_k, tr.num_threads, tr.confidence_threshold, tr.batch_size, tr.text) == (
        "grammar", 3, 1, 0.3, 8, "go")
    with pytest.raises(SystemExit):
        _subparser("plan").parse_args(["--formula", "F ( a )", "--solver", "simplex"])


def test_translator_config_from_flags():
    from nl2ltl_ros.cli.cmd_translate import translator_config

    def cfg(*flags):
        return translator_config(_subparser("translate").parse_args(["--model", "m", *flags, "go"]))

    assert cfg() == TranslatorConfig()
    assert (cfg("--top-k", "3").beam_size, cfg("--top-k", "3", "--beam-size", "8").beam_size) == (3, 8)
    assert cfg("--threads", "0").num_threads is None  # 0 = torch's default, as in the ROS parameter
    assert cfg("--no-calibrated", "--target-error-rate", "0.05").calibrated is False


@pytest.mark.parametrize("argv,message", [
    (["plan", "--formula", "F ( blue_room )", "--horizon", "500"], "horizon=500 is out of range [1, 400]"),
    (["plan", "--formula", "F ( blue_room )", "--dt", "0"], "dt=0.0 is out of range [0.01, 10]"),
    (["plan", "--formula", "F ( blue_room )", "--start", "6,nan,1"], "start=[6.0, nan, 1.0] must be finite"),
    (["translate", "--model", "no-such-model", "--top-k", "100", "go"], "top_k=100 is out of range [1, 50]"),
    (["evaluate", "--model", "no-such-model", "--data", "x.jsonl", "--threads", "-1"],
     "num_threads=-1 is out of range [0, 64]"),
])
def test_out_of_range_flags_exit_2_with_one_line_naming_the_range(argv, message, capsys):
    assert main(argv) == 2
    err = capsys.readouterr().err.strip()
    assert err == f"error: {message}"


def test_building_the_parser_imports_no_heavy_module():
    code = ("import sys\n"
            "for m in ('casadi', 'torch', 'transformers', 'rclpy'): sys.modules[m] = None  # importing fails\n"
            "import nl2ltl_ros.planning.config, nl2ltl_ros.translation.config\n"
            "from nl2ltl_ros.cli import build_parser\n"
            "build_parser().parse_args(['plan', '--formula', 'F ( a )', '--horizon', '10'])\n"
            "print('ok')\n")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=180)
    assert out.returncode == 0 and out.stdout.strip() == "ok", out.stderr[-2000:]


def test_train_has_a_flag_for_every_documented_train_setting_and_passes_it_on(monkeypatch, tmp_path):
    """TrainConfig fields with metadata get generated flags (help and range from the field), and a
    flag reaches the config that `train` runs with."""
    from nl2ltl_ros import translation
    from nl2ltl_ros.cli import cmd_train
    from nl2ltl_ros.translation.config import TrainConfig

    actions = {a.dest: a for a in _subparser("train")._actions}
    documented = [f for f in dataclasses.fields(TrainConfig) if f.metadata]
    assert {"loss_tiebreak", "label_smoothing", "init_from"} <= {f.name for f in documented}
    for f in documented:
        assert f.name in actions and field_meta(f).help.replace("%", "%%") in actions[f.name].help, f.name

    seen = {}

    class Stop(Exception):
        pass

    def fake_train(cfg):
        seen["cfg"] = cfg
        raise Stop

    monkeypatch.setattr(translation, "train", fake_train)
    args = _subparser("train").parse_args(["--domain", "drone", "--train", str(tmp_path / "t.jsonl"), "--out",
                                           str(tmp_path / "m"), "--loss-tiebreak", "--label-smoothing", "0.1"])
    with pytest.raises(Stop):
        cmd_train.run(args)
    assert (seen["cfg"].loss_tiebreak, seen["cfg"].label_smoothing, seen["cfg"].token_dropout) == (True, 0.1, 0.0)
    assert main(["train", "--domain", "drone", "--train", "x.jsonl", "--out", str(tmp_path / "m"),
                 "--token-dropout", "0.9"]) == 2
