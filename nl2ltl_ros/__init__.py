"""nl2ltl_ros: natural-language robot commands → LTL → dynamically feasible plans, on ROS 2."""

__version__ = "0.1.0"
