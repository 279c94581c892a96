"""``nl2ltl-ros translate``: natural-language commands → LTL with a trained model."""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from typing import Iterable, Iterator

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


#: rows translated (and written) at a time with --input: memory stays bounded by this, not the file
STREAM_ROWS = 512


def _rows(path: Path) -> Iterator[str]:
    """The ``natural`` field of each row of a JSON Lines file, read lazily (ValueError naming the line)."""
    from ..translation.data import iter_jsonl

    return (str(row.get("natural", "")) for row in iter_jsonl(path))


def _chunks(items: Iterable[str], size: int) -> Iterator[list[str]]:
    chunk: list[str] = []
    for item in items:
        chunk.append(item)
        if len(chunk) >= size:
            yield chunk
            chunk = []
    if chunk:
        yield chunk


def run(args: argparse.Namespace) -> int:
    from ..translation import ModelLoadError, Translator

    if (args.text is None) == (args.input is None):
        print("error: give either TEXT or --input F.jsonl", file=sys.stderr)
        return 2
    try:
        cfg = translator_config(args)
        if args.input is not None and not args.input.is_file():
            raise FileNotFoundError(f"no input file {args.input}")
        tr = Translator.load(args.model, cfg, args.domain)
    except ModelLoadError as e:
        print(f"error: {e}", file=sys.stderr)
        return 1
    except (ValueError, OSError) as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    if args.input is None:
        result = tr.translate_batch([args.text])[0]
        print(json.dumps(result.to_dict(), indent=2))
        return 0 if result.formula is not None else 1
    # streamed: each chunk of rows is translated and written (and flushed) before the next is read
    done = bad = 0
    try:
        out = open(args.output, "w", encoding="utf-8") if args.output else sys.stdout
    except OSError as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    try:
        for texts in _chunks(_rows(args.input), STREAM_ROWS):
            for r in tr.translate_batch(texts):
                out.write(json.dumps(r.to_dict()) + "\n")
                done += 1
                bad += r.formula is None
            out.flush()
    except (ValueError, OSError) as e:  # a bad row further down: what came before is written
        print(f"error: {e} ({done} results written before it)", file=sys.stderr)
        return 2
    finally:
        if args.output:
            out.close()
    print(f"{done} commands, {bad} errors", file=sys.stderr)
    return 0
