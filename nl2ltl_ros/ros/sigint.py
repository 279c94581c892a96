"""Ctrl-C in a node process: leave at once while it starts, stop cleanly while it runs, once.

A node executable spends its first seconds loading (rclpy, numpy, the MILP stack, torch and a
model: 40 s for translator_node at load 7).  Python's default SIGINT handling raises
KeyboardInterrupt wherever that load is, and loaders do not all survive it: numpy's C-extension
import turns it into an ImportError ("PyCapsule_Import could not import module datetime", exit
1), Python's own start-up into "Fatal Python error: init_import_site" (exit 1), torch's import
aborts (SIGABRT).  ``bringup --processes`` read those as an unclean shutdown when it was stopped
soon after it had started or restarted a child (2-4 of 40 planner_node starts interrupted at a
random time in their first 1.5 s, at load 8; 2 of 30 translator_node starts aborted).  In a node
process (:func:`node_process`) a handler installed at the first import of ``nl2ltl_ros.ros``
decides by phase:

* *starting* (imports, ``rclpy.init``, the node's constructor): the process leaves at once with
  ``os._exit(0)``.  Nothing has been published and nothing needs saving; an interrupted load may
  not be able to unwind, and waiting for the load to end took 46 s;
* *live* (:func:`go_live`, spinning): KeyboardInterrupt, as usual (rclpy's handler, which
  ``rclpy.init`` put in front of this one, wakes the executor first), and ``spin.run_node``
  destroys the node and shuts rclpy down;
* *stopping* (:func:`stopping`): after the first, every SIGINT is ignored: the node is on its way
  out (a terminal's Ctrl-C reaches the bringup and its children, then the bringup forwards one more).

Python's start-up before this module runs (``site``, ``.pth`` files) is covered by the
supervisor, which starts its children with SIGINT blocked: this module unblocks it.  SIGTERM and
SIGKILL are untouched.  In any other process (tests, ``nl2ltl-ros``) nothing is installed and the
functions below are no-ops.  This module imports nothing heavy: it must run before rclpy and
numpy load.
"""

from __future__ import annotations

import os
import signal
import sys
import threading
from typing import Optional, Sequence

NODES = frozenset({"translator_node", "planner_node", "sim_node", "monitor_node"})
STARTING, LIVE, STOPPING = "starting", "live", "stopping"


class _Gate:
    state: Optional[str] = None  # None: not installed (not a node process)
    requested = False


_gate = _Gate()


def _handler(signum, frame) -> None:
    _gate.requested = True
    if _gate.state == STARTING:
        try:
            sys.stdout.flush()
            sys.stderr.flush()
        except Exception:  # noqa: BLE001 - e.g. interrupted inside a write: leave anyway
            pass
        os._exit(0)
    if _gate.state == LIVE:
        _gate.state = STOPPING
        raise KeyboardInterrupt


def node_process(orig_argv: Optional[Sequence[str]] = None, argv0: Optional[str] = None) -> bool:
    """Whether this process is a node executable: its console script (``planner_node ...``,
    ``ros2 run nl2ltl_ros planner_node``: ``sys.argv[0]``) or ``python -m nl2ltl_ros.ros.planner_node``
    (``sys.orig_argv``: while ``-m`` imports the package, ``sys.argv[0]`` is still ``"-m"``)."""
    orig = list(getattr(sys, "orig_argv", []) if orig_argv is None else orig_argv)
    if "-m" in orig[:-1]:
        return orig[orig.index("-m") + 1].rpartition(".")[2] in NODES
    argv0 = (sys.argv[0] if sys.argv else "") if argv0 is None else argv0
    return os.path.basename(argv0).removesuffix(".py") in NODES


def hold_in_node_process() -> bool:
    """Install the handler if this is a node process (main thread only; an inherited SIG_IGN, e.g.
    a background job of a script, is kept); whether it is installed.  A supervisor starts its
    children with SIGINT blocked (``supervisor.Supervisor``), so that a Ctrl-C during Python's own
    start-up waits in the kernel: it is unblocked here, once the handler can take it."""
    if (_gate.state is None and node_process() and threading.current_thread() is threading.main_thread()
            and signal.getsignal(signal.SIGINT) is not signal.SIG_IGN):
        signal.signal(signal.SIGINT, _handler)
        _gate.state = STARTING
        signal.pthread_sigmask(signal.SIG_UNBLOCK, {signal.SIGINT})  # a pending one: leave now
    return _gate.state is not None


def stop_requested() -> bool:
    """A SIGINT came (in a node process)."""
    return _gate.requested


def go_live() -> None:
    """The node is built and about to spin: from now on the first SIGINT raises KeyboardInterrupt.
    Call it inside the ``try`` that catches KeyboardInterrupt."""
    if _gate.state == STARTING:
        _gate.state = LIVE


def stopping() -> None:
    """The node is shutting down: later SIGINTs are ignored."""
    if _gate.state is not None:
        _gate.state = STOPPING
