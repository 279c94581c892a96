"""``nl2ltl-ros train --lifted --domains D ... --out M``: the domain-independent lifted model."""

from __future__ import annotations

import argparse
import json
import sys

#: default step ceiling and wall-clock cap of a lifted training (the held-out benchmark's settings):
#: 450 steps take 7-11 minutes at one torch thread on a busy 2-core CPU
LIFTED_MAX_STEPS = 450
LIFTED_MAX_MINUTES = 9.5


def run_lifted(args: argparse.Namespace) -> int:
    from ..domain import DomainError
    from ..translation import ModelLoadError
    from ..translation.lifted_model import train_lifted

    if not args.domains:
        print("error: --lifted needs --domains D [D ...] (the source domains of the lifted corpus)", file=sys.stderr)
        return 2
    if args.domain or args.train:
        print("error: --lifted synthesizes its own corpus: give --domains, not --domain/--train", file=sys.stderr)
        return 2
    options = dict(base_model=args.base_model, max_minutes=args.max_minutes or LIFTED_MAX_MINUTES, batch_size=args.batch_size,
                   decoder_layers=args.decoder_layers, num_threads=args.threads, patience=args.patience,
                   validation_fraction=args.validation_fraction, progress=not args.quiet)
    if args.epochs is not None:
        options["epochs"] = args.epochs
    else:
        options["max_steps"] = args.max_steps or LIFTED_MAX_STEPS
    if args.lr is not None:
        options["learning_rate"] = args.lr
    try:
        res = train_lifted(args.domains, args.out, seed=args.seed, **options)
    except (ValueError, DomainError) as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    except ModelLoadError as e:
        print(f"error: {e}", file=sys.stderr)
        return 1
    v = res.manifest.training.get("validation") or {}
    print(json.dumps({"status": res.status.value, "model_dir": str(res.model_dir), "lifted": True,
                      "sources": list(args.domains), "steps": res.steps,
                      "best_step": res.manifest.training.get("best_step"), "validation_exact": v.get("best_exact"),
                      "seconds": round(res.seconds, 1), "examples": res.examples}, indent=2))
    return 0
