"""Paraphrasers behind one interface (:class:`~.base.Paraphraser`): ``none``, ``rules``, ``llm``."""

from __future__ import annotations

from ...domain import Domain
from ..config import SynthesisConfig
from .base import NoParaphraser, Paraphrase, ParaphraseError, Paraphraser
from .rules import RulesConfig, RulesParaphraser


def make_paraphraser(domain: Domain, config: SynthesisConfig) -> Paraphraser:
    """The paraphraser ``config.paraphraser`` names, configured for ``domain``."""
    if config.paraphraser == "none":
        return NoParaphraser()
    if config.paraphraser == "rules":
        return RulesParaphraser(domain, RulesConfig(seed=config.seed, noise=config.noise))
    from ..config import LLMConfig
    from .llm import LLMParaphraser

    return LLMParaphraser(config.llm or LLMConfig())


__all__ = ["NoParaphraser", "Paraphrase", "ParaphraseError", "Paraphraser", "RulesConfig",
           "RulesParaphraser", "make_paraphraser"]
