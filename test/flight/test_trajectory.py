"""The simulated drone flies a plan's own motion: knots on time, the ZOH path between, a hold."""

from __future__ import annotations

import numpy as np
import pytest

from nl2ltl_ros.flight import SimDrone, Trajectory, TrajectoryError
from nl2ltl_ros.flight.frames import body_rates, euler_rates, quaternion_from_rpy, rotation, rpy_from_quaternion
from nl2ltl_ros.planning.dynamics import rollout, sample


def _plan(seed=0, T=12, dt=0.5, v0=None):
    rng = np.random.default_rng(seed)
    x0 = np.zeros(12)
    x0[:3] = (6.0, 4.0, 1.0)
    if v0 is not None:
        x0[6:] = v0
    u = rng.uniform(-1, 1, (T, 6))
    return x0, u, rollout(x0, u, dt), dt


@pytest.mark.parametrize("moving", [False, True])
def test_knots_reproduce_the_planned_motion_between_knots(moving):
    v0 = np.array([0.3, -0.2, 0.1, 0.05, 0.0, -0.1]) if moving else None
    x0, u, states, dt = _plan(v0=v0)
    t0 = 1000.0
    traj = Trajectory.from_knots(t0 + np.arange(len(states)) * dt, states[:, :6], x0[6:])
    assert np.allclose(traj.u, u, atol=1e-9)
    times, dense = sample(states, u, dt, 7)
    got = np.array([traj.state_at(t0 + t) for t in times])
    assert np.allclose(got, dense, atol=1e-9)


def test_hold_after_the_end_and_knot_zero_before_the_start():
    x0, _u, states, dt = _plan()
    traj = Trajectory.from_knots(np.arange(len(states)) * dt, states[:, :6])
    end = traj.state_at(traj.end_time + 5.0)
    assert np.allclose(end[:6], states[-1, :6]) and not end[6:].any()
    assert np.allclose(traj.state_at(-1.0), x0)


@pytest.mark.parametrize("times, q, why", [
    ([0.0], np.zeros((1, 6)), "at least 2 knots"),
    ([0.0, 0.0], np.zeros((2, 6)), "stamps must increase"),
    ([0.0, 1.0], np.full((2, 6), np.nan), "not finite"),
])
def test_unfollowable_knots_are_refused(times, q, why):
    with pytest.raises(TrajectoryError, match=why):
        Trajectory.from_knots(times, q)


def test_sim_drone_holds_at_start_then_follows_and_chains_plans():
    drone = SimDrone([6.0, 4.0, 1.0])
    assert np.allclose(drone.state(5.0)[:3], [6, 4, 1])
    x0, u, states, dt = _plan()
    ts = 10.0 + np.arange(len(states)) * dt
    drone.follow(ts, states[:, :6])
    assert np.allclose(drone.state(9.0)[:3], [6, 4, 1])  # before its first stamp: still at the start
    assert np.allclose(drone.state(ts[3]), states[3])
    # a second plan from mid-flight inherits the drone's velocity at its first stamp
    mid = drone.state(ts[5])
    u2 = np.zeros((4, 6))
    states2 = rollout(mid, u2, dt)
    drone.follow(ts[5] + np.arange(5) * dt, states2[:, :6])
    assert np.allclose(drone.state(ts[5] + 0.75), rollout(mid, np.zeros((1, 6)), 0.75)[1], atol=1e-9)
    assert np.allclose(drone.state(ts[4]), states[4])  # before the new plan's start: the old one


def test_bad_start_is_refused():
    with pytest.raises(ValueError):
        SimDrone([1.0, 2.0])


def test_attitude_conversions_round_trip():
    rng = np.random.default_rng(3)
    for _ in range(50):
        rpy = rng.uniform([-1.2, -1.2, -3.0], [1.2, 1.2, 3.0])
        assert np.allclose(rpy_from_quaternion(*quaternion_from_rpy(*rpy)), rpy)
        rates = rng.normal(size=3)
        assert np.allclose(euler_rates(rpy, body_rates(rpy, rates)), rates)
        x, y, z, w = quaternion_from_rpy(*rpy)
        from_q = np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                           [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                           [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])
        assert np.allclose(rotation(rpy), from_q)  # the quaternion and the matrix are one rotation
    # yaw only: body rates are the yaw rate about z
    assert np.allclose(body_rates([0, 0, 0.7], [0, 0, 0.4]), [0, 0, 0.4])
    with pytest.raises(ValueError):
        rpy_from_quaternion(0, 0, 0, 0)


def test_knots_between_are_the_followed_knots_in_an_open_interval():
    drone = SimDrone([6.0, 4.0, 1.0])
    assert drone.knots_between(0.0, 100.0) == []
    _x0, _u, states, dt = _plan(T=4)
    drone.follow(10.0 + np.arange(5) * dt, states[:, :6])
    assert drone.knots_between(10.0, 11.2) == [10.5, 11.0]
    assert drone.knots_between(9.0, 10.0) == []
