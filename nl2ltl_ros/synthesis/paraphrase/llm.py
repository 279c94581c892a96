"""Paraphrasing with any OpenAI-compatible chat-completions endpoint (paper §IV-A.2).

Standard library only (``urllib``).  One request per source sentence with the
paper's prompt; the reply's numbered list is parsed into paraphrases.  HTTP
429 and 5xx, timeouts and connection errors are retried with exponential
backoff (honouring ``Retry-After``); a reply without a numbered list is a
:class:`LLMReplyError` and is not cached.  Successful replies are cached on
disk (:mod:`.cache`), so an interrupted run resumes where it stopped.
"""

from __future__ import annotations

import json
import re
import socket
import time
import urllib.error
import urllib.request
from typing import Callable, Optional

from ...ltl.ast import Formula
from ..config import LLMConfig
from .base import Paraphrase, ParaphraseError
from .cache import ReplyCache

_NUMBERED = re.compile(r"^\s*(?:\(?(\d{1,2})[.):]|-|\*)\s+(.+?)\s*$")
_RETRY_STATUS = {408, 409, 425, 429, 500, 502, 503, 504}


class LLMError(ParaphraseError):
    """The endpoint could not be used (after retries, or a non-retryable status)."""


class LLMReplyError(ParaphraseError):
    """The endpoint answered, but not with a numbered list of paraphrases."""


def parse_numbered_list(text: str) -> list[str]:
    """``1. foo\\n2) bar`` → ``["foo", "bar"]``; quotes and surrounding spaces removed."""
    items = []
    for line in text.splitlines():
        m = _NUMBERED.match(line)
        if m:
            item = m.group(2).strip().strip('"“”').strip()
            if item:
                items.append(item)
    return items


class LLMParaphraser:
    name = "llm"

    def __init__(self, config: LLMConfig, *, sleep: Callable[[float], None] = time.sleep):
        self.config = config.resolved()
        self.cache = ReplyCache(self.config.cache_dir)
        self.sleep = sleep
        self.requests = 0     # HTTP requests made (cache hits excluded)
        self.cache_hits = 0

    def prompt(self, source: str) -> str:
        return self.config.prompt.format(n=self.config.n_outputs, source=source)

    def _request(self, prompt: str) -> dict:
        c = self.config
        body = json.dumps({
            "model": c.model, "temperature": c.temperature, "max_tokens": c.max_tokens,
            "messages": [{"role": "user", "content": prompt}],
        }).encode("utf-8")
        headers = {"Content-Type": "application/json"}
        if c.api_key:
            headers["Authorization"] = f"Bearer {c.api_key}"
        req = urllib.request.Request(f"{c.base_url}/chat/completions", data=body, headers=headers, method="POST")
        with urllib.request.urlopen(req, timeout=c.timeout_s) as resp:
            return json.loads(resp.read().decode("utf-8"))

    def _complete(self, prompt: str) -> str:
        """The reply's text, retrying transient failures with backoff."""
        c, wait, last = self.config, self.config.backoff_s, ""
        for attempt in range(c.max_retries + 1):
            retry_after: Optional[float] = None
            try:
                self.requests += 1
                data = self._request(prompt)
                try:
                    return str(data["choices"][0]["message"]["content"])
                except (KeyError, IndexError, TypeError):
                    raise LLMReplyError(f"reply has no choices[0].message.content: {str(data)[:200]}") from None
            except urllib.error.HTTPError as e:
                last = f"HTTP {e.code}"
                if e.code not in _RETRY_STATUS:
                    raise LLMError(f"{c.base_url}: {last}: {e.read()[:200]!r}") from None
                header = e.headers.get("Retry-After") if e.headers else None
                retry_after = float(header) if header and header.replace(".", "", 1).isdigit() else None
            except (urllib.error.URLError, socket.timeout, TimeoutError, ConnectionError) as e:
                last = f"{type(e).__name__}: {getattr(e, 'reason', e)}"
            except json.JSONDecodeError as e:
                raise LLMReplyError(f"reply is not JSON: {e}") from None
            if attempt < c.max_retries:
                self.sleep(min(c.max_backoff_s, retry_after if retry_after is not None else wait))
                wait *= 2
        raise LLMError(f"{c.base_url}: gave up after {c.max_retries + 1} attempts ({last})")

    def paraphrase(self, source: str, formula: Formula, n: int) -> list[Paraphrase]:
        if n <= 0:
            return []
        c = self.config
        prompt = self.prompt(source)
        key = ReplyCache.key(url=c.base_url, model=c.model, temperature=c.temperature, prompt=prompt)
        outputs = self.cache.get(key)
        if outputs is None:
            outputs = parse_numbered_list(self._complete(prompt))
            if not outputs:
                raise LLMReplyError(f"no numbered list in the reply for {source!r}")
            self.cache.put(key, outputs, source=source, model=c.model)
        else:
            self.cache_hits += 1
        seen, out = set(), []
        for text in outputs:
            if text.lower() not in seen and text.lower() != source.lower():
                seen.add(text.lower())
                out.append(Paraphrase(text, formula))
        return out[:n]
