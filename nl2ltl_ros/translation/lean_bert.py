"""A lean forward pass of the embedded BERT2BERT model, for one command or a padded batch.

Why: the embedded model's arithmetic is tiny (a 2-layer decoder over a
384-wide state and a few dozen output words), yet each ``generate`` step
through Hugging Face modules costs about 2 ms of Python dispatch on this CPU,
against ~0.1 ms of maths.  :class:`LeanBert2Bert` reads the *same* parameters
(no copy of the model is trained or saved) and runs the post-LN BERT layers
with plain tensor ops, fused Q/K/V projections and a key/value cache.  One
unpadded command is encoded once; the decoder then steps ``B`` hypotheses of
it together (1 for greedy search, the beam for beam search; see
:mod:`.decoding`).  :meth:`LeanBert2Bert.start_batch` encodes ``N`` padded
commands at once (padding masked out of every attention) and gives each
command ``k`` decoder rows, for the batched searches of :mod:`.batch_decoding`.

Formulation (per layer, post-LN, as in BERT)::

    a = LN(x + W_o · Attn(W_q x, W_k x, W_v x))          self-attention
    c = LN(a + W_o' · Attn(W_q' a, W_k' h, W_v' h))      cross-attention (decoder)
    y = LN(c + W_2 · gelu(W_1 c))                         feed-forward

with ``x`` of shape (B, n, H), the encoder states ``h`` of shape (N, S, H), and Attn
the scaled dot-product over ``heads`` heads.  Keys and values are kept split by
head, (B, heads, t, d), so a step does not re-split them.  The decoder's
self-attention keys/values grow by one row per fed token (causality comes free for one token:
only the past is cached; a step that feeds ``n`` tokens at once masks each from the ones after
it).  ``test_lean_bert`` checks tokens and scores against ``generate``.

Precision (:func:`resolve_dtype`): float32; bfloat16, every Linear a oneDNN matmul on weights packed
once at load (``_reorder_linear_weight``) with the GELU fused in, 2-5x faster than float32 with AMX
(``F.linear`` in bfloat16 repacks the weights per call); float16, only the Linear weights halved
(fbgemm's packed fp16 GEMM), float32 arithmetic: a step of a few rows is memory-bound on AVX2 (15 MB
of float32 decoder weights); half the bytes: a beam-5 command 103 -> 63 ms CPU, same top answers; int8
(:mod:`.lean_int8`), fbgemm int8 decoder Linear layers and a float16-weight encoder: 1.2x float16's batches.
"""

from __future__ import annotations

import functools
from pathlib import Path
from typing import Optional

import torch
import torch.nn.functional as F

from .lean_int8 import direct_op, fbgemm_int8, to_int8
from .lean_state import LeanDecodingState

_LINEAR_FP16 = direct_op("linear_dynamic_fp16")  # see lean_int8.direct_op

PRECISIONS = ("auto", "float32", "bfloat16", "float16", "int8")


@functools.lru_cache(maxsize=1)
def _onednn_bf16() -> bool:
    """True when oneDNN's packed bfloat16 linear works here (x86 torch builds with mkldnn)."""
    try:
        w = torch.ones(4, 4, dtype=torch.bfloat16)
        y = torch.ops.mkldnn._linear_pointwise(torch.ones(2, 4, dtype=torch.bfloat16),
                                               torch.ops.mkldnn._reorder_linear_weight(w, None), None, "none", [], "")
        return bool(torch.backends.mkldnn.is_available()) and float(y[0, 0]) == 4.0
    except (AttributeError, RuntimeError):
        return False


@functools.lru_cache(maxsize=1)
def fbgemm_fp16() -> bool:  # fbgemm's float16-weight linear works here (x86 torch builds)
    try:
        packed = torch.ops.quantized.linear_prepack_fp16(torch.ones(4, 4), torch.zeros(4))
        return float(torch.ops.quantized.linear_dynamic_fp16(torch.ones(2, 4), packed)[0, 0]) == 4.0
    except (AttributeError, RuntimeError):
        return False


