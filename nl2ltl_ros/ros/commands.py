"""The ROS side of ``nl2ltl-ros bringup`` and ``nl2ltl-ros send`` (cli/ does not import rclpy).

Both take ``namespace`` (every topic and node under it) and ``ros_args`` (the
words after ``--ros-args``, passed to every node: ``-p name:=value``, ``-r a:=b``).
"""

from __future__ import annotations

import signal
import sys
import threading
from typing import Optional, Sequence

from . import messages as m
from .bringup import describe_dds, loopback_env, node_command


def _normalize_ns(ns: Optional[str]) -> Optional[str]:
    if not ns:
        return None
    return ns if ns.startswith("/") else "/" + ns


def bringup(*, processes: bool, translator_params: Optional[str], planner_params: Optional[str],
            model_dir: Optional[str], namespace: Optional[str], ros_args: Sequence[str],
            sim: bool = False, rerun: str = "off") -> int:
    """``sim``: also sim_node and monitor_node; ``rerun``: the nodes' live stream (flight/config.py)."""
    loopback_env()
    print(describe_dds(), file=sys.stderr, flush=True)
    ns = _normalize_ns(namespace)
    if processes:
        return _bringup_processes(translator_params, planner_params, model_dir, ns, ros_args, sim, rerun)
    from rclpy.parameter import Parameter

    from .bringup import Session
    from .params import ConfigError

    over = [Parameter("model_dir", value=model_dir)] if model_dir else []
    try:
        live = [Parameter("rerun", value=rerun)] if rerun != "off" else []
        session = Session(translator_params=translator_params, planner_params=planner_params,
                          translator_overrides=over, planner_overrides=live, client=False, namespace=ns,
                          ros_args=list(ros_args))
        if sim:
            from .monitor_node import add_flight_nodes

            add_flight_nodes(session, rerun=rerun, namespace=ns, watcher=False)
    except ConfigError as e:
        print(f"error: invalid parameter: {m.safe_log(e, 1000)}", file=sys.stderr)
        return 2
    except Exception as e:  # noqa: BLE001 - StartError (no model), a missing world, bad --ros-args
        print(f"error: cannot start the nodes: {m.safe_log(str(e).splitlines()[0] if str(e) else e, 1000)}",
              file=sys.stderr)
        return 1
    where = f" in namespace {ns}" if ns else ""
    flight = ", sim_node and monitor_node (odom, monitor)" if sim else ""
    print(f"translator_node and planner_node{flight} running{where} (topics command -> ltl -> plan, plan_status, "
          "regions); Ctrl-C stops", flush=True)
    try:
        session.spin_forever()
    finally:
        session.close()
    return 0


def _bringup_processes(translator_params, planner_params, model_dir, ns, ros_args, sim=False, rerun="off") -> int:
    import os
    import uuid

    from .monitor_node import flight_processes, process_rerun
    from .supervisor import Supervisor

    textra = (["-p", f"model_dir:={model_dir}"] if model_dir else []) + list(ros_args)
    pextra = list(ros_args) + (["-p", f"rerun:={process_rerun(rerun, 'planner_node')}"] if rerun != "off" else [])
    commands = {"translator_node": node_command("translator_node", translator_params, textra, ns),
                "planner_node": node_command("planner_node", planner_params, pextra, ns)}
    if sim:
        commands.update(flight_processes(ns, ros_args, rerun))
    env = loopback_env(dict(os.environ))
    env.setdefault("NL2LTL_RERUN_RECORDING", f"nl2ltl_ros-{uuid.uuid4()}")  # one recording for all the nodes
    sup = Supervisor(commands, env=env)
    stop = threading.Event()
    old = {sig: signal.signal(sig, lambda *_: stop.set()) for sig in (signal.SIGINT, signal.SIGTERM)}
    code: Optional[int] = None
    try:
        sup.start()
        while code is None and not stop.wait(0.3):
            code = sup.poll(stopping=stop.is_set)
    finally:
        exits = sup.stop()
        for sig, h in old.items():
            signal.signal(sig, h)
    if code is not None:
        return code
    unclean = sup.unclean(exits)
    for name, e in unclean:  # say which child made the bringup fail, and how
        print(f"{name} exited with code {e} on shutdown", file=sys.stderr, flush=True)
    return 1 if unclean else 0


def send(text: str, *, ident: Optional[str], timeout: float, plan: bool, namespace: Optional[str],
         ros_args: Sequence[str], start: Optional[Sequence[float]] = None):
    """Publish one command (with the plan's ``start`` when given), wait for its answers;
    ``(answer, error message or None)``."""
    import rclpy
    from rclpy.executors import SingleThreadedExecutor

    from .client import CommandClient

    loopback_env()
    print(describe_dds(), file=sys.stderr, flush=True)
    ctx = rclpy.Context()
    rclpy.init(args=["nl2ltl-send", "--ros-args", *ros_args] if ros_args else None, context=ctx)
    client = CommandClient(node_name="nl2ltl_send", context=ctx, namespace=_normalize_ns(namespace))
    ex = SingleThreadedExecutor(context=ctx)
    ex.add_node(client)

    def spin() -> None:
        try:
            ex.spin()
        except Exception:  # noqa: BLE001 - ends with the context
            pass

    spinner = threading.Thread(target=spin, daemon=True)
    spinner.start()
    try:
        if not client.wait_for_nodes(timeout=timeout, planner=plan):
            where = f" in namespace {namespace}" if namespace else ""
            return None, (f"no translator_node (and planner_node) found{where}; start them with "
                          "`nl2ltl-ros bringup`")
        ident = client.send(text, ident, start=start)
        return client.wait(ident, timeout, plan=plan, resend_every=5.0), None
    finally:
        ex.shutdown(timeout_sec=2.0)
        spinner.join(timeout=2.0)
        client.destroy_node()
        rclpy.shutdown(context=ctx)
