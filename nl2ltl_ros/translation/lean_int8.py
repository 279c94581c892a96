"""int8 Linear layers for :class:`~.lean_bert.LeanBert2Bert` (precision ``int8``).

Why: on a CPU without fast bfloat16 (AVX2 only) a decoding step of a few rows is memory-bound on the
Linear weights (15 MB of float32 in the decoder), and the encoder's GEMMs are small enough that fbgemm's
int8 kernels beat its float32 and float16 ones.  int8 weights are a quarter of float32's bytes and half
of float16's.

Formulation (fbgemm's dynamic quantisation, packed once at load): each weight row ``o`` (an output
channel) is stored as ``q[o] = round(W[o] / s_o)`` in int8 with ``s_o = max|W[o]| / 127``; at each call
the input ``x`` (all rows of the call together) is quantised to 7-bit unsigned integers with one scale
and zero point from its min and max (``reduce_range``: AVX2's 8-bit multiply-adds would saturate on full
8-bit inputs), the product is summed in int32 and scaled back to float32, then the float32 bias (and GELU)
are applied.  LayerNorm, softmax, attention, the embeddings and the output projection to the label
vocabulary stay float32 (``LeanBert2Bert`` builds the decoder in float32 and :func:`to_int8` swaps its
Linear layers; the encoder it builds with float16 weights).

Because the input scale is shared by the rows of a call, a command's scores can move by a little with the
commands batched beside it; ``precision: auto`` rechecks near ties in float32 (``recheck_margin``), which
is what keeps its top answers as float32's.

Measured (golden-dev, ``train`` defaults' models, trie, beam 5, 1 thread, AMD EPYC AVX2): int8 alone gave
float32's top answer for 1,260 of 1,262 drone, 747 of 749 cleanup and 144 of 144 pick commands (the
others' best two formulas within 0.7 nats), top-answer scores within 0.2 nats (p99 0.05); with the recheck
(auto) all of them, 1-3% of the commands decoded twice.  Interleaved at load 3
(``benchmarks/results/translator/latency_precisions.md``): one command p50 47 ms wall / 31.6 ms CPU
against float16's 60 / 33.9 and float32's 89 / 64; batches 98.5 commands per CPU second against 82.6 and
80.2 (auto, with its rechecks: 52 / 33.4 ms, 89.5).
"""

from __future__ import annotations

import functools
import warnings

import torch
import torch.nn.functional as F


def direct_op(name: str):
    """``torch.ops.quantized.<name>``'s C++ entry.  The op takes packed weights (a torchbind object),
    so its Python ``__call__`` (packet and overload alike) first checks every argument for fake script
    objects, for tracing: ~10 µs a call, about 1 ms of a command's 25 here.  Eager calls with real
    packed weights skip that; where torch has no such attribute (or no such op), the overload or None."""
    try:
        overload = getattr(torch.ops.quantized, name).default
    except (AttributeError, RuntimeError):
        return None
    return getattr(overload, "_op", overload)


_LINEAR_INT8 = direct_op("linear_dynamic")


@functools.lru_cache(maxsize=1)
def fbgemm_int8() -> bool:
    """True when fbgemm's dynamic int8 linear works here (x86 torch builds; not measured elsewhere)."""
    if "fbgemm" not in torch.backends.quantized.supported_engines:
        return False
    try:
        w = torch.tensor([[1.0, -1.0], [0.5, 0.25]])
        y = Int8Linear(w, torch.zeros(2))(torch.tensor([[2.0, 1.0]]))
        return abs(float(y[0, 0]) - 1.0) < 0.05 and abs(float(y[0, 1]) - 1.25) < 0.05
    except (AttributeError, RuntimeError, NotImplementedError, TypeError):  # TypeError: no such op here
        return False


class Int8Linear:
    """``x W^T + b`` (then GELU if ``gelu``) with ``W`` per-output-channel int8, packed once (fbgemm);
    float32 input, bias and output."""

    def __init__(self, w: torch.Tensor, b: torch.Tensor, gelu: bool = False):
        w = w.detach().float().contiguous()
        scale = (w.abs().amax(dim=1) / 127.0).clamp_min(1e-12).double()
        zero = torch.zeros(w.shape[0], dtype=torch.long)
        before = torch.backends.quantized.engine
        with warnings.catch_warnings():  # quantized tensors are deprecated in torch 2.x; the ops still ship
            warnings.simplefilter("ignore")
            torch.backends.quantized.engine = "fbgemm"  # packed weights keep the engine they were made for
            try:
                q = torch.quantize_per_channel(w, scale, zero, 0, torch.qint8)
                self.packed = torch.ops.quantized.linear_prepack(q, b.detach().float().contiguous())
            finally:
                torch.backends.quantized.engine = before
        self.gelu = gelu

    def __call__(self, x: torch.Tensor) -> torch.Tensor:
        y = _LINEAR_INT8(x, self.packed, True)  # reduce_range: 7-bit inputs (AVX2)
        return F.gelu(y) if self.gelu else y


def _swap(dense) -> Int8Linear:
    """An int8 copy of a float32 ``lean_bert._Dense`` (its weights ``w``, bias ``b`` and ``gelu``)."""
    return Int8Linear(dense.w, dense.b, dense.gelu)


def to_int8(lean) -> None:
    """Make the decoder of a ``LeanBert2Bert`` built for int8 int8, in place: the decoder layers' Linear
    layers (projections, cross-attention, feed-forward) and the LM head's transform become int8.  The
    encoder is built with float16 weights (fbgemm, float32 arithmetic, as precision float16), and the
    output projection onto the (few dozen) label words stays float32, so scores are not rounded last.

    Not the encoder in int8: it runs once per command over all its tokens (a padded batch: all its
    commands' tokens) with one input scale per call, and its feed-forward inputs have outlier channels
    (up to 24 against a median of 0.3 measured on pick); int8 there moved top-answer scores by up to
    1.9 nats and turned 5 of 144 pick answers, against 1 with the decoder alone (0.14 nats), for 10%
    more speed."""
    for layer in lean._dec:
        for name in ("qkv", "o", "cq", "ckv", "co", "ff1", "ff2"):
            setattr(layer, name, _swap(getattr(layer, name)))
    lean._t = _swap(lean._t)
