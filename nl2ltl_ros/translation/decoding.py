"""Beam search through ``generate`` with an optional token constraint.

Returns, per input, the beams as (token ids, log-probability).  Beams are
ranked by plain log-probability (``length_penalty`` 0 by default) because
the confidence is a probability mass over them.  With beam 1 ``generate``
reports no sequence score, so it is summed from the raw step logits.

:func:`greedy_lean` (beam 1) and :func:`beam_lean` are the searches for the
embedded architecture, over :class:`~.lean_bert.LeanBert2Bert`: the same
constraint interface, the same beams and the same scores as ``generate``,
without ``generate``'s per-step overhead.
"""

from __future__ import annotations

import functools
from typing import Optional

from .constraints import TokenConstraint
from .label_codec import LabelCodec


def generate_beams(model, tokenizer, codec: LabelCodec, texts: list[str], *, constraint: Optional[TokenConstraint],
                   beam_size: int, max_new_tokens: int, max_source_tokens: int,
                   length_penalty: float = 0.0) -> list[list[tuple[list[int], float]]]:
    import torch

    enc = tokenizer(texts, padding=True, truncation=True, max_length=max_source_tokens, return_tensors="pt")
    enc = {k: v.to(model.device) for k, v in enc.items() if k in ("input_ids", "attention_mask")}
    kwargs = dict(
        max_length=max_new_tokens + 1, num_beams=beam_size, num_return_sequences=beam_size,
        do_sample=False, decoder_start_token_id=codec.start_id, eos_token_id=codec.eos_id,
        pad_token_id=codec.pad_id, return_dict_in_generate=True,
    )
    if beam_size > 1:
        # early_stopping=False: with length_penalty 0, stopping at the first num_beams
        # finished hypotheses keeps short unconstrained guesses and drops better running beams
        kwargs.update(output_scores=True, length_penalty=length_penalty, early_stopping=False)
    else:
        kwargs.update(output_logits=True)
    if constraint is not None:
        kwargs["prefix_allowed_tokens_fn"] = constraint.prefix_allowed_tokens_fn(skip=1)
    with torch.inference_mode():
        out = model.generate(**enc, **kwargs)
    seqs = out.sequences[:, 1:]  # drop the decoder start token
    if beam_size > 1:
        scores = out.sequences_scores.tolist()
    else:
        logp = torch.stack(out.logits, dim=1).float().log_softmax(-1)  # (batch, steps, vocab)
        steps = min(seqs.shape[1], logp.shape[1])
        picked = logp[:, :steps].gather(-1, seqs[:, :steps, None]).squeeze(-1)
        alive = torch.ones_like(picked, dtype=torch.bool)
        ended = (seqs[:, :steps] == codec.eos_id).long().cumsum(1)
        alive &= (ended - (seqs[:, :steps] == codec.eos_id).long()) == 0  # up to and including EOS
        scores = (picked * alive).sum(1).tolist()
    results = []
    for i in range(len(texts)):
        rows = range(i * beam_size, (i + 1) * beam_size)
        results.append([(seqs[r].tolist(), float(scores[r])) for r in rows])
    return results


def _inference(search):
    """Run ``search`` in inference mode, entered once (a step entered it once per call before)."""
    @functools.wraps(search)
    def run(*args, **kwargs):
        import torch

        with torch.inference_mode():
            return search(*args, **kwargs)

    return run


@_inference
def greedy_lean(lean, tokenizer, codec: LabelCodec, text: str, *, constraint: Optional[TokenConstraint],
                max_new_tokens: int, max_source_tokens: int) -> list[tuple[list[int], float]]:
    """One command, beam 1: [(token ids up to and including EOS, log-probability)].  Tokens the
    constraint forces next (see :func:`beam_lean`) are fed in the same decoder call as the chosen one."""
    import torch

    ids = tokenizer(text, truncation=True, max_length=max_source_tokens, return_tensors="pt")["input_ids"][0]
    state = lean.start(ids)
    cstate = constraint.start() if constraint is not None else None
    token, out, score = codec.start_id, [], 0.0
    while len(out) < max_new_tokens:
        # room for the run and one chosen token after it
        run = () if cstate is None else constraint.forced_run(tuple(out))[:max(0, max_new_tokens - len(out) - 1)]
        dists = lean.step(state, torch.tensor([[token, *run]]))[0]  # (1 + len(run), V)
        for j, forced in enumerate(run):
            score += float(dists[j, forced])
            out.append(forced)
            cstate = constraint.append(cstate, forced)
        logp = dists[len(run)]
        if cstate is None:
            token = int(torch.argmax(logp))
        else:
            allowed = sorted(constraint.allowed_next(cstate))
            token = allowed[int(torch.argmax(logp[allowed]))]
        score += float(logp[token])
        out.append(token)
        if token == codec.eos_id:
            break
        if cstate is not None:
            cstate = constraint.append(cstate, token)
    return [(out, score)]


def _forced_feed(constraint: TokenConstraint, prefixes: list, live, limit: int):
    """(k, m) tokens the constraint forces next on every live row, given each row's generated
    ``prefixes`` (the first ``m`` of each row's forced run, ``m`` the shortest among them and at most
    ``limit``; rows that cannot win get copies), or None."""
    import numpy as np

    rows = range(len(prefixes)) if live is None else live.tolist()
    runs = {r: constraint.forced_run(prefixes[r]) for r in rows}
    m = min(min((len(run) for run in runs.values()), default=0), limit)  # no live row: nothing to feed ahead
    if m <= 0:
        return None
    some = next(iter(runs.values()))[:m]
    return np.array([runs.get(r, some)[:m] for r in range(len(prefixes))], dtype=np.int64)


