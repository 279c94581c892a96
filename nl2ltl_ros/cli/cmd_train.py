"""``nl2ltl-ros train``: fine-tune a natural-language → LTL translator."""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

HELP = "fine-tune a seq2seq translator (embedded MiniLM or any seq2seq model) on a JSON Lines corpus"


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("--domain", help="drone, cleanup, pick, or a domain name from config/domains (required unless --lifted)")
    p.add_argument("--train", type=Path, metavar="FILE.jsonl",
                   help="rows with 'natural' and 'canonical' or 'raw_ltl' (required unless --lifted)")
    p.add_argument("--lifted", action="store_true",
                   help="train one domain-independent lifted model on a corpus synthesized from --domains "
                        "and the pattern library; it translates for any domain (translate --domain D)")
    p.add_argument("--domains", nargs="+", metavar="D", help="with --lifted: source domains (names or YAML paths)")
    p.add_argument("--out", required=True, type=Path, metavar="MODEL_DIR", help="where to save the model")
    p.add_argument("--base-model", default="embedded", help="'embedded' (MiniLM, offline), a model folder or a hub id")
    p.add_argument("--labels", choices=["raw", "canonical"], default="raw", help="decoder target syntax")
    g = p.add_mutually_exclusive_group()
    g.add_argument("--max-steps", type=int, default=None,
                   help="step ceiling (default: derived from the corpus size; training stops earlier when "
                        "the validation score stops improving)")
    g.add_argument("--epochs", type=float, default=None, help="step ceiling as passes over the corpus")
    p.add_argument("--validation-fraction", type=float, default=0.1,
                   help="share of the training corpus held out (stratified by formula) to pick the best "
                        "checkpoint and stop early; 0 = no validation, train the whole ceiling")
    p.add_argument("--patience", type=int, default=4, help="evaluations without a new best before stopping")
    p.add_argument("--average-weights", action=argparse.BooleanOptionalAction, default=True,
                   help="score, keep and save a moving average of the weights (over ~1/5 of the step ceiling)")
    p.add_argument("--length-buckets", action=argparse.BooleanOptionalAction, default=False,
                   help="batches of similar length in random order: fewer padding tokens per step (off by default: "
                        "the one drone run with it scored 76.0 against 82.7)")
    p.add_argument("--max-minutes", type=float, default=None, help="stop cleanly after this much training time")
    p.add_argument("--batch-size", type=int, default=32)
    p.add_argument("--lr", type=float, default=None, help="learning rate (default 1.5e-4; a warm start "
                                                                 "trains at --warm-lr-scale times it)")
    p.add_argument("--decoder-layers", type=int, default=2, help="embedded model: decoder depth (1-6)")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--threads", type=int, default=None, help="torch CPU threads (1 is best on a busy machine)")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    from ..config_meta import add_arguments as add_config_arguments, documented
    from ..translation.config import TrainConfig  # no torch: it loads inside run

    # the fields declared with help and a range get flags generated from it; the older ones above are hand-written
    add_config_arguments(p.add_argument_group("TrainConfig settings (warm start, checkpoint rule, regularisers)"),
                         TrainConfig, documented(TrainConfig))


def run(args: argparse.Namespace) -> int:
    from ..translation import TrainConfig, train

    if args.lifted and args.init_from:
        print("error: --init-from warm-starts a per-domain model, not --lifted", file=sys.stderr)
        return 2
    if args.init_from and args.base_model != "embedded":
        print("error: give --init-from or --base-model, not both (a warm start keeps its model's base)", file=sys.stderr)
        return 2
    if args.lifted:
        from .lifted_train import run_lifted

        return run_lifted(args)
    if not args.domain or not args.train:
        print("error: --domain and --train are required (or --lifted --domains D ...)", file=sys.stderr)
        return 2
    from ..config_meta import args_changes, documented

    generated = documented(TrainConfig)
    try:
        settings = {k: v for k, v in args_changes(args, TrainConfig).items() if k in generated}
    except ValueError as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    cfg = TrainConfig(**settings, domain=args.domain, train_file=args.train, out_dir=args.out, base_model=args.base_model,
                      labels=args.labels, max_steps=args.max_steps, max_minutes=args.max_minutes,
                      batch_size=args.batch_size, decoder_layers=args.decoder_layers, seed=args.seed, num_threads=args.threads,
                      validation_fraction=args.validation_fraction, patience=args.patience, progress=not args.quiet,
                      average_weights=args.average_weights, length_buckets=args.length_buckets)
    if args.epochs is not None:
        cfg.epochs = args.epochs
    if args.lr is not None:
        cfg.learning_rate = args.lr
    return train_and_report(lambda: train(cfg), lambda res: {"epochs": round(res.epochs, 2),
                                                              "final_loss": res.final_loss})


def train_and_report(start, extra=lambda res: {}) -> int:
    """Run ``start()`` (a training) and print its summary as JSON; the exit code of the CLI.

    Bad data or settings (ValueError, DomainError) exit 2 and a model that cannot be loaded exits
    1, each with one ``error:`` line.  ``extra(res)`` adds fields to the summary.
    """
    from ..domain import DomainError
    from ..translation import ModelLoadError

    try:
        res = start()
    except (ValueError, DomainError) as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    except ModelLoadError as e:
        print(f"error: {e}", file=sys.stderr)
        return 1
    v = res.manifest.training.get("validation") or {}
    print(json.dumps({"status": res.status.value, "model_dir": str(res.model_dir), **extra(res), "steps": res.steps,
                      "best_step": res.manifest.training.get("best_step"), "validation_exact": v.get("best_exact"),
                      "seconds": round(res.seconds, 1), "examples": res.examples}, indent=2))
    return 0
