"""ROS 2 layer: the translator and planner nodes, their message contracts, QoS and parameters.

The only package that imports rclpy and ROS message types.  Entry points:
``translator_node`` and ``planner_node`` (console scripts), ``nl2ltl-ros bringup | send | demo``
(their ROS side: :mod:`.commands`).  A new request/answer node subclasses
:class:`.worker_node.QueuedWorkerNode` (io/work callback groups, bounded queue,
every message answered, replay memory) and its console script is
``run_node(MyNode, "my_node", args)`` (:mod:`.spin`).
"""

from . import sigint as _sigint

_sigint.hold_in_node_process()  # a node executable: Ctrl-C is held until its node spins (sigint.py)
