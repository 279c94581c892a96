"""``translate --input`` streams (issue 25: 10^6 rows held 3.8 GB and wrote nothing for 120 s): each chunk
of rows is written before the next is read.  (Here, beside the other hostile-input tests: no model
is loaded, a stand-in translator records what was written when it is called.)"""

from __future__ import annotations

import json

from nl2ltl_ros.cli import cmd_translate, main


class _Result:
    def __init__(self, text: str) -> None:
        self.text, self.formula = text, (None if not text else "F a")

    def to_dict(self) -> dict:
        return {"natural": self.text, "status": "ok" if self.formula else "error"}


def test_results_are_written_chunk_by_chunk(tmp_path, monkeypatch):
    from nl2ltl_ros import translation

    src, dst = tmp_path / "in.jsonl", tmp_path / "out.jsonl"
    n = 3 * cmd_translate.STREAM_ROWS + 5
    src.write_text("".join(json.dumps({"natural": f"go {k}" if k % 7 else ""}) + "\n" for k in range(n)))
    seen = []  # (rows in this call, lines already in the output when it came)

    class Fake:
        @staticmethod
        def load(*_a, **_k):
            return Fake()

        def translate_batch(self, texts):
            seen.append((len(texts), len(dst.read_text().splitlines()) if dst.exists() else 0))
            return [_Result(t) for t in texts]

    monkeypatch.setattr(translation, "Translator", Fake)
    model = tmp_path / "model"
    model.mkdir()
    assert main(["translate", "--model", str(model), "--input", str(src), "--output", str(dst)]) == 0
    size = cmd_translate.STREAM_ROWS
    assert seen == [(size, 0), (size, size), (size, 2 * size), (5, 3 * size)]
    rows = [json.loads(line) for line in dst.read_text().splitlines()]
    assert [r["natural"] for r in rows] == [f"go {k}" if k % 7 else "" for k in range(n)]


def test_a_bad_row_further_down_keeps_what_was_written(tmp_path, monkeypatch, capsys):
    from nl2ltl_ros import translation

    class Fake:
        @staticmethod
        def load(*_a, **_k):
            return Fake()

        def translate_batch(self, texts):
            return [_Result(t) for t in texts]

    monkeypatch.setattr(translation, "Translator", Fake)
    src, dst = tmp_path / "in.jsonl", tmp_path / "out.jsonl"
    good = cmd_translate.STREAM_ROWS
    src.write_text('{"natural": "go"}\n' * good + "not json\n")
    assert main(["translate", "--model", str(tmp_path), "--input", str(src), "--output", str(dst)]) == 2
    err = capsys.readouterr().err
    assert f"in.jsonl:{good + 1}: not JSON" in err and f"{good} results written" in err
    assert len(dst.read_text().splitlines()) == good