@functools.lru_cache(maxsize=1)
def cpu_has_fast_bf16() -> bool:
    """True on CPUs with bfloat16 matrix instructions (AMX or AVX512-BF16) and oneDNN to use them."""
    try:
        flags = Path("/proc/cpuinfo").read_text()
    except OSError:
        return False
    return (" amx_bf16" in flags or " avx512_bf16" in flags) and _onednn_bf16()


def resolve_dtype(precision: str) -> torch.dtype:
    """``auto``: bfloat16 where :func:`cpu_has_fast_bf16` (drone golden-dev: 2 of 1,262 top answers differ
    from float32, near ties the translator rechecks in float32), else int8 where :func:`fbgemm_int8` (near
    ties rechecked too; see lean_int8), else float16 weights where :func:`fbgemm_fp16`, else float32."""
    if precision not in PRECISIONS:
        raise ValueError(f"precision must be one of {PRECISIONS}, got {precision!r}")
    if precision == "auto":
        return (torch.bfloat16 if cpu_has_fast_bf16() else torch.int8 if fbgemm_int8()
                else torch.float16 if fbgemm_fp16() else torch.float32)
    if (precision == "float16" and not fbgemm_fp16()) or (precision == "int8" and not fbgemm_int8()):
        raise ValueError(f"precision {precision} needs fbgemm")  # x86 torch builds have it
    return {"bfloat16": torch.bfloat16, "float16": torch.float16, "int8": torch.int8}.get(precision, torch.float32)


class _Dense:
    """``x W^T + b`` (then GELU if ``gelu``) of one or several Linear layers applied to the same input
    (float16: fbgemm-packed float16 weights; float32 inputs, sums, bias and output)."""

    def __init__(self, modules, dtype: torch.dtype, gelu: bool = False):
        act = _act(dtype)
        self.w, self.b = (torch.cat([getattr(m, p) for m in modules]).detach().to(act) for p in ("weight", "bias"))
        self.gelu = gelu
        self.packed = self.emulated = self.fp16 = None
        if dtype == torch.float16:
            self.fp16 = torch.ops.quantized.linear_prepack_fp16(self.w, self.b)
        elif dtype == torch.bfloat16 and _onednn_bf16():
            self.packed = torch.ops.mkldnn._reorder_linear_weight(self.w, None)
        elif dtype == torch.bfloat16:
            # No oneDNN bfloat16 here: compute as oneDNN would (bfloat16 inputs and weights, float32 sums and
            # GELU, one rounding at the end); F.linear in bfloat16 rounds before the GELU (moved a probability by 0.15)
            self.emulated = (self.w.float(), self.b.float())

    def __call__(self, x: torch.Tensor) -> torch.Tensor:
        if self.packed is not None:
            return torch.ops.mkldnn._linear_pointwise(x, self.packed, self.b, "gelu" if self.gelu else "none", [],
                                                      "none" if self.gelu else "")
        if self.emulated is not None:
            y = F.linear(x.float(), *self.emulated)
            return (F.gelu(y) if self.gelu else y).to(x.dtype)
        y = F.linear(x, self.w, self.b) if self.fp16 is None else _LINEAR_FP16(x, self.fp16)
        return F.gelu(y) if self.gelu else y


def _act(dtype: torch.dtype) -> torch.dtype:  # float16 halves only the Linear weights (int8: see lean_int8)
    return torch.float32 if dtype in (torch.float16, torch.int8) else dtype


def _ln(m, dtype) -> tuple:
    return (m.weight.detach().to(_act(dtype)), m.bias.detach().to(_act(dtype)), m.eps)


class _Layer:
    def __init__(self, layer, heads: int, cross: bool, dtype: torch.dtype):
        att = layer.attention
        self.qkv = _Dense([att.self.query, att.self.key, att.self.value], dtype)
        self.o = _Dense([att.output.dense], dtype)
        self.ln1 = _ln(att.output.LayerNorm, dtype)
        if cross:
            ca = layer.crossattention
            self.cq = _Dense([ca.self.query], dtype)
            self.ckv = _Dense([ca.self.key, ca.self.value], dtype)
            self.co = _Dense([ca.output.dense], dtype)
            self.ln2 = _ln(ca.output.LayerNorm, dtype)
        self.ff1 = _Dense([layer.intermediate.dense], dtype, gelu=True)
        self.ff2 = _Dense([layer.output.dense], dtype)
        self.ln3 = _ln(layer.output.LayerNorm, dtype)
        self.heads = heads


