"""QoS profiles of the nl2ltl_ros topics.

* ``command``: reliable, volatile, KEEP_LAST with a deep queue so a burst of
  commands waits in the reader instead of being dropped.
* results (``ltl``, ``plan``, ``plan_status``, ``regions``): latched —
  reliable, TRANSIENT_LOCAL, depth 1 — so a late subscriber (a planner started
  after the translator, a restarted node, ``nl2ltl-ros send``) gets the last one.
* :func:`result_reader_qos`: what a subscriber to results uses, TRANSIENT_LOCAL
  (to get the latched sample) with a deep queue of its own.
"""

from __future__ import annotations

from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy

COMMAND_DEPTH = 2000


def command_qos(depth: int = COMMAND_DEPTH) -> QoSProfile:
    return QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=depth,
                      reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.VOLATILE)


def latched_qos(depth: int = 1) -> QoSProfile:
    return QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=depth,
                      reliability=ReliabilityPolicy.RELIABLE,
                      durability=DurabilityPolicy.TRANSIENT_LOCAL)


def result_reader_qos(depth: int = COMMAND_DEPTH) -> QoSProfile:
    return latched_qos(depth)