def _best(scores, n: int):
    """Indices of the ``n`` highest of ``scores``, highest first (ties: the lower index first)."""
    import numpy as np

    return np.argsort(-scores, kind="stable")[:n]


@_inference
def beam_lean(lean, tokenizer, codec: LabelCodec, text: str, *, constraint: Optional[TokenConstraint],
              beam_size: int, max_new_tokens: int, max_source_tokens: int,
              forced_runs: bool = True) -> list[tuple[list[int], float]]:
    """One command, beam search over :class:`~.lean_bert.LeanBert2Bert`: ``generate``'s beam search
    (length penalty 0, ``early_stopping=False``) step for step, so the same beams with the same scores.

    Per step: the ``2k`` best continuations of the ``k`` running hypotheses by summed log-probability
    (disallowed tokens at −∞); those ending in EOS or at the length limit compete for the ``k``
    finished slots (only if among the best ``k``), the best ``k`` others keep running.  It stops when
    no running hypothesis can beat the worst finished one (scores only fall) or nothing can continue.
    The bookkeeping runs on float32 numpy arrays of a few dozen entries (torch's per-op cost there was
    a sixth of a command's time); only the decoder steps are torch.

    ``forced_runs``: when the constraint allows one token next on every live hypothesis (a word's
    remaining pieces, a bracket the formula set implies: about half the steps on drone golden-dev), the
    search cannot choose, so one decoder call feeds the whole run (``lean.step`` with ``(k, 1 + m)``
    tokens) and the next ``m + 1`` steps of the bookkeeping read its distributions.  Each live
    hypothesis has exactly one finite continuation in such a step, so it keeps its one child and the
    beams only permute (tracked, and applied to the cache once the run is read).
    """
    import numpy as np
    import torch

    k, neg = beam_size, np.float32(-1.0e9)
    max_length = max_new_tokens + 1  # with the decoder start token, as ``generate`` counts
    ids = tokenizer(text, truncation=True, max_length=max_source_tokens, return_tensors="pt")["input_ids"][0]
    state = lean.start(ids)
    fill = codec.pad_id or codec.eos_id  # what ``generate`` fills unwritten positions with
    running = np.full((k, max_length), fill, dtype=np.int64)
    running[:, 0] = codec.start_id
    finished = running.copy()
    run_scores = np.full(k, neg, dtype=np.float32)
    run_scores[0] = 0.0  # one live hypothesis at first, so the k beams do not start as copies
    fin_scores, fin_flag = np.full(k, neg, dtype=np.float32), np.zeros(k, dtype=bool)
    top_k_mask = np.arange(2 * k) < k
    improvable, cur_len = True, 1
    dists, perm, at = None, None, 0  # a forced run's distributions (k, 1 + m, V), row map, next to read
    while True:
        first = cur_len == 1  # the k rows are still copies: step one
        n = 1 if first else k
        prefixes = None if constraint is None else [tuple(r) for r in running[:n, 1:cur_len].tolist()]
        if dists is None:
            live = None if first else np.flatnonzero(run_scores > neg / 2)  # beams that can still win
            feed = running[:n, cur_len - 1]
            ahead = None if first or constraint is None or not forced_runs else \
                _forced_feed(constraint, prefixes, live, max_length - cur_len - 1)
            if ahead is not None:
                feed, perm, at = np.concatenate([feed[:, None], ahead], 1), np.arange(k), 0
            out = lean.step(state, torch.from_numpy(feed), None if live is None else torch.from_numpy(live)).numpy()
            logp, dists = (out, None) if ahead is None else (None, out)
        if dists is not None:
            logp, at = dists[perm, at], at + 1
        if constraint is not None:
            logp = logp + constraint.allowed_mask(prefixes, logp.shape[1], as_numpy=True)
        vocab = logp.shape[1]
        flat = (logp + run_scores[:, None]).reshape(-1)  # step one: (1, V) + (k, 1), as generate's copies
        top_idx = _best(flat, 2 * k)
        top_scores, parent, token = flat[top_idx], top_idx // vocab, top_idx % vocab
        cand = running[parent]
        cand[:, cur_len] = token
        ends = (token == codec.eos_id) | (cur_len + 1 >= max_length)
        # the best k that go on
        go_on = top_scores + ends.astype(np.float32) * neg
        keep = _best(go_on, k)
        running, run_scores, rows = cand[keep], go_on[keep], parent[keep]
        # the best k finished so far
        just_done = ends & top_k_mask
        offer = top_scores + (np.float32(0.0) if improvable else neg) + (~just_done).astype(np.float32) * neg
        pool = np.concatenate([fin_scores, offer])
        best = _best(pool, k)
        finished, fin_scores = np.concatenate([finished, cand])[best], pool[best]
        fin_flag = np.concatenate([fin_flag, just_done])[best]
        if dists is None:
            state.reorder(torch.from_numpy(rows if not first else np.zeros_like(rows)))
        else:
            perm = perm[rows]
            if at == dists.shape[1]:  # the run is read: its cache rows into the beams' order
                state.reorder(torch.from_numpy(perm))
                dists = None
        cur_len += 1
        worst = np.where(fin_flag, fin_scores.min(), neg)
        improvable = improvable and bool(np.any(run_scores[0] > worst))
        if not improvable or bool(np.all(ends)):
            break
    return [(finished[r, 1:].tolist(), float(fin_scores[r])) for r in range(k)]