def _norm(x, ln):
    return torch.layer_norm(x, x.shape[-1:], ln[0], ln[1], ln[2])  # not F.layer_norm: its checks cost per call


def _split(t: torch.Tensor, heads: int) -> torch.Tensor:  # (B, n, H) → (B, heads, n, d)
    b, n, hid = t.shape
    return t.view(b, n, heads, hid // heads).transpose(1, 2)


def _merge(t: torch.Tensor) -> torch.Tensor:  # (B, heads, n, d) → (B, n, H)
    b, h, n, d = t.shape
    return t.transpose(1, 2).reshape(b, n, h * d)


def _emb(emb, dtype) -> tuple:  # (word, position, token-type row 0, LayerNorm) of a BertEmbeddings module
    dtype = _act(dtype)
    return (emb.word_embeddings.weight.detach().to(dtype), emb.position_embeddings.weight.detach().to(dtype),
            emb.token_type_embeddings.weight[0].detach().to(dtype), _ln(emb.LayerNorm, dtype))


def _embed(emb: tuple, ids: torch.Tensor, start: int) -> torch.Tensor:  # ids (B, n) at positions start.. → (B, n, H)
    return _norm(emb[0][ids] + emb[1][start : start + ids.shape[1]] + emb[2], emb[3])


class LeanBert2Bert:
    """Encoder once, then ``step(state, tokens (B,))`` → next-token log-probabilities (B, vocab)
    for B hypotheses of the same command (B = 1 for greedy search, the beam for beam search)."""

    def __init__(self, model, dtype: torch.dtype = torch.float32):
        enc, dec = model.encoder, model.decoder
        self.dtype = dtype  # float16/int8: the Linear weights only (see _Dense, lean_int8); activations float32
        self._enc_emb, self._dec_emb = _emb(enc.embeddings, dtype), _emb(dec.bert.embeddings, dtype)
        enc_dtype = torch.float16 if dtype == torch.int8 else dtype  # int8: float16-weight encoder (see lean_int8)
        self._enc = [_Layer(l, enc.config.num_attention_heads, False, enc_dtype) for l in enc.encoder.layer]
        self._dec = [_Layer(l, dec.config.num_attention_heads, True, dtype) for l in dec.bert.encoder.layer]
        head = dec.cls.predictions
        self._t = _Dense([head.transform.dense], dtype, gelu=True)
        self._tln = _ln(head.transform.LayerNorm, dtype)
        self._out = _Dense([head.decoder], dtype)
        if dtype == torch.int8:
            to_int8(self)  # the decoder built in float32 above: its Linear layers repacked

    @staticmethod
    def supports(model) -> bool:
        """True for the embedded architecture (BERT encoder + BERT LM-head decoder)."""
        try:
            from transformers import BertLMHeadModel, BertModel, EncoderDecoderModel
        except ImportError:  # pragma: no cover - transformers is a dependency
            return False
        if not (isinstance(model, EncoderDecoderModel) and isinstance(model.encoder, BertModel)
                and isinstance(model.decoder, BertLMHeadModel)):
            return False
        for cfg in (model.config.encoder, model.config.decoder):
            if (getattr(cfg, "position_embedding_type", "absolute") != "absolute" or cfg.hidden_act != "gelu"
                    or getattr(cfg, "chunk_size_feed_forward", 0)):
                return False
        on_cpu = all(p.device.type == "cpu" for p in model.parameters())  # its index tensors are made on the CPU
        return bool(model.config.decoder.add_cross_attention) and not model.training and on_cpu

    def _encode(self, input_ids: torch.Tensor, mask: Optional[torch.Tensor]) -> list:
        """Each decoder layer's cross-attention keys and values (N, heads, S, d) of the commands."""
        x = _embed(self._enc_emb, input_ids, 0)
        for L in self._enc:
            q, k, v = (_split(t, L.heads) for t in L.qkv(x).chunk(3, dim=-1))
            x = _norm(x + L.o(_merge(F.scaled_dot_product_attention(q, k, v, attn_mask=mask))), L.ln1)
            x = _norm(x + L.ff2(L.ff1(x)), L.ln3)
        return [tuple(_split(t, L.heads).contiguous() for t in L.ckv(x).chunk(2, dim=-1)) for L in self._dec]

    @torch.inference_mode()
    def start(self, input_ids: torch.Tensor) -> "LeanDecodingState":
        """Encode one unpadded command, input_ids of shape (n,)."""
        return LeanDecodingState(self._encode(input_ids[None, :], None))

    @torch.inference_mode()
    def start_batch(self, input_ids: torch.Tensor, attention_mask: torch.Tensor, rows_per_command: int = 1
                    ) -> "LeanDecodingState":
        """Encode N padded commands (N, S) at once; the decoder then runs ``rows_per_command``
        rows per command, command-major (rows n·k … n·k + k − 1 belong to command n)."""
        keep = attention_mask.bool()[:, None, None, :]  # (N, 1, 1, S)
        return LeanDecodingState(self._encode(input_ids, keep), keep, rows_per_command)  # per command, not per row

    def step(self, state: "LeanDecodingState", tokens: torch.Tensor, live: Optional[torch.Tensor] = None
             ) -> torch.Tensor:
        """Feed ``tokens (B,)`` at the next position; log-probabilities (B, vocab) of what follows.
        ``tokens (B, n)`` feeds ``n`` tokens per row at once (known ones, e.g. a run the constraint
        forces): log-probabilities (B, n, vocab) after each, as ``n`` one-token steps would give.
        ``live``: the indices of the rows whose distributions are needed (default all).  The others are
        beams that can no longer win (score −∞ or about −1e9): no matrix product runs for them, their
        log-probabilities are 0 and their cache rows hold no meaning (no live row reads them)."""
        if torch.is_inference_mode_enabled():  # the searches enter it once, not once per step
            return self._step(state, tokens, live)
        with torch.inference_mode():
            return self._step(state, tokens, live)

    def _step(self, state: "LeanDecodingState", tokens: torch.Tensor, live: Optional[torch.Tensor] = None
              ) -> torch.Tensor:
        one = tokens.dim() == 1
        x = _embed(self._dec_emb, tokens[:, None] if one else tokens, state.length)  # (B, n, H)
        b, n = x.shape[:2]
        sub = None if live is None or len(live) == b else live
        # n > 1: token i sees the cache and new tokens 0..i (True = may attend)
        causal = None if n == 1 else torch.ones(n, state.length + n, dtype=torch.bool).tril(state.length)

        def rows(f, x):  # f(x) on the live rows only: zeros elsewhere
            if sub is None:
                return f(x)
            y = f(x.index_select(0, sub))
            return y.new_zeros((b,) + y.shape[1:]).index_copy_(0, sub, y)

        for i, L in enumerate(self._dec):
            q, k, v = rows(L.qkv, x).view(b, n, 3, L.heads, -1).permute(2, 0, 3, 1, 4).unbind(0)  # (B, heads, n, d)
            k, v = state.append(i, k, v)
            a = F.scaled_dot_product_attention(q, k, v, attn_mask=causal)
            x = _norm(x + rows(L.o, a.transpose(1, 2).reshape(b, n, -1)), L.ln1)
            # a command's rows all read the same encoder states: its k·n queries are one block
            ck, cv = state.cross[i]  # (N, heads, S, d)
            q = rows(L.cq, x).view(ck.shape[0], -1, L.heads, ck.shape[-1]).transpose(1, 2)  # (N, heads, k·n, d)
            c = F.scaled_dot_product_attention(q, ck, cv, attn_mask=state.cross_mask)
            x = _norm(x + rows(L.co, c.transpose(1, 2).reshape(b, n, -1)), L.ln2)
            x = _norm(x + rows(lambda h: L.ff2(L.ff1(h)), x), L.ln3)
        state.length += n
        logp = rows(lambda h: self._out(_norm(self._t(h), self._tln)).float().log_softmax(-1), x)  # (B, n, V)
        return logp[:, 0] if one else logp
