"""The one ``main`` of every node: init, build, spin until Ctrl-C or shutdown, clean exit codes.

``run_node(factory, name)`` is a console script's whole body::

    def main(args=None) -> int:
        return run_node(PlannerNode, "planner_node", args)

Exit codes: 0 after Ctrl-C/shutdown (a node process interrupted while it starts leaves at once
with 0, see :mod:`.sigint`), 2 for invalid parameters (``ConfigError``:
one line naming the parameter and its range, no traceback), 1 when the node
cannot start for another reason (``StartError`` or any exception: one line).
"""

from __future__ import annotations

import os
import sys
from typing import Callable, Optional

import rclpy
from rclpy.executors import ExternalShutdownException, MultiThreadedExecutor
from rclpy.node import Node

from . import sigint
from .messages import safe_log
from .params import ConfigError


class StartError(RuntimeError):
    """A node that cannot start for a reason other than its parameters (e.g. no model)."""


def spin_until_shutdown(node: Node, *, num_threads: int = 2) -> int:
    """Spin ``node`` on a MultiThreadedExecutor (slow work in its own callback
    group stays off the subscription thread), then destroy it; returns exit code 0.

    A Ctrl-C shuts the context down from rclpy's own signal thread, whatever the Python handler
    does, so building the executor can fail with "the given context is not valid" (seen once in 60
    planner_node stops at load 8; a node process now leaves at once before go_live, so this
    remains for nodes run without :mod:`.sigint`): that is a stop, not a crash."""
    executor = None
    try:
        if sigint.stop_requested() or not node.context.ok():  # Ctrl-C as the node was built
            return 0
        executor = MultiThreadedExecutor(num_threads=num_threads, context=node.context)
        executor.add_node(node)
        sigint.go_live()  # from here a Ctrl-C is a KeyboardInterrupt (before: the process left at once)
        executor.spin()
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    except Exception:  # noqa: BLE001 - only after a stop; anything else is a bug and raises
        if node.context.ok() and not sigint.stop_requested():
            raise
    finally:
        sigint.stopping()  # a second Ctrl-C must not interrupt the shutdown
        if executor is not None:
            executor.shutdown()
        node.destroy_node()
    return 0


def _fail(name: str, msg: str, code: int) -> int:
    print(f"{name}: error: {safe_log(msg, 2000)}", file=sys.stderr, flush=True)
    return code


def run_node(factory: Callable[[], Node], name: str, args: Optional[list] = None, *,
             num_threads: int = 2, exit_at_once: bool = False) -> int:
    """``rclpy.init(args)``, ``node = factory()``, spin; the exit code (see the module doc).

    ``exit_at_once``: for a console script's process only. Once the node is destroyed and
    rclpy shut down, flush stdout/stderr and leave with ``os._exit``: the interpreter's
    teardown of a loaded torch model takes ~2 s on a quiet machine and 9-12 s at load 8,
    long enough for a supervisor (or launch) to SIGKILL a node that had already stopped
    cleanly. Nothing is skipped that matters: the node keeps no files open."""
    code = _run_node(factory, name, args, num_threads)
    if exit_at_once:
        sys.stdout.flush()
        sys.stderr.flush()
        os._exit(code)
    return code


def _run_node(factory: Callable[[], Node], name: str, args: Optional[list], num_threads: int) -> int:
    try:
        rclpy.init(args=args)
    except KeyboardInterrupt:  # not a node process (no sigint handler): Ctrl-C while starting
        return 0
    except Exception as e:  # noqa: BLE001 - a malformed --ros-args: rcl's message, one line
        return _fail(name, f"invalid ROS arguments: {str(e).splitlines()[0]}", 2)
    try:
        try:
            node = factory()
        except ConfigError as e:
            return _fail(name, f"invalid parameter: {e}", 2)
        except (KeyboardInterrupt, ExternalShutdownException):
            return 0
        except Exception as e:  # noqa: BLE001 - StartError, a missing world, a model that does not load
            if sigint.stop_requested() or not rclpy.ok():  # stopped (Ctrl-C) while starting
                return 0
            return _fail(name, f"cannot start: {str(e).splitlines()[0] if str(e) else type(e).__name__}", 1)
        return spin_until_shutdown(node, num_threads=num_threads)
    except KeyboardInterrupt:
        return 0
    finally:
        sigint.stopping()
        rclpy.try_shutdown()  # also uninstalls rclpy's signal handlers when its signal thread shut the context
