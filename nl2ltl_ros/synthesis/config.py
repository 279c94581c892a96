"""Configuration of the synthesis pipeline (CLI flags fill these)."""

from __future__ import annotations

import os
from dataclasses import dataclass, field
from pathlib import Path
from typing import Optional

PARAPHRASERS = ("none", "rules", "llm")
BACKTRANSLATION_MODES = ("auto", "rules", "templates")

#: the paper's prompt (§IV-A.2); ``{n}`` is the number of outputs asked for
PAPER_PROMPT = ("Rephrase the source sentence in {n} different ways. "
                "Make the outputs as diverse as possible.\n\nSource: {source}\n\nOutputs:")


def _default_cache_dir() -> Path:
    base = os.environ.get("XDG_CACHE_HOME") or str(Path.home() / ".cache")
    return Path(base) / "nl2ltl_ros" / "llm"


@dataclass(frozen=True)
class LLMConfig:
    """An OpenAI-compatible chat-completions endpoint.

    Unset fields are read from the environment: ``NL2LTL_LLM_BASE_URL`` or
    ``OPENAI_BASE_URL``; ``NL2LTL_LLM_MODEL`` or ``OPENAI_MODEL``;
    ``NL2LTL_LLM_API_KEY`` or ``OPENAI_API_KEY`` (a key is optional for local servers).
    """

    base_url: Optional[str] = None
    model: Optional[str] = None
    api_key: Optional[str] = None
    n_outputs: int = 10
    temperature: float = 1.0
    max_tokens: int = 800
    timeout_s: float = 60.0
    max_retries: int = 5
    backoff_s: float = 1.0         # first wait; doubles each retry (or the server's Retry-After)
    max_backoff_s: float = 60.0
    cache_dir: Path = field(default_factory=_default_cache_dir)
    prompt: str = PAPER_PROMPT

    def resolved(self) -> "LLMConfig":
        """This config with environment defaults filled in; a clear error if unusable."""
        env = os.environ.get
        base = self.base_url or env("NL2LTL_LLM_BASE_URL") or env("OPENAI_BASE_URL")
        model = self.model or env("NL2LTL_LLM_MODEL") or env("OPENAI_MODEL")
        key = self.api_key or env("NL2LTL_LLM_API_KEY") or env("OPENAI_API_KEY")
        if not base:
            raise ValueError("LLM paraphraser needs a base URL (--llm-base-url or NL2LTL_LLM_BASE_URL)")
        if not model:
            raise ValueError("LLM paraphraser needs a model name (--llm-model or NL2LTL_LLM_MODEL)")
        if self.n_outputs < 1 or self.max_retries < 0 or self.timeout_s <= 0:
            raise ValueError("LLMConfig: n_outputs ≥ 1, max_retries ≥ 0 and timeout_s > 0 required")
        if "{source}" not in self.prompt:
            raise ValueError("LLMConfig.prompt must contain {source}")
        return LLMConfig(base_url=base.rstrip("/"), model=model, api_key=key, n_outputs=self.n_outputs,
                         temperature=self.temperature, max_tokens=self.max_tokens,
                         timeout_s=self.timeout_s, max_retries=self.max_retries,
                         backoff_s=self.backoff_s, max_backoff_s=self.max_backoff_s,
                         cache_dir=Path(self.cache_dir), prompt=self.prompt)


@dataclass(frozen=True)
class SynthesisConfig:
    """What ``synthesize`` produces.

    ``per_sentence``: paraphrases asked for per back-translated sentence (the
    paper asked GPT-3 for 10).  ``noise``: probability that a rules paraphrase
    carries user noise.  ``backtranslation``: ``auto`` uses a structure's human
    templates where the domain YAML has them, the rule-based translator
    elsewhere; ``rules``/``templates`` force one (``templates`` falls back to
    rules for structures without templates).
    """

    paraphraser: str = "rules"
    per_sentence: int = 10
    seed: int = 0
    noise: float = 0.1
    llm: Optional[LLMConfig] = None
    backtranslation: str = "auto"
    keep_backtranslation: bool = True   # also write the back-translated sentences as rows

    def __post_init__(self) -> None:
        if self.paraphraser not in PARAPHRASERS:
            raise ValueError(f"paraphraser must be one of {PARAPHRASERS}, got {self.paraphraser!r}")
        if self.backtranslation not in BACKTRANSLATION_MODES:
            raise ValueError(f"backtranslation must be one of {BACKTRANSLATION_MODES}, got {self.backtranslation!r}")
        if self.per_sentence < 0:
            raise ValueError(f"per_sentence must be ≥ 0, got {self.per_sentence}")
        if not 0.0 <= self.noise <= 1.0:
            raise ValueError(f"noise must be in [0, 1], got {self.noise}")
