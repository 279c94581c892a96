"""``nl2ltl-ros translate``: natural-language commands → LTL with a trained model."""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

HELP = "translate a command (or a JSON Lines file of commands) to LTL with a trained model"


def add_decoding_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("--model", required=True, type=Path, metavar="MODEL_DIR")
    p.add_argument("--decoding", choices=["trie", "grammar", "none"], default="trie")
    p.add_argument("--top-k", type=int, default=5)
    p.add_argument("--beam-size", type=int, default=None, help="default: max(top-k, 1)")
    p.add_argument("--threads", type=int, default=1,
                   help="torch CPU threads (default 1: fastest on a busy machine; 2+ only on idle cores)")
    p.add_argument("--batch-size", type=int, default=32, help="commands per batched forward pass (--input, evaluate)")


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("text", nargs="?", help="the command (omit with --input)")
    add_decoding_arguments(p)
    p.add_argument("--threshold", type=float, default=0.5, help="confidence below which the status is 'clarify'")
    p.add_argument("--input", type=Path, metavar="F.jsonl", help="rows with 'natural'")
    p.add_argument("--output", type=Path, metavar="F.jsonl", help="one result row per input row (default stdout)")
    p.add_argument("--domain", help="target domain (name in config/domains or a YAML path); needed by a lifted model "
                                    "(train --lifted), which works for domains it was never trained on")


def run(args: argparse.Namespace) -> int:
    from ..translation import ModelLoadError, Translator, TranslatorConfig
    from ..translation.data import read_jsonl

    if (args.text is None) == (args.input is None):
        print("error: give either TEXT or --input F.jsonl", file=sys.stderr)
        return 2
    try:
        cfg = TranslatorConfig(decoding=args.decoding, top_k=args.top_k, beam_size=args.beam_size or args.top_k,
                               confidence_threshold=args.threshold, num_threads=args.threads,
                               batch_size=args.batch_size).validate()
        tr = Translator.load(args.model, cfg, args.domain)
        texts = [args.text] if args.input is None else [str(r.get("natural", "")) for r in read_jsonl(args.input)]
    except ModelLoadError as e:
        print(f"error: {e}", file=sys.stderr)
        return 1
    except (ValueError, OSError) as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    results = tr.translate_batch(texts)
    if args.input is None:
        print(json.dumps(results[0].to_dict(), indent=2))
        return 0 if results[0].formula is not None else 1
    out = open(args.output, "w", encoding="utf-8") if args.output else sys.stdout
    try:
        for r in results:
            out.write(json.dumps(r.to_dict()) + "\n")
    finally:
        if args.output:
            out.close()
    bad = sum(r.formula is None for r in results)
    print(f"{len(results)} commands, {bad} errors", file=sys.stderr)
    return 0
