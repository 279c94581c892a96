"""From plan to flight, in plain Python: a simulated drone that follows a plan by its time
stamps, a runtime monitor of the executed trace, and the choice of a plan's start state.

No rclpy here: :mod:`nl2ltl_ros.ros.sim_node`, :mod:`~nl2ltl_ros.ros.monitor_node` and
:mod:`~nl2ltl_ros.ros.odom` wrap these classes in ROS messages and topics.
"""

from .config import MonitorConfig, SimConfig, rerun_problem
from .frames import body_rates, euler_rates, quaternion_from_rpy, rpy_from_quaternion
from .monitor import MonitorState, TraceMonitor, Verdict, parse_formula
from .start import StartChoice, StartSource, choose_start
from .trajectory import SimDrone, Trajectory, TrajectoryError

__all__ = [
    "MonitorConfig", "MonitorState", "SimConfig", "SimDrone", "StartChoice", "StartSource", "TraceMonitor",
    "Trajectory", "TrajectoryError", "Verdict", "body_rates", "choose_start", "euler_rates", "parse_formula",
    "quaternion_from_rpy", "rerun_problem", "rpy_from_quaternion",
]
