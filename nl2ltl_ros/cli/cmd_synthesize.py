"""``nl2ltl-ros synthesize``: build a synthetic English/LTL corpus for a domain."""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

HELP = "synthesize English/LTL training data (back-translation + paraphrasing)"


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("--domain", required=True, help="domain name (drone, cleanup, pick) or YAML path")
    p.add_argument("--out", required=True, type=Path, help="output JSON Lines file")
    p.add_argument("--paraphraser", choices=("none", "rules", "llm"), default="rules",
                   help="none: back-translation only; rules: offline augmenter (default); llm: chat endpoint")
    p.add_argument("--per-sentence", type=int, default=10, metavar="N", help="paraphrases per sentence (10)")
    p.add_argument("--seed", type=int, default=0, metavar="S", help="random seed of the rules paraphraser")
    p.add_argument("--noise", type=float, default=0.1, help="share of rules paraphrases with user noise (0.1)")
    p.add_argument("--backtranslation", choices=("auto", "rules", "templates"), default="auto",
                   help="auto: the domain's human templates where present, else rule-based")
    p.add_argument("--no-backtranslation-rows", action="store_true",
                   help="write paraphrases only, not the back-translated sentences")
    g = p.add_argument_group("llm paraphraser (flags override NL2LTL_LLM_* / OPENAI_* environment)")
    g.add_argument("--llm-base-url", help="e.g. http://localhost:8000/v1")
    g.add_argument("--llm-model")
    g.add_argument("--llm-api-key")
    g.add_argument("--llm-cache", type=Path, help="reply cache folder (default ~/.cache/nl2ltl_ros/llm)")
    g.add_argument("--llm-timeout", type=float, default=60.0, help="seconds per request (60)")
    g.add_argument("--llm-retries", type=int, default=5, help="retries per request (5)")
    p.add_argument("--report", type=Path, help="also write the summary as JSON here")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")


def run(args: argparse.Namespace) -> int:
    from ..domain import DomainError, load_domain
    from ..synthesis import LLMConfig, SynthesisConfig, synthesize, write_jsonl
    from ..synthesis.realise import TemplateError

    try:
        domain = load_domain(args.domain)
        llm = None
        if args.paraphraser == "llm":
            extra = {"cache_dir": args.llm_cache} if args.llm_cache else {}
            llm = LLMConfig(base_url=args.llm_base_url, model=args.llm_model, api_key=args.llm_api_key,
                            timeout_s=args.llm_timeout, max_retries=args.llm_retries, **extra).resolved()
        config = SynthesisConfig(paraphraser=args.paraphraser, per_sentence=args.per_sentence, seed=args.seed,
                                 noise=args.noise, llm=llm, backtranslation=args.backtranslation,
                                 keep_backtranslation=not args.no_backtranslation_rows)
        rows, report = synthesize(domain, config, progress=not args.no_progress)
    except (DomainError, TemplateError, ValueError) as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    if not rows:
        print("error: no row passed the quality gates", file=sys.stderr)
        print(report.summary(), file=sys.stderr)
        return 1
    write_jsonl(rows, args.out)
    if args.report:
        args.report.parent.mkdir(parents=True, exist_ok=True)
        args.report.write_text(json.dumps(report.to_dict(), indent=2) + "\n", encoding="utf-8")
    print(report.summary())
    print(f"  wrote {args.out}")
    return 1 if report.paraphrase_failures and report.paraphrase_failures == report.backtranslated_sentences else 0
