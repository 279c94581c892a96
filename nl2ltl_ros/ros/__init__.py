"""ROS 2 layer: the translator and planner nodes, their message contracts, QoS and parameters.

The only package that imports rclpy and ROS message types.  Entry points:
``translator_node`` and ``planner_node`` (console scripts), ``nl2ltl-ros bringup | send | demo``.
"""
