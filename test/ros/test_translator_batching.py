"""Commands that queue up during a translation are translated together, each with its own answer."""

from __future__ import annotations

import threading

import pytest
from conftest import WAIT_S, wait_until
from fakes import FakeTranslator
from rclpy.parameter import Parameter

pytestmark = pytest.mark.ros

ROOMS = ["red", "blue", "green", "yellow", "purple", "orange"]


class BatchingTranslator(FakeTranslator):
    """The fake table with a ``translate_batch`` that records its batch sizes (and can be made to fail)."""

    def __init__(self, gate: threading.Event, fail_batches: bool = False) -> None:
        super().__init__(gate=None)
        self.first_gate, self.fail_batches, self.batches = gate, fail_batches, []

    def translate(self, text: str):
        if self.first_gate is not None:  # the first command holds until the test has queued the rest
            gate, self.first_gate = self.first_gate, None
            assert gate.wait(120.0)
        return super().translate(text)

    def translate_batch(self, texts):
        self.batches.append(len(texts))
        if self.fail_batches:
            raise RuntimeError("batch exploded")
        return [super(BatchingTranslator, self).translate(t) for t in texts]


def _burst(s, gate, n):
    """The first command holds the model; the next ``n`` queue behind it, then the gate opens."""
    first = s.client.send("go to the red room")
    assert wait_until(lambda: s.translator_node.counts["received"] == 1)
    texts = {s.client.send(f"visit the {ROOMS[k % len(ROOMS)]} room", ident=f"q{k}"): ROOMS[k % len(ROOMS)]
             for k in range(n)}
    assert wait_until(lambda: s.translator_node.pending() == n)
    gate.set()
    return first, texts, s.client.wait_all([first, *texts], timeout=2 * WAIT_S, plan=False)


def _answered_in_kind(texts, got):
    for ident, room in texts.items():
        t = got[ident].translation
        assert t is not None and t["id"] == ident and t["command"] == f"visit the {room} room"
        # the table knows only "visit the blue room": the others are clarify (its answer to unknown text)
        assert t["status"] == ("ok" if room == "blue" else "clarify"), t


def test_queued_commands_are_translated_together_each_with_its_own_answer(session_factory):
    gate = threading.Event()
    tr = BatchingTranslator(gate)
    s = session_factory(translator=tr, nodes=("translator",), translator_overrides=[Parameter("max_batch", value=4)])
    first, texts, got = _burst(s, gate, 10)
    assert got[first].translation["status"] == "ok"
    _answered_in_kind(texts, got)
    assert tr.batches == [4, 4, 2]  # all 10 were queued when the first finished
    assert s.translator_node.counts["batches"] == len(tr.batches)


def test_a_failing_batch_falls_back_to_one_at_a_time(session_factory):
    gate = threading.Event()
    tr = BatchingTranslator(gate, fail_batches=True)
    s = session_factory(translator=tr, nodes=("translator",))
    first, texts, got = _burst(s, gate, 6)
    _answered_in_kind(texts, got)
    assert tr.batches == [6] and s.translator_node.counts["batches"] == 0


def test_max_batch_1_translates_one_at_a_time(session_factory):
    gate = threading.Event()
    tr = BatchingTranslator(gate)
    s = session_factory(translator=tr, nodes=("translator",), translator_overrides=[Parameter("max_batch", value=1)])
    first, texts, got = _burst(s, gate, 5)
    _answered_in_kind(texts, got)
    assert tr.batches == []
