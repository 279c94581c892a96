"""``nl2ltl-ros train --lifted --domains D ... --out M``: the domain-independent lifted model."""

from __future__ import annotations

import argparse
import sys

#: default step ceiling of a lifted training.  Training stops by steps, never by the clock unless
#: --max-minutes asks, so the model is the same whatever the machine's load (only the minutes vary).
#: The corpus (~28k rows with the pattern catalogue) is seen about 1.1 times.
LIFTED_MAX_STEPS = 1000


def run_lifted(args: argparse.Namespace) -> int:
    from ..translation.lifted_model import train_lifted
    from .cmd_train import train_and_report

    if not args.domains:
        print("error: --lifted needs --domains D [D ...] (the source domains of the lifted corpus)", file=sys.stderr)
        return 2
    if args.domain or args.train:
        print("error: --lifted synthesizes its own corpus: give --domains, not --domain/--train", file=sys.stderr)
        return 2
    options = dict(base_model=args.base_model, max_minutes=args.max_minutes, batch_size=args.batch_size,
                   decoder_layers=args.decoder_layers, num_threads=args.threads, patience=args.patience,
                   validation_fraction=args.validation_fraction, progress=not args.quiet)
    if args.epochs is not None:
        options["epochs"] = args.epochs
    else:
        options["max_steps"] = args.max_steps or LIFTED_MAX_STEPS
    if args.lr is not None:
        options["learning_rate"] = args.lr
    return train_and_report(lambda: train_lifted(args.domains, args.out, seed=args.seed, **options),
                            lambda res: {"lifted": True, "sources": list(args.domains)})
