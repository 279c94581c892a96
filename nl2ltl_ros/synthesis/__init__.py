"""Synthetic English/LTL training data (paper §IV-A): back-translation + paraphrasing.

Plain Python: no torch, no rclpy.  Typical use::

    from nl2ltl_ros.domain import load_domain
    from nl2ltl_ros.synthesis import SynthesisConfig, synthesize, write_jsonl

    rows, report = synthesize(load_domain("cleanup"), SynthesisConfig(paraphraser="rules"))
    write_jsonl(rows, "cleanup-synth.jsonl")
    print(report.summary())
"""

from .backtranslate import BackTranslator, backtranslate
from .config import PAPER_PROMPT, LLMConfig, SynthesisConfig
from .pipeline import SynthesisReport, backtranslations, read_jsonl, synthesize, write_jsonl

__all__ = ["BackTranslator", "LLMConfig", "PAPER_PROMPT", "SynthesisConfig", "SynthesisReport",
           "backtranslate", "backtranslations", "read_jsonl", "synthesize", "write_jsonl"]
