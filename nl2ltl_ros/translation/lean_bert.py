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

with ``x`` of shape (B, n, H), the encoder states ``h`` of shape (1, S, H), and Attn
the scaled dot-product over ``heads`` heads.  The decoder's self-attention
keys/values grow by one row per step (causality comes free: only the past is
cached).  ``test_lean_bert`` checks tokens and scores against ``generate``.
"""

from __future__ import annotations

from typing import Optional

import torch
import torch.nn.functional as F


def _lin(*modules) -> tuple[torch.Tensor, torch.Tensor]:
    """One (weight, bias) for several Linear layers applied to the same input."""
    return (torch.cat([m.weight for m in modules]).detach(), torch.cat([m.bias for m in modules]).detach())


def _ln(m) -> tuple:
    return (m.weight.detach(), m.bias.detach(), m.eps)


class _Layer:
    def __init__(self, layer, heads: int, cross: bool):
        att = layer.attention
        self.qkv = _lin(att.self.query, att.self.key, att.self.value)
        self.o = _lin(att.output.dense)
        self.ln1 = _ln(att.output.LayerNorm)
        if cross:
            ca = layer.crossattention
            self.cq = _lin(ca.self.query)
            self.ckv = _lin(ca.self.key, ca.self.value)
            self.co = _lin(ca.output.dense)
            self.ln2 = _ln(ca.output.LayerNorm)
        self.ff1 = _lin(layer.intermediate.dense)
        self.ff2 = _lin(layer.output.dense)
        self.ln3 = _ln(layer.output.LayerNorm)
        self.heads = heads


def _norm(x, ln):
    return F.layer_norm(x, x.shape[-1:], ln[0], ln[1], ln[2])


def _attend(q, k, v, heads: int, mask: Optional[torch.Tensor] = None) -> torch.Tensor:
    """q (B, n, H), k/v (B or 1, m, H) → (B, n, H); ``mask`` (B, 1, 1, m) is True at keys to attend to."""
    b, n, hid = q.shape
    d = hid // heads

    def split(t):
        t = t.view(t.shape[0], t.shape[1], heads, d).transpose(1, 2)
        return t.expand(b, -1, -1, -1) if t.shape[0] != b else t

    out = F.scaled_dot_product_attention(split(q), split(k), split(v), attn_mask=mask)
    return out.transpose(1, 2).reshape(b, n, hid)


def _feed_forward(x, L: _Layer):
    return _norm(x + F.linear(F.gelu(F.linear(x, *L.ff1)), *L.ff2), L.ln3)


def _emb(emb) -> tuple:
    """(word, position, token-type row 0, LayerNorm) of a BertEmbeddings module."""
    return (emb.word_embeddings.weight.detach(), emb.position_embeddings.weight.detach(),
            emb.token_type_embeddings.weight[0].detach(), _ln(emb.LayerNorm))


def _embed(emb: tuple, ids: torch.Tensor, start: int) -> torch.Tensor:
    """ids (B, n) at positions start.. → (B, n, H)."""
    pos = torch.arange(start, start + ids.shape[1])
    return _norm(emb[0][ids] + emb[1][pos] + emb[2], emb[3])


def _cast(obj, dtype):
    """Every tensor in nested tuples/lists, in ``dtype`` (floats only; eps and indices stay)."""
    if isinstance(obj, torch.Tensor):
        return obj.to(dtype) if obj.is_floating_point() else obj
    if isinstance(obj, (tuple, list)):
        return type(obj)(_cast(x, dtype) for x in obj)
    return obj


class LeanBert2Bert:
    """Encoder once, then ``step(state, tokens (B,))`` → next-token log-probabilities (B, vocab)
    for B hypotheses of the same command (B = 1 for greedy search, the beam for beam search)."""

    def __init__(self, model, dtype: torch.dtype = torch.float32):
        enc, dec = model.encoder, model.decoder
        self._enc_emb, self._dec_emb = _emb(enc.embeddings), _emb(dec.bert.embeddings)
        self._enc = [_Layer(l, enc.config.num_attention_heads, False) for l in enc.encoder.layer]
        self._dec = [_Layer(l, dec.config.num_attention_heads, True) for l in dec.bert.encoder.layer]
        head = dec.cls.predictions
        self._t = _lin(head.transform.dense)
        self._tln = _ln(head.transform.LayerNorm)
        self._out = (head.decoder.weight.detach(), head.decoder.bias.detach())
        self.dtype = dtype
        if dtype != torch.float32:  # bfloat16: AMX/AVX512-BF16 matmuls, ~3-5x faster on such CPUs
            for name in ("_enc_emb", "_dec_emb", "_t", "_tln", "_out"):
                setattr(self, name, _cast(getattr(self, name), dtype))
            for L in self._enc + self._dec:
                for k, v in vars(L).items():
                    setattr(L, k, _cast(v, dtype))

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

    def _encode(self, input_ids: torch.Tensor, mask: Optional[torch.Tensor]) -> torch.Tensor:
        x = _embed(self._enc_emb, input_ids, 0)
        for L in self._enc:
            q, k, v = F.linear(x, *L.qkv).chunk(3, dim=-1)
            x = _norm(x + F.linear(_attend(q, k, v, L.heads, mask), *L.o), L.ln1)
            x = _feed_forward(x, L)
        return x

    @torch.inference_mode()
    def start(self, input_ids: torch.Tensor) -> "LeanDecodingState":
        """Encode one unpadded command, input_ids of shape (n,)."""
        x = self._encode(input_ids[None, :], None)
        cross = [F.linear(x, *L.ckv).chunk(2, dim=-1) for L in self._dec]
        return LeanDecodingState(cross)

    @torch.inference_mode()
    def start_batch(self, input_ids: torch.Tensor, attention_mask: torch.Tensor, rows_per_command: int = 1
                    ) -> "LeanDecodingState":
        """Encode N padded commands (N, S) at once; the decoder then runs ``rows_per_command``
        rows per command, command-major (rows n·k … n·k + k − 1 belong to command n)."""
        keep = attention_mask.bool()[:, None, None, :]  # (N, 1, 1, S)
        x = self._encode(input_ids, keep)
        cross = [F.linear(x, *L.ckv).chunk(2, dim=-1) for L in self._dec]  # per command, not per row
        return LeanDecodingState(cross, keep, rows_per_command)

    @torch.inference_mode()
    def step(self, state: "LeanDecodingState", tokens: torch.Tensor) -> torch.Tensor:
        """Feed ``tokens (B,)`` at the next position; log-probabilities (B, vocab) of what follows."""
        x = _embed(self._dec_emb, tokens[:, None], state.length)
        for i, L in enumerate(self._dec):
            q, k, v = F.linear(x, *L.qkv).chunk(3, dim=-1)
            k, v = state.append(i, k, v)
            x = _norm(x + F.linear(_attend(q, k, v, L.heads), *L.o), L.ln1)
            # a command's rows all read the same encoder states: its k rows are one query block
            ck, cv = state.cross[i]
            q = F.linear(x, *L.cq).reshape(ck.shape[0], -1, x.shape[-1])  # (N, k, H)
            c = _attend(q, ck, cv, L.heads, state.cross_mask).reshape(x.shape)
            x = _norm(x + F.linear(c, *L.co), L.ln2)
            x = _feed_forward(x, L)
        state.length += 1
        h = _norm(F.gelu(F.linear(x, *self._t)), self._tln)
        return F.linear(h, *self._out)[:, 0].float().log_softmax(-1)


class LeanDecodingState:
    """Cross-attention keys/values (N, S, H) of N commands with their padding mask, and the
    self-attention cache (B, t, H) of their B = N·k rows (command-major)."""

    def __init__(self, cross: list, cross_mask: Optional[torch.Tensor] = None, rows_per_command: Optional[int] = None):
        self.cross = cross
        self.cross_mask = cross_mask  # (N, 1, 1, S), None when unpadded (one command)
        self.rows_per_command = rows_per_command  # None: one command, all rows are its hypotheses
        self.keys: list[Optional[torch.Tensor]] = [None] * len(cross)
        self.values: list[Optional[torch.Tensor]] = [None] * len(cross)
        self.length = 0

    def append(self, i: int, k: torch.Tensor, v: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        """Layer ``i``'s cache grown by this step's keys/values (B, 1, H) → (B, t, H)."""
        if self.keys[i] is not None:
            k, v = torch.cat([self.keys[i], k], dim=1), torch.cat([self.values[i], v], dim=1)
        self.keys[i], self.values[i] = k, v
        return k, v

    def reorder(self, rows: torch.Tensor) -> None:
        """Keep the cache rows ``rows (B,)``: the hypotheses that survive a beam step, in their new order
        (a batch also drops the rows of finished commands this way)."""
        if self.rows_per_command is not None:  # a batch: keep the encoder states of the commands that stay
            k = self.rows_per_command
            commands = rows.view(-1, k)[:, 0] // k
            if len(commands) != self.cross[0][0].shape[0]:
                self.cross = [(ck.index_select(0, commands), cv.index_select(0, commands)) for ck, cv in self.cross]
                self.cross_mask = self.cross_mask.index_select(0, commands)
        self.keys = [None if k is None else k.index_select(0, rows) for k in self.keys]
        self.values = [None if v is None else v.index_select(0, rows) for v in self.values]
