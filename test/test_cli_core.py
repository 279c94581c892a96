"""The `nl2ltl-ros` CLI's core subcommands, run as a user would (subprocess)."""

from __future__ import annotations

import json
import subprocess
import sys

import pytest


def cli(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "nl2ltl_ros.cli", *args],
                          capture_output=True, text=True, timeout=240)


def test_ltl_cleanup_prefix_to_canonical():
    r = cli("ltl", "--domain", "cleanup", "--to", "canonical", "F & B F C")
    assert r.returncode == 0, r.stderr
    assert r.stdout.strip() == "finally ( and ( go to the blue room , finally ( go to the green room ) ) )"


def test_ltl_all_syntaxes_json():
    r = cli("ltl", "--domain", "drone", "--json", "finally ( and ( the blue room , finally ( the green room ) ) )")
    assert r.returncode == 0, r.stderr
    out = json.loads(r.stdout)
    assert out["infix"] == "F ( blue_room & F ( green_room ) )"
    assert out["canonical"] == "finally ( and ( the blue room , finally ( the green room ) ) )"
    assert out["spot"] == "F(blue_room & F(green_room))"


@pytest.mark.parametrize("args", [
    ("ltl", "--domain", "drone", "F ( blue_room & "),
    ("ltl", "--domain", "drone", "F ( pink_room )"),
    ("ltl", "--domain", "nowhere", "F a"),
    ("ltl", "--from", "prefix", "F"),
])
def test_ltl_bad_input_exits_2_with_a_clear_message(args):
    r = cli(*args)
    assert r.returncode == 2
    assert r.stderr.startswith("error:")
    assert "Traceback" not in r.stderr


def test_ltl_syntax_error_points_at_position():
    r = cli("ltl", "--from", "infix", "a & & b")
    assert r.returncode == 2
    assert "position 4" in r.stderr
    assert r.stderr.rstrip().endswith("^")


def test_domains_lists_all_three():
    r = cli("domains", "--json")
    assert r.returncode == 0, r.stderr
    info = {d["name"]: d for d in json.loads(r.stdout)}
    assert {"drone", "cleanup", "pick"} <= set(info)
    assert info["drone"]["formulas"] == 540
    assert len(info["drone"]["atomic_propositions"]) == 12
    assert [s["template"] for s in info["pick"]["structures"]] == ["G((scan U !a) & F a)"]


def test_a_reader_that_leaves_early_is_no_traceback():
    """``nl2ltl-ros domains | head -1``: a closed pipe ends the command quietly.  The pipe's read
    end is closed before the command starts, so its first write fails (no race)."""
    import os
    import subprocess
    import sys

    read, write = os.pipe()
    os.close(read)
    try:
        out = subprocess.run([sys.executable, "-m", "nl2ltl_ros.cli", "domains"], stdout=write,
                             stderr=subprocess.PIPE, text=True)
    finally:
        os.close(write)
    assert out.returncode == 0, out.stderr
    assert "Traceback" not in out.stderr and "BrokenPipe" not in out.stderr
