"""``nl2ltl-ros translate``: natural-language commands → LTL with a trained model."""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

HELP = "translate a command (or a JSON Lines file of commands) to LTL with a trained model"


# Flag names the README documents that differ from TranslatorConfig's field names.
ALIASES = {"num_threads": ["--threads"], "confidence_threshold": ["--threshold"]}
NOTES = {"beam_size": "--top-k's value when only that is given",
         "num_threads": "1 is fastest on a busy machine, 2+ only on idle cores"}


def add_decoding_arguments(p: argparse.ArgumentParser) -> None:
    """``--model`` and one flag per TranslatorConfig field (help and range from its metadata)."""
    from ..config_meta import add_arguments as add_config_arguments
    from ..translation.config import TranslatorConfig  # no torch: models load inside run

    p.add_argument("--model", required=True, type=Path, metavar="MODEL_DIR")
    g = p.add_argument_group("translator settings (TranslatorConfig)")
    add_config_arguments(g, TranslatorConfig, aliases=ALIASES, notes=NOTES)


def translator_config(args: argparse.Namespace):
    """The validated TranslatorConfig the flags ask for; ValueError (one line) on a bad value."""
    from ..config_meta import args_changes
    from ..translation.config import TranslatorConfig

    changes = args_changes(args, TranslatorConfig)  # range problems first, in the metadata's words
    if "top_k" in changes and "beam_size" not in changes:
        changes["beam_size"] = changes["top_k"]  # a beam narrower than top-k could not fill it
    return TranslatorConfig(**changes).validate()


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("text", nargs="?", help="the command (omit with --input)")
    add_decoding_arguments(p)
    p.add_argument("--input", type=Path, metavar="F.jsonl", help="rows with 'natural'")
    p.add_argument("--output", type=Path, metavar="F.jsonl", help="one result row per input row (default stdout)")
    p.add_argument("--domain", help="target domain (name in config/domains or a YAML path); needed by a lifted model "
                                    "(train --lifted), which works for domains it was never trained on")


def run(args: argparse.Namespace) -> int:
    from ..translation import ModelLoadError, Translator
    from ..translation.data import read_jsonl

    if (args.text is None) == (args.input is None):
        print("error: give either TEXT or --input F.jsonl", file=sys.stderr)
        return 2
    try:
        cfg = translator_config(args)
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
