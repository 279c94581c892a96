"""QoS profiles of the nl2ltl_ros topics.

* ``command``: reliable, volatile, KEEP_LAST with a deep queue so a burst of
  commands waits in the reader instead of being dropped.
* results (``ltl``, ``plan``, ``plan_status``, ``regions``): latched —
  reliable, TRANSIENT_LOCAL, depth 1 — so a late subscriber (a planner started
  after the translator, a restarted node, ``nl2ltl-ros send``) gets the last one.
* :func:`result_reader_qos`: what a subscriber to results uses, TRANSIENT_LOCAL
  (to get the latched sample) with a deep queue of its own.
* the planner reads ``ltl`` twice, with :func:`command_qos` (volatile: matches
  default-QoS publishers such as ``ros2 topic pub``) and :func:`result_reader_qos`
  (transient-local: gets the translator's latched sample); a sample that reaches
  both is handled once (``worker_node.add_text_input``).  DURABILITY
  BEST_AVAILABLE would resolve once, at creation, and miss later volatile publishers.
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


# topic -> (message type, QoS of its publisher, what it carries); the contract in one place
TOPICS = {
    "command": ("std_msgs/msg/String", command_qos,
                "English text, or JSON {id, command} (msg_schemas/command.schema.json)"),
    "ltl": ("std_msgs/msg/String", latched_qos,
            "translation JSON (msg_schemas/translation.schema.json)"),
    "plan": ("nav_msgs/msg/Path", latched_qos, "the trajectory, frame map, stamps t0 + k*dt"),
    "plan_status": ("std_msgs/msg/String", latched_qos,
                    "plan status JSON (msg_schemas/plan_status.schema.json)"),
    "regions": ("visualization_msgs/msg/MarkerArray", latched_qos, "the world's AP regions, for RViz"),
}


def describe() -> str:
    """The topic table as text (README, ``--help``)."""
    rows = []
    for name, (typ, qos, what) in TOPICS.items():
        q = qos()
        rows.append(f"{name:12s} {typ:36s} {q.durability.name.lower():15s} depth {q.depth:<5d} {what}")
    return "\n".join(rows)
