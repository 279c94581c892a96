"""``nl2ltl-ros evaluate``: accuracy of a trained translator on labelled data."""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from .cmd_translate import add_decoding_arguments, translator_config

HELP = "exact/semantic/top-k accuracy of a trained model on a labelled JSON Lines file"


def add_arguments(p: argparse.ArgumentParser) -> None:
    add_decoding_arguments(p)
    p.add_argument("--data", required=True, type=Path, metavar="F.jsonl", help="rows with 'natural' and a gold formula")
    p.add_argument("--limit", type=int, default=None, help="only the first N rows")
    p.add_argument("--json", type=Path, default=None, metavar="OUT.json", help="also write the metrics as JSON")
    p.add_argument("--markdown", type=Path, default=None, metavar="OUT.md", help="also write a markdown table")
    p.add_argument("--domain", help="target domain of a lifted model (train --lifted): a name in config/domains or a "
                                    "YAML path; the data's labels are that domain's formulas")
    p.add_argument("--calibrate", action="store_true",
                   help="fit the confidence temperature and the target-error table on this labelled file and "
                        "save them in the model's manifest (use a dev set, not the data you report on)")


def run(args: argparse.Namespace) -> int:
    from ..translation import ModelLoadError, Translator, evaluate_model
    from ..translation.evaluation import metrics_markdown

    try:
        cfg = translator_config(args)
        tr = Translator.load(args.model, cfg, args.domain)
        if args.calibrate and tr.manifest.domain == "lifted":
            print("error: --calibrate fits a per-domain model's confidence; a lifted model's depends on the target "
                  "domain, so it is not saved", file=sys.stderr)
            return 2
        m = evaluate_model(args.model, args.data, decoding=cfg.decoding, top_k=cfg.top_k, beam_size=cfg.beam_size,
                           limit=args.limit, num_threads=cfg.num_threads, batch_size=cfg.batch_size, translator=tr)
    except ModelLoadError as e:
        print(f"error: {e}", file=sys.stderr)
        return 1
    except (ValueError, OSError) as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    if args.calibrate:
        from ..translation.calibration import calibrate_on_labelled

        cal = calibrate_on_labelled(args.model, args.data)
        print(f"calibration saved: temperature {cal['temperature']}, ECE {100 * cal['ece_before']:.1f}% -> "
              f"{100 * cal['ece_after']:.1f}% on {cal['n']} rows", file=sys.stderr)
    if args.json:
        args.json.write_text(json.dumps(m, indent=2) + "\n")
    if args.markdown:
        args.markdown.write_text(metrics_markdown(m))
    print(metrics_markdown(m))
    return 0
