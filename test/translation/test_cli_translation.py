"""The train / translate / evaluate subcommands."""

from __future__ import annotations

import json

from nl2ltl_ros.cli import main

from .conftest import read_rows


def test_translate_single_and_batch(tiny_embedded, tmp_path, capsys):
    model = str(tiny_embedded[0])
    assert main(["translate", "--model", model, "--top-k", "2", "go to the red room"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["status"] in ("ok", "clarify") and out["ltl"] and len(out["candidates"]) == 2
    src, dst = tmp_path / "in.jsonl", tmp_path / "out.jsonl"
    src.write_text('{"natural": "visit the blue room"}\n{"natural": ""}\n')
    assert main(["translate", "--model", model, "--input", str(src), "--output", str(dst)]) == 0
    rows = read_rows(dst)
    assert [r["natural"] for r in rows] == ["visit the blue room", ""]
    assert set(rows[0]) >= {"natural", "canonical", "raw", "ltl", "confidence", "status", "candidates"}
    assert rows[1]["status"] == "error"


def test_evaluate_and_bad_input_exit_codes(tiny_embedded, drone_corpus, tmp_path, capsys):
    model = str(tiny_embedded[0])
    js = tmp_path / "m.json"
    assert main(["evaluate", "--model", model, "--data", str(drone_corpus), "--limit", "4", "--json", str(js)]) == 0
    assert json.loads(js.read_text())["n"] == 4 and "| exact |" in capsys.readouterr().out
    assert main(["translate", "--model", str(tmp_path / "none"), "hello"]) == 1
    assert main(["translate", "--model", model]) == 2
    assert main(["train", "--domain", "atlantis", "--train", str(drone_corpus), "--out", str(tmp_path / "x")]) == 2
    assert main(["train", "--domain", "drone", "--train", str(tmp_path / "missing.jsonl"), "--out", str(tmp_path / "x")]) == 2
