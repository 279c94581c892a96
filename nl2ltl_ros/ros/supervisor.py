"""Supervise node processes: restart a child that dies, keep the others running.

``nl2ltl-ros bringup --processes`` runs the node executables under a
:class:`Supervisor`.  A child that exits (killed, crashed) is restarted at once
and the others keep running; the latched topics and the nodes' replay memory
make the restart transparent to clients (a restarted planner gets the last
``ltl`` sample; a resent command is not planned twice).  A child that exits
on its own within ``min_uptime_s`` of its start (code 2: invalid parameters;
code 1: e.g. no model: restarting cannot help), or dies more than
``max_restarts`` times within ``window_s`` seconds, stops the bringup.

Stopping (Ctrl-C) is SIGINT to every child, then a wait.  A child is started
with SIGINT blocked (``block_sigint``): a Ctrl-C that reaches it before it can
handle one (Python's start-up, its first imports) waits in the kernel until the
node unblocks it and then stops it cleanly (:mod:`.sigint`); before, a Ctrl-C
soon after a start or a restart could interrupt an import and make the child
exit 1.  Exit codes 0, 130 and death by SIGINT or SIGTERM are a clean stop
(:data:`CLEAN_EXITS`).
"""

from __future__ import annotations

import signal
import subprocess
import sys
import time
from dataclasses import dataclass, field
from typing import Callable, Optional, Sequence, TextIO

BAD_PARAMS = 2
CLEAN_EXITS = (0, 128 + signal.SIGINT, -signal.SIGINT, -signal.SIGTERM)


@dataclass
class Child:
    name: str
    argv: list
    proc: Optional[subprocess.Popen] = None
    started: float = 0.0
    deaths: list = field(default_factory=list)  # monotonic times of unexpected exits


class Supervisor:
    def __init__(self, commands: dict[str, Sequence[str]], env: Optional[dict] = None, *,
                 max_restarts: int = 5, window_s: float = 60.0, min_uptime_s: float = 10.0,
                 out: TextIO = sys.stdout, block_sigint: bool = True) -> None:
        """``block_sigint``: start children with SIGINT blocked; only for children that unblock it
        themselves (the node executables do, :func:`.sigint.hold_in_node_process`)."""
        self.children = [Child(name, list(argv)) for name, argv in commands.items()]
        self.env, self.max_restarts, self.window_s, self.out = env, max_restarts, window_s, out
        self.min_uptime_s, self.block_sigint = min_uptime_s, block_sigint

    def _spawn(self, c: Child) -> None:
        # the child inherits the signal mask; here a SIGINT meant for the bringup waits until the
        # mask is restored, so none is lost
        old = signal.pthread_sigmask(signal.SIG_BLOCK, {signal.SIGINT}) if self.block_sigint else None
        try:
            c.proc, c.started = subprocess.Popen(c.argv, env=self.env), time.monotonic()
        finally:
            if old is not None:
                signal.pthread_sigmask(signal.SIG_SETMASK, old)

    def _say(self, text: str) -> None:
        print(text, file=self.out, flush=True)

    def start(self) -> "Supervisor":
        for c in self.children:
            self._spawn(c)
        self._say("started " + " and ".join(f"{c.name} (pid {c.proc.pid})" for c in self.children)
                  + "; Ctrl-C stops")
        return self

    def pids(self) -> dict[str, int]:
        return {c.name: c.proc.pid for c in self.children if c.proc is not None}

    def poll(self, stopping: Callable[[], bool] = lambda: False) -> Optional[int]:
        """Restart dead children; an exit code when the bringup must stop, else None.
        ``stopping()`` true: restart nothing (a terminal's Ctrl-C reaches the children too, and one
        that stopped at once must not be started again)."""
        now = time.monotonic()
        for c in self.children:
            code = c.proc.poll() if c.proc is not None else None
            if code is None or stopping():
                continue
            if code == BAD_PARAMS:
                self._say(f"error: {c.name} refused its parameters (exit code 2); not restarting it")
                return BAD_PARAMS
            if code > 0 and now - c.started < self.min_uptime_s:  # a start failure, not a crash
                self._say(f"error: {c.name} could not start (exit code {code} after {now - c.started:.1f} s); "
                          "not restarting it")
                return code
            c.deaths = [t for t in c.deaths if now - t < self.window_s] + [now]
            if len(c.deaths) > self.max_restarts:
                self._say(f"error: {c.name} died {len(c.deaths)} times in {self.window_s:g} s "
                          f"(last exit code {code}); giving up")
                return 1
            old = c.proc.pid
            self._spawn(c)
            self._say(f"{c.name} (pid {old}) exited with code {code}; restarted it as pid {c.proc.pid}")
        return None

    def stop(self, timeout: float = 60.0) -> list[int]:
        """SIGINT every child (the nodes shut down cleanly), then kill what is left; exit codes.

        ``timeout`` is generous: a node on a loaded 2-core machine can take seconds to shut down
        (translator_node took 11-12 s at load 7-9 until it left with ``os._exit`` after its clean
        stop, see ``spin.run_node``)."""
        for c in self.children:
            if c.proc is not None and c.proc.poll() is None:
                c.proc.send_signal(signal.SIGINT)
        codes = []
        for c in self.children:
            if c.proc is None:
                continue
            try:
                codes.append(c.proc.wait(timeout=timeout))
            except subprocess.TimeoutExpired:
                self._say(f"{c.name} (pid {c.proc.pid}) did not stop within {timeout:g} s of SIGINT; killing it")
                c.proc.kill()
                codes.append(c.proc.wait())
        return codes

    def unclean(self, codes: list[int]) -> list[tuple[str, int]]:
        """(child, exit code) of each child whose exit code from :meth:`stop` is not a clean stop."""
        started = [c for c in self.children if c.proc is not None]
        return [(c.name, code) for c, code in zip(started, codes) if code not in CLEAN_EXITS]
