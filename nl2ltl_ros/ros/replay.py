"""Answers remembered by (id, text): a resent request is answered once, a reused id is refused.

Pure Python (no rclpy), shared by both nodes.  An entry is *pending* from the
moment a request is accepted until its answer is stored, then *answered* for
``window_s`` seconds (and among the last ``max_entries``); after that the id is
free again.  The same id with the same text is a resend: while pending it is
dropped (one answer is on its way), once answered the stored answer is replayed
without redoing the work.  The same id with a different text is a conflict: the
caller answers it with status ``error`` ("id reused with a different command").
"""

from __future__ import annotations

import collections
import threading
import time
from typing import Any, Callable, Hashable, Optional

REPLAY_WINDOW_S = 600.0
REPLAY_ENTRIES = 1000

NEW, PENDING, REPLAY, CONFLICT = "new", "pending", "replay", "conflict"


class ReplayMemory:
    def __init__(self, window_s: float = REPLAY_WINDOW_S, max_entries: int = REPLAY_ENTRIES,
                 clock: Callable[[], float] = time.monotonic) -> None:
        self.window_s, self.max_entries, self._clock = window_s, max_entries, clock
        self._pending: dict[str, Hashable] = {}  # id -> the request's key (text, or a tuple of its parts)
        self._answered: collections.OrderedDict = collections.OrderedDict()  # id -> (text, answer, t)
        self._lock = threading.Lock()

    def claim(self, ident: str, text: Hashable) -> tuple[str, Optional[Any]]:
        """``(NEW, None)`` (now pending: call :meth:`finish`), ``(PENDING, None)``,
        ``(REPLAY, answer)`` or ``(CONFLICT, None)``."""
        with self._lock:
            self._expire()
            if ident in self._pending:
                return (PENDING, None) if self._pending[ident] == text else (CONFLICT, None)
            entry = self._answered.get(ident)
            if entry is not None:
                return (REPLAY, entry[1]) if entry[0] == text else (CONFLICT, None)
            self._pending[ident] = text
            return NEW, None

    def known(self, ident: str) -> bool:
        with self._lock:
            self._expire()
            return ident in self._pending or ident in self._answered

    def finish(self, ident: str, text: Hashable, answer: Optional[Any]) -> None:
        """Store ``answer`` for replay; ``None`` forgets the request (a retry redoes it)."""
        with self._lock:
            if self._pending.get(ident) == text:
                del self._pending[ident]
            if answer is None:
                return
            self._answered.pop(ident, None)
            self._answered[ident] = (text, answer, self._clock())
            while len(self._answered) > self.max_entries:
                self._answered.popitem(last=False)

    def _expire(self) -> None:
        cutoff = self._clock() - self.window_s
        while self._answered:
            ident, (_, _, t) = next(iter(self._answered.items()))
            if t >= cutoff:
                break
            del self._answered[ident]

    def __len__(self) -> int:
        with self._lock:
            return len(self._answered) + len(self._pending)


class SampleDedupe:
    """Remembers the last ``size`` samples by (publisher gid, sequence number): a latched
    publisher's sample reaches both of a topic's subscriptions (volatile and transient-local)."""

    def __init__(self, size: int = 4096) -> None:
        self._seen: collections.OrderedDict = collections.OrderedDict()
        self._size = size
        self._lock = threading.Lock()

    def first(self, info: Any) -> bool:
        try:
            key = (bytes(info["publisher_gid"]["data"]), info["publication_sequence_number"])
        except (KeyError, TypeError):
            return True  # no sample identity: do not drop anything
        with self._lock:
            if key in self._seen:
                return False
            self._seen[key] = None
            while len(self._seen) > self._size:
                self._seen.popitem(last=False)
            return True
