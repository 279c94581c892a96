"""The shared tail of every node's ``main()``: spin until Ctrl-C or shutdown."""

from __future__ import annotations

from rclpy.executors import ExternalShutdownException, MultiThreadedExecutor
from rclpy.node import Node


def spin_until_shutdown(node: Node, *, num_threads: int = 2) -> int:
    """Spin ``node`` on a MultiThreadedExecutor (slow work in its own callback
    group stays off the subscription thread), then destroy it; returns exit code 0."""
    executor = MultiThreadedExecutor(num_threads=num_threads)
    executor.add_node(node)
    try:
        executor.spin()
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    finally:
        executor.shutdown()
        node.destroy_node()
    return 0
