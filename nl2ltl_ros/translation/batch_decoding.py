"""Batched searches over :class:`~.lean_bert.LeanBert2Bert`: many commands per forward pass.

Why: one command at a time, each decoder step of the 2-layer decoder is a
handful of tiny matrix products whose cost is mostly per-call overhead, so a
JSONL file or an evaluation runs at a few dozen commands per second.  Here
``N`` commands are encoded as one padded batch (the caller sorts them by
length so there is little padding) and their ``N·k`` hypotheses step
together.  The algorithms are :func:`~.decoding.greedy_lean` and
:func:`~.decoding.beam_lean` applied to every command at once, so each
command gets the same beams and scores as on its own (up to float rounding
of the padded matrix products); a command whose search has ended leaves the
batch, so it cannot be changed by the steps the others still take.

Work skipped, in both searches: the first step runs one row per command (its
``k`` beams are still copies of the start), and beams that can no longer win
(score −∞ or about −1e9, a quarter of the running rows on drone golden-dev) get
no matrix products (``LeanBert2Bert.step``'s ``live``).
"""

from __future__ import annotations

from typing import Optional

import torch

from .constraints import TokenConstraint
from .label_codec import LabelCodec

Beams = list[tuple[list[int], float]]


def _encode(lean, tokenizer, texts: list[str], max_source_tokens: int, rows_per_command: int):
    enc = tokenizer(texts, padding=True, truncation=True, max_length=max_source_tokens, return_tensors="pt")
    return lean.start_batch(enc["input_ids"], enc["attention_mask"], rows_per_command)


@torch.inference_mode()
def greedy_batch(lean, tokenizer, codec: LabelCodec, texts: list[str], *, constraint: Optional[TokenConstraint],
                 max_new_tokens: int, max_source_tokens: int) -> list[Beams]:
    """Beam 1 for every command: per command [(token ids up to and including EOS, log-probability)]."""
    state = _encode(lean, tokenizer, texts, max_source_tokens, 1)
    return [[row] for row in _greedy_rows(lean, state, len(texts), codec, constraint, max_new_tokens)]


@torch.inference_mode()
def greedy_ids(lean, input_ids: torch.Tensor, attention_mask: torch.Tensor, codec: LabelCodec,
               max_new_tokens: int) -> list[list[int]]:
    """Unconstrained greedy token ids of already tokenized rows (the training loop's validation)."""
    state = lean.start_batch(input_ids, attention_mask, 1)
    return [ids for ids, _ in _greedy_rows(lean, state, len(input_ids), codec, None, max_new_tokens)]


def _greedy_rows(lean, state, n: int, codec: LabelCodec, constraint: Optional[TokenConstraint],
                 max_new_tokens: int) -> list[tuple[list[int], float]]:
    outs: list[list[int]] = [[] for _ in range(n)]
    scores = [0.0] * n
    live = list(range(n))                     # command of each decoder row
    tokens = torch.full((n,), codec.start_id, dtype=torch.long)
    for _ in range(max_new_tokens):
        logp = lean.step(state, tokens)       # (rows, V)
        if constraint is not None:
            logp = logp + constraint.allowed_mask([tuple(outs[c]) for c in live], logp.shape[1])
        picked = torch.argmax(logp, dim=1)
        keep = []
        for r, c in enumerate(live):
            t = int(picked[r])
            scores[c] += float(logp[r, t])
            outs[c].append(t)
            if t != codec.eos_id:
                keep.append(r)
        if not keep:
            break
        rows = torch.tensor(keep)
        if len(keep) < len(live):
            state.reorder(rows)
        live = [live[r] for r in keep]
        tokens = picked.index_select(0, rows)
    return list(zip(outs, scores))


