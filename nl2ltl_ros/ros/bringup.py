"""Start the nodes: in this process (``Session``) or as supervised processes (``Supervisor``).

``Session`` owns an isolated ``rclpy.Context``, a MultiThreadedExecutor bound
to it and spinning in a background thread, the translator and planner nodes
(components injectable) and a :class:`~.client.CommandClient`.  The demo, the
benchmark and the in-process tests use it; ``nl2ltl-ros bringup`` spins one in
the foreground (:func:`run_bringup`) or launches the console scripts and
restarts a child that dies (:class:`Supervisor`).  ``namespace`` puts every
topic and node under it (``/r1/command``, ``/r1/planner_node``); ``ros_args``
are extra ``--ros-args`` (``-p name:=value``, ``-r from:=to``) for every node.
"""

from __future__ import annotations

import os
import subprocess
import sys
import threading
from pathlib import Path
from typing import Any, Optional, Sequence

import rclpy
from rclpy.executors import MultiThreadedExecutor

from ..resources import config_dir
from .client import CommandClient

NODES = ("translator_node", "planner_node")


def loopback_env(env: Optional[dict] = None) -> dict:
    """Keep DDS on this machine unless the user chose otherwise."""
    env = os.environ if env is None else env
    env.setdefault("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
    return env


def describe_dds(env: Optional[dict] = None) -> str:
    """One line saying which DDS domain and discovery range this process uses, and why: a
    loopback-only bringup is invisible to an RViz on another machine, and should say so."""
    env = os.environ if env is None else env
    domain = env.get("ROS_DOMAIN_ID") or "0 (ROS's default)"
    reach = env.get("ROS_AUTOMATIC_DISCOVERY_RANGE", "SUBNET (ROS's default)")
    where = ("this machine only; export ROS_AUTOMATIC_DISCOVERY_RANGE=SUBNET to be seen from others"
             if reach == "LOCALHOST" else "other machines on the network can see these nodes")
    return f"DDS: ROS_DOMAIN_ID={domain}, ROS_AUTOMATIC_DISCOVERY_RANGE={reach}: {where}"


def params_args(params_file: Optional[str], ros_args: Sequence[str] = ()) -> list[str]:
    """A node's ``--ros-args``: the params file, then ``ros_args`` (later ones win, as on a command line)."""
    args = ["--ros-args", "--params-file", str(params_file)] if params_file else []
    return (args or ["--ros-args"]) + list(ros_args) if ros_args else args


def default_params(node: str) -> str:
    return str(config_dir() / f"{node.replace('_node', '')}.yaml")


class Session:
    """``with Session(translator=..., planner=...) as s: s.client.send("...")``.

    ``translator_params`` / ``planner_params``: params files (default
    ``config/translator.yaml`` / ``config/planner.yaml``; ``""`` for none).
    ``nodes``: which of "translator", "planner" to run here (the rest may be
    other processes).
    """

    def __init__(self, *, translator: Any = None, planner: Any = None,
                 translator_params: Optional[str] = None, planner_params: Optional[str] = None,
                 translator_overrides: Sequence = (), planner_overrides: Sequence = (),
                 nodes: Sequence[str] = ("translator", "planner"), client: bool = True,
                 num_threads: int = 4, domain_id: Optional[int] = None, namespace: Optional[str] = None,
                 ros_args: Sequence[str] = ()) -> None:
        from rclpy.signals import SignalHandlerOptions

        self.context = rclpy.Context()
        # no rclpy signal handlers: Ctrl-C belongs to the program embedding the session
        rclpy.init(context=self.context, domain_id=domain_id, signal_handler_options=SignalHandlerOptions.NO)
        ns = namespace or None
        self.nodes: list = []
        self.translator_node = self.planner_node = None
        try:
            if "translator" in nodes:
                from .translator_node import TranslatorNode

                tp = default_params("translator_node") if translator_params is None else translator_params
                self.translator_node = TranslatorNode(translator, context=self.context, namespace=ns,
                                                      cli_args=params_args(tp, ros_args),
                                                      parameter_overrides=list(translator_overrides))
                self.nodes.append(self.translator_node)
            if "planner" in nodes:
                from .planner_node import PlannerNode

                pp = default_params("planner_node") if planner_params is None else planner_params
                self.planner_node = PlannerNode(planner, context=self.context, namespace=ns,
                                                cli_args=params_args(pp, ros_args),
                                                parameter_overrides=list(planner_overrides))
                self.nodes.append(self.planner_node)
            self.client = CommandClient(context=self.context, namespace=ns) if client else None
            if self.client:
                self.nodes.append(self.client)
        except BaseException:
            self._teardown()
            raise
        self.executor = MultiThreadedExecutor(num_threads=num_threads, context=self.context)
        for n in self.nodes:
            self.executor.add_node(n)
        self._thread: Optional[threading.Thread] = None

    def start(self) -> "Session":
        self._thread = threading.Thread(target=self._spin, name="nl2ltl-executor", daemon=True)
        self._thread.start()
        return self

    def _spin(self) -> None:
        try:
            self.executor.spin()
        except Exception:  # noqa: BLE001 - shutdown races end the spin
            pass

    def spin_forever(self) -> None:
        """Spin (in the background thread) until SIGINT or SIGTERM."""
        import signal

        stop = threading.Event()
        old = {sig: signal.signal(sig, lambda *_: stop.set()) for sig in (signal.SIGINT, signal.SIGTERM)}
        try:
            if self._thread is None:
                self.start()
            while not stop.wait(0.2) and self._thread.is_alive():
                pass
        finally:
            for sig, h in old.items():
                signal.signal(sig, h)

    def close(self) -> None:
        try:
            self.executor.shutdown(timeout_sec=5.0)
        except Exception:  # noqa: BLE001
            pass
        if self._thread:
            self._thread.join(timeout=5.0)
        self._teardown()

    def _teardown(self) -> None:
        for n in getattr(self, "nodes", []):
            try:
                n.destroy_node()
            except Exception:  # noqa: BLE001
                pass
        if self.context.ok():
            rclpy.shutdown(context=self.context)

    def __enter__(self) -> "Session":
        return self.start()

    def __exit__(self, *exc) -> None:
        self.close()


def node_command(node: str, params_file: Optional[str] = None, extra: Sequence[str] = (),
                 namespace: Optional[str] = None) -> list[str]:
    """argv that runs a node executable: the installed console script, else ``python -m``."""
    exe = Path(sys.executable).with_name(node)
    base = [str(exe)] if exe.exists() else [sys.executable, "-m", f"nl2ltl_ros.ros.{node}"]
    pf = default_params(node) if params_file is None else params_file
    args = params_args(pf)
    more = (["-r", f"__ns:={namespace}"] if namespace else []) + list(extra)
    if more:
        args = (args or ["--ros-args"]) + more
    return base + args


def spawn_nodes(translator_params: Optional[str] = None, planner_params: Optional[str] = None,
                translator_extra: Sequence[str] = (), planner_extra: Sequence[str] = (),
                env: Optional[dict] = None, namespace: Optional[str] = None, **popen) -> list[subprocess.Popen]:
    """Start ``translator_node`` and ``planner_node`` as child processes."""
    env = loopback_env(dict(os.environ if env is None else env))
    return [subprocess.Popen(node_command("translator_node", translator_params, translator_extra, namespace),
                             env=env, **popen),
            subprocess.Popen(node_command("planner_node", planner_params, planner_extra, namespace),
                             env=env, **popen)]
