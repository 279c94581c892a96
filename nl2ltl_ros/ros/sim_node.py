"""sim_node: a simulated drone that flies the planner's ``plan`` and publishes ``odom``.

Subscribes ``plan`` (nav_msgs/Path; only Paths published while it runs): the latest Path is
followed by its time stamps, with the plan's own double-integrator motion between knots
(:class:`nl2ltl_ros.flight.SimDrone`), and the drone holds the last pose at the end.
Publishes ``odom`` (nav_msgs/Odometry, frame ``map``, child ``base_link``, twist in the body
frame) at ``rate`` Hz, stamped with the node's clock, plus one at each knot's stamp as it
passes (so the flown trace holds every instant the planner verified, e.g. a region's corner
touched at one knot).  A Path it cannot follow (another frame,
fewer than two poses, stamps not increasing, over 10,000 knots or knots under 1 ms apart) is logged
and ignored; the drone keeps flying.
Parameters: :class:`nl2ltl_ros.flight.SimConfig` (rate, world, start, frame ids, rerun).
"""

from __future__ import annotations

import sys

import numpy as np
from nav_msgs.msg import Odometry, Path
from rclpy.callback_groups import MutuallyExclusiveCallbackGroup
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy

from ..flight import SimConfig, SimDrone, TrajectoryError
from ..flight.frames import rpy_from_quaternion
from .convert import from_time
from .flight_node import FlightNode
from .odom import odom_qos, state_to_odometry
from .spin import run_node


#: a Path longer than this is refused unread (the planner's are at most 401 knots)
MAX_PATH_KNOTS = 10_000
#: knots closer than this are refused (the planner's dt is at least 10 ms; 100k knots 10 us apart blocked 5 s)
MIN_KNOT_GAP_S = 1e-3


def path_knots(path: Path) -> tuple[np.ndarray, np.ndarray]:
    """``(stamps (N,), configs (N, 6))`` of a Path: positions and roll/pitch/yaw."""
    times = np.array([from_time(p.header.stamp) for p in path.poses], float)
    q = np.zeros((len(path.poses), 6))
    for k, p in enumerate(path.poses):
        o = p.pose.orientation
        q[k, :3] = (p.pose.position.x, p.pose.position.y, p.pose.position.z)
        try:
            q[k, 3:] = rpy_from_quaternion(o.x, o.y, o.z, o.w)
        except ValueError:
            q[k, 3:] = 0.0  # an unset orientation (all zeros) reads as level
    return times, q


def plan_reader_qos() -> QoSProfile:
    """Reliable and volatile: a sim started late does not replay an old, already flown Path."""
    return QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=4, reliability=ReliabilityPolicy.RELIABLE,
                      durability=DurabilityPolicy.VOLATILE)


class SimNode(FlightNode):
    """``SimNode(*, node_name="sim_node", namespace=None, context=None, parameter_overrides=None, cli_args=None)``."""

    config_class, streams_world = SimConfig, True

    def __init__(self, *, node_name: str = "sim_node", **node_args) -> None:
        super().__init__(node_name, **node_args)
        self.settings: SimConfig
        from ..flight.start import start_problem
        from .params import ConfigError

        problem = start_problem(list(self.settings.start), self.world, what="start parameter") \
            if self.settings.start else ""
        if problem:
            raise ConfigError(problem)
        self.drone = SimDrone(self.settings.start or self.world.start)
        self.rejected = 0
        self._last_t = self.now()
        group = MutuallyExclusiveCallbackGroup()
        self._pub = self.create_publisher(Odometry, "odom", odom_qos())
        self.create_subscription(Path, "plan", self._on_path, plan_reader_qos(), callback_group=group)
        self._timer = self.create_timer(1.0 / self.settings.rate, self._tick, callback_group=group)
        self.get_logger().info(f"simulated drone at {np.round(self.drone.state(0.0)[:3], 2).tolist()}; "
                               f"following 'plan', publishing 'odom' at {self.settings.rate:g} Hz")

    def now(self) -> float:
        return self.get_clock().now().nanoseconds * 1e-9

    def _on_path(self, path: Path) -> None:
        self.guarded(self._follow, path)

    def _follow(self, path: Path) -> None:
        try:
            if path.header.frame_id and path.header.frame_id != self.settings.frame_id:
                raise TrajectoryError(f"frame {path.header.frame_id!r}, expected {self.settings.frame_id!r}")
            if len(path.poses) > MAX_PATH_KNOTS:  # checked before reading them
                raise TrajectoryError(f"{len(path.poses)} knots (at most {MAX_PATH_KNOTS})")
            times, q = path_knots(path)
            gaps = np.diff(times)
            if len(gaps) and np.all(gaps > 0) and gaps.min() < MIN_KNOT_GAP_S:
                raise TrajectoryError(f"knots {gaps.min() * 1e3:.3f} ms apart (at least {MIN_KNOT_GAP_S * 1e3:g} ms: "
                                      "each knot is published as odometry when its stamp passes)")
            here = self.drone.state(times[0] if len(times) else self.now())[:3]
            traj = self.drone.follow(times, q)
        except (TrajectoryError, ValueError) as e:
            self.rejected += 1
            self.get_logger().warning(f"ignoring a Path: {e}")
            return
        jump = float(np.linalg.norm(traj.q[0, :3] - here))
        note = f"; jumps {jump:.2f} m to its start (planned from elsewhere)" if jump > 0.05 else ""
        self.get_logger().info(f"following a Path of {len(times)} knots, {traj.end_time - traj.start_time:.1f} s{note}")

    def _tick(self) -> None:
        self.guarded(self._publish_state)

    def _publish_state(self) -> None:
        t = self.now()
        for tk in self.drone.knots_between(self._last_t, t):  # the plan's knots, exactly on their stamps
            self._send(tk)
        self._send(t)
        self._last_t = t

    def _send(self, t: float) -> None:
        state = self.drone.state(t)
        self._pub.publish(state_to_odometry(state, t, self.settings.frame_id, self.settings.child_frame_id))
        if self.live is not None:
            self.live.log_pose(t, state)


def main(args=None) -> int:
    return run_node(SimNode, "sim_node", args, num_threads=1)


if __name__ == "__main__":
    sys.exit(main())
