"""The ``nl2ltl-ros`` command line.

Each subcommand is a module ``cmd_<name>.py`` in this package exposing
``HELP`` (one line), ``add_arguments(parser)`` and ``run(args) -> int``.
Modules are discovered, so adding a subcommand touches no shared file.  Keep
heavy imports (torch, casadi, rclpy) inside ``run`` so ``--help`` stays fast.
Exit codes: 0 success, 1 failure of the job, 2 bad input.
"""

from __future__ import annotations

import argparse
import importlib
import pkgutil
import sys
from typing import Optional, Sequence

from .. import __version__


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="nl2ltl-ros",
        description="Natural-language robot commands to LTL formulas and planned trajectories.",
    )
    parser.add_argument("--version", action="version", version=f"nl2ltl-ros {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    sub.required = True
    for info in sorted(pkgutil.iter_modules(__path__), key=lambda m: m.name):
        if not info.name.startswith("cmd_"):
            continue
        mod = importlib.import_module(f"{__name__}.{info.name}")
        name = info.name[len("cmd_") :].replace("_", "-")
        p = sub.add_parser(name, help=mod.HELP, description=mod.HELP)
        mod.add_arguments(p)
        p.set_defaults(_run=mod.run)
    return parser


def main(argv: Optional[Sequence[str]] = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        return int(args._run(args) or 0)
    except KeyboardInterrupt:
        return 130
    except BrokenPipeError:  # `nl2ltl-ros domains | head`: the reader left, which is no error of ours
        import os

        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())  # no second error at exit
        return 0


if __name__ == "__main__":
    sys.exit(main())
