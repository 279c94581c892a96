"""Beam search through ``generate`` with an optional token constraint.

Returns, per input, the beams as (token ids, log-probability).  Beams are
ranked by plain log-probability (``length_penalty`` 0 by default) because
the confidence is a probability mass over them.  With beam 1 ``generate``
reports no sequence score, so it is summed from the raw step logits.

:func:`greedy_lean` is the beam-1 search for the embedded architecture, over
:class:`~.lean_bert.LeanBert2Bert`: the same constraint interface, the same
tokens and the same scores as ``generate`` (unconstrained log-probabilities of
the chosen tokens), without ``generate``'s per-step overhead.
"""

from __future__ import annotations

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


def greedy_lean(lean, tokenizer, codec: LabelCodec, text: str, *, constraint: Optional[TokenConstraint],
                max_new_tokens: int, max_source_tokens: int) -> list[tuple[list[int], float]]:
    """One command, beam 1: [(token ids up to and including EOS, log-probability)]."""
    import torch

    ids = tokenizer(text, truncation=True, max_length=max_source_tokens, return_tensors="pt")["input_ids"][0]
    state = lean.start(ids)
    cstate = constraint.start() if constraint is not None else None
    token, out, score = codec.start_id, [], 0.0
    for _ in range(max_new_tokens):
        logp = lean.step(state, token)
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
