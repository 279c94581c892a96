"""The base of sim_node and monitor_node: settings from a config dataclass, the world, a live stream.

A :class:`FlightNode` declares one ROS parameter per field of its ``config_class``
(:func:`.params.declare_config`, as the planner and translator nodes do: descriptors, ranges
and the one-line errors come from the fields' metadata), loads the world it names and opens
the ``rerun`` stream it asks for (rerun is imported only then).  Callbacks run through
:meth:`FlightNode.guarded`: an exception is logged, never raised into the executor (it
would stop it).
"""

from __future__ import annotations

from typing import Optional

from rclpy.node import Node

from . import messages as m
from .params import declare_config


class FlightNode(Node):
    """``FlightNode(node_name, *, namespace=None, context=None, parameter_overrides=None, cli_args=None)``."""

    config_class: type  # a dataclass with ``world`` and ``rerun`` fields (flight.SimConfig, flight.MonitorConfig)
    streams_world = False  # log the world's regions when the live stream opens

    def __init__(self, node_name: str, *, namespace: Optional[str] = None, context=None,
                 parameter_overrides=None, cli_args=None) -> None:
        super().__init__(node_name, namespace=namespace, context=context, cli_args=cli_args,
                         parameter_overrides=parameter_overrides or [])
        self.settings = declare_config(self, self.config_class)
        from ..planning import load_world

        self.world = load_world(self.settings.world)
        self.live = None
        if self.settings.rerun != "off":
            from ..viz import open_live

            self.live = open_live(self.settings.rerun, world=self.world if self.streams_world else None)

    def guarded(self, callback, *args) -> None:
        """Run a callback; an exception is logged, never raised into the executor."""
        try:
            callback(*args)
        except Exception as e:  # noqa: BLE001
            self.get_logger().error(m.safe_log(f"unexpected error in {callback.__name__}: {e!r}", 2000))

    def destroy_node(self) -> None:
        if getattr(self, "live", None) is not None:  # None too when __init__ failed before opening it
            self.live.close()
            self.live = None
        super().destroy_node()
