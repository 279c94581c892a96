"""Forced runs: a decoder call that feeds several tokens computes what one-token steps compute, and the
lean beam search that feeds the constraint's forced runs that way gives the same beams with fewer calls."""

from __future__ import annotations

import pytest

from nl2ltl_ros.translation.constraints import make_constraint
from nl2ltl_ros.translation.decoding import beam_lean
from nl2ltl_ros.translation.lean_bert import LeanBert2Bert

from .test_lean_bert import COMMANDS


def test_feeding_tokens_at_once_equals_feeding_them_one_by_one(random_bert2bert):
    import torch

    model, tok, codec, _ = random_bert2bert
    lean = LeanBert2Bert(model)
    ids = tok(COMMANDS[0], return_tensors="pt")["input_ids"][0]
    tokens = torch.tensor([[codec.start_id, 5, 7, 9], [codec.start_id, 6, 6, 8], [codec.start_id, 9, 5, 5]])
    one_by_one, at_once = lean.start(ids), lean.start(ids)
    lean.step(at_once, tokens[:, 0])  # a cache to extend, as mid-search
    lean.step(one_by_one, tokens[:, 0])
    want = torch.stack([lean.step(one_by_one, tokens[:, i]) for i in range(1, 4)], 1)  # (3, 3, V)
    got = lean.step(at_once, tokens[:, 1:])
    assert got.shape == want.shape
    assert torch.allclose(got, want, atol=1e-4)
    assert at_once.length == one_by_one.length == 4
    # the caches agree too: the next one-token step gives the same distributions
    assert torch.allclose(lean.step(at_once, tokens[:, 3]), lean.step(one_by_one, tokens[:, 3]), atol=1e-4)


def test_only_live_rows_are_computed_in_a_run(random_bert2bert):
    import torch

    model, tok, codec, _ = random_bert2bert
    lean = LeanBert2Bert(model)
    state = lean.start(tok(COMMANDS[1], return_tensors="pt")["input_ids"][0])
    out = lean.step(state, torch.tensor([[codec.start_id, 5], [codec.start_id, 6]]), live=torch.tensor([1]))
    assert torch.all(out[0] == 0) and torch.all(out[1] < 0)


class _Counting:
    """A LeanBert2Bert that counts decoder calls and the tokens they feed."""

    def __init__(self, lean):
        self.lean, self.calls, self.multi = lean, 0, 0

    def start(self, ids):
        return self.lean.start(ids)

    def step(self, state, tokens, live=None):
        self.calls += 1
        self.multi += tokens.dim() == 2
        return self.lean.step(state, tokens, live)


@pytest.mark.parametrize("beam", [2, 5])
def test_forced_runs_keep_the_beams_and_save_calls(random_bert2bert, beam):
    model, tok, codec, domain = random_bert2bert
    constraint = make_constraint("trie", domain, "raw", codec)
    lean = LeanBert2Bert(model)
    fast, slow = _Counting(lean), _Counting(lean)
    args = dict(constraint=constraint, beam_size=beam, max_new_tokens=20, max_source_tokens=32)
    for text in COMMANDS:
        got = beam_lean(fast, tok, codec, text, forced_runs=True, **args)
        want = beam_lean(slow, tok, codec, text, forced_runs=False, **args)
        assert [ids for ids, _ in got] == [ids for ids, _ in want], text
        assert [s for _, s in got] == pytest.approx([s for _, s in want], abs=1e-4)
    assert slow.multi == 0 and fast.multi > 0
    assert fast.calls < slow.calls


def test_forced_run_follows_the_trie(random_bert2bert):
    _, _, codec, domain = random_bert2bert
    constraint = make_constraint("trie", domain, "raw", codec)
    label = domain.print(domain.formulas[0], "raw")
    tokens = codec.encode(label)  # ends with EOS
    for cut in range(len(tokens)):
        run = constraint.forced_run(tuple(tokens[:cut]))
        state = constraint.state_for(tuple(tokens[:cut]))
        for t in run:  # each token of the run is the only one allowed where it stands
            assert constraint.allowed_next(state) == frozenset({t}) and t != codec.eos_id
            state = constraint.append(state, t)
        assert len(constraint.allowed_next(state)) > 1 or codec.eos_id in constraint.allowed_next(state)
    assert constraint.forced_run((codec.eos_id, codec.eos_id, 99999)) == ()  # left the language: no run


def test_greedy_feeds_forced_tokens_with_the_chosen_one(random_bert2bert):
    from nl2ltl_ros.translation.decoding import generate_beams, greedy_lean

    model, tok, codec, domain = random_bert2bert
    constraint = make_constraint("trie", domain, "raw", codec)
    counting = _Counting(LeanBert2Bert(model))
    tokens = 0
    for text in COMMANDS:
        (ids, score), = greedy_lean(counting, tok, codec, text, constraint=constraint, max_new_tokens=20,
                                    max_source_tokens=32)
        (want, want_score), = generate_beams(model, tok, codec, [text], constraint=constraint, beam_size=1,
                                             max_new_tokens=20, max_source_tokens=32)[0]
        assert ids == want[: len(ids)] and score == pytest.approx(want_score, abs=1e-4)
        tokens += len(ids)
    assert counting.calls < tokens  # some calls fed a forced run