@torch.inference_mode()
def beam_batch(lean, tokenizer, codec: LabelCodec, texts: list[str], *, constraint: Optional[TokenConstraint],
               beam_size: int, max_new_tokens: int, max_source_tokens: int) -> list[Beams]:
    """:func:`~.decoding.beam_lean` for every command of ``texts`` at once (see there for the algorithm)."""
    n, k, neg = len(texts), beam_size, -1.0e9
    max_length = max_new_tokens + 1
    state = _encode(lean, tokenizer, texts, max_source_tokens, k)
    fill = codec.pad_id or codec.eos_id
    running = torch.full((n, k, max_length), fill, dtype=torch.long)
    running[:, :, 0] = codec.start_id
    finished = running.clone()
    run_scores = torch.full((n, k), neg)
    run_scores[:, 0] = 0.0
    fin_scores, fin_flag = torch.full((n, k), neg), torch.zeros((n, k), dtype=torch.bool)
    improvable = torch.ones(n, dtype=torch.bool)
    top_k_mask = torch.arange(2 * k) < k
    results: list[Optional[Beams]] = [None] * n
    live = torch.arange(n)                    # command of each block of k decoder rows
    cur_len = 1
    while True:
        m = len(live)
        first = cur_len == 1  # the k rows of a command are still copies: step one row per command
        can_win = None if first else torch.nonzero(run_scores.reshape(-1) > neg / 2).flatten()  # live beams
        logp = lean.step(state, running[:, 0 if first else slice(None), cur_len - 1].reshape(-1), can_win)
        if constraint is not None:
            prefixes = [tuple(r) for r in running[:, :1 if first else k, 1:cur_len].reshape(len(logp), -1).tolist()]
            logp = logp + constraint.allowed_mask(prefixes, logp.shape[1])
        vocab = logp.shape[1]
        total = (logp.view(m, -1, vocab) + run_scores[:, :, None]).reshape(m, -1)
        top_scores, top_idx = torch.topk(total, 2 * k, dim=1)            # (m, 2k)
        parent, token = top_idx // vocab, top_idx % vocab
        cand = torch.gather(running, 1, parent[:, :, None].expand(-1, -1, max_length)).clone()
        cand[:, :, cur_len] = token
        ends = (token == codec.eos_id) | (cur_len + 1 >= max_length)
        go_on = top_scores + ends.float() * neg
        keep = torch.topk(go_on, k, dim=1)[1]                              # (m, k)
        running = torch.gather(cand, 1, keep[:, :, None].expand(-1, -1, max_length))
        run_scores = torch.gather(go_on, 1, keep)
        rows = (torch.gather(parent, 1, keep) + torch.arange(m)[:, None] * k).reshape(-1)
        just_done = ends & top_k_mask
        offer = top_scores + torch.where(improvable, 0.0, neg)[:, None] + (~just_done).float() * neg
        pool = torch.cat([fin_scores, offer], dim=1)
        best = torch.topk(pool, k, dim=1)[1]
        finished = torch.gather(torch.cat([finished, cand], dim=1), 1, best[:, :, None].expand(-1, -1, max_length))
        fin_scores = torch.gather(pool, 1, best)
        fin_flag = torch.gather(torch.cat([fin_flag, just_done], dim=1), 1, best)
        cur_len += 1
        worst = torch.where(fin_flag, fin_scores.min(dim=1, keepdim=True)[0], torch.tensor(neg))
        improvable = improvable & torch.any(run_scores[:, :1] > worst, dim=1)
        done = ~improvable | torch.all(ends, dim=1)
        for i in torch.nonzero(done).flatten().tolist():
            results[int(live[i])] = [(finished[i, r, 1:].tolist(), float(fin_scores[i, r])) for r in range(k)]
        if bool(torch.all(done)):
            break
        if bool(torch.any(done)):
            stay = torch.nonzero(~done).flatten()
            keep_rows = rows.view(m, k)[stay].reshape(-1)  # surviving hypotheses of the commands that go on
            state.reorder(keep_rows, keep_rows // k if first else None)
            live, running, run_scores = live[stay], running[stay], run_scores[stay]
            finished, fin_scores, fin_flag, improvable = finished[stay], fin_scores[stay], fin_flag[stay], improvable[stay]
        else:
            state.reorder(rows, rows // k if first else None)
    return results  # type: ignore[return-value]
