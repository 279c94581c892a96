"""The decoding state of :class:`~.lean_bert.LeanBert2Bert`: encoder keys/values and the self-attention cache."""

from __future__ import annotations

from typing import Optional

import torch


class LeanDecodingState:
    """Cross-attention keys/values (N, heads, S, d) of N commands with their padding mask, and the
    self-attention cache (B, heads, t, d) of their B = N·k rows (command-major)."""

    def __init__(self, cross: list, cross_mask: Optional[torch.Tensor] = None, rows_per_command: Optional[int] = None):
        self.cross = cross
        self.cross_mask = cross_mask  # (N, 1, 1, S), None when unpadded (one command)
        self.rows_per_command = rows_per_command  # None: one command, all rows are its hypotheses
        self.keys: list[Optional[torch.Tensor]] = [None] * len(cross)
        self.values: list[Optional[torch.Tensor]] = [None] * len(cross)
        self.length = 0

    def append(self, i: int, k: torch.Tensor, v: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        """Layer ``i``'s cache grown by this step's keys/values (B, heads, n, d) → (B, heads, t, d)."""
        if self.keys[i] is not None:
            k, v = torch.cat([self.keys[i], k], dim=2), torch.cat([self.values[i], v], dim=2)
        self.keys[i], self.values[i] = k, v
        return k, v

    def reorder(self, rows: torch.Tensor, cache_rows: Optional[torch.Tensor] = None) -> None:
        """Keep the hypotheses ``rows (B,)`` (indices among the command-major rows) that survive a beam
        step, in their new order (a batch also drops the rows of finished commands this way).
        ``cache_rows``: the cache row of each when the cache holds fewer rows than that (after a first
        step that ran one row per command, as its k rows were still copies); default ``rows``."""
        if self.rows_per_command is not None:  # a batch: keep the encoder states of the commands that stay
            k = self.rows_per_command
            commands = rows.view(-1, k)[:, 0] // k
            if len(commands) != self.cross[0][0].shape[0]:
                self.cross = [(ck.index_select(0, commands), cv.index_select(0, commands)) for ck, cv in self.cross]
                self.cross_mask = self.cross_mask.index_select(0, commands)
        idx = rows if cache_rows is None else cache_rows
        self.keys = [None if k is None else k.index_select(0, idx) for k in self.keys]
        self.values = [None if v is None else v.index_select(0, idx) for v in self.values]
