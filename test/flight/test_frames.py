"""Quaternions of any scale are read as their rotation (issue 25: (1e160, 0, 0, 0) read as level)."""

from __future__ import annotations

import math

import pytest

from nl2ltl_ros.flight.frames import quaternion_from_rpy, rpy_from_quaternion


@pytest.mark.parametrize("scale", [1e-8, 1.0, 1e154, 1e160, 1e300, 1.7e308])
def test_a_quaternion_is_normalised_without_overflow(scale):
    roll, pitch, yaw = rpy_from_quaternion(scale, 0.0, 0.0, 0.0)  # a 180° roll at any scale
    assert abs(abs(roll) - math.pi) < 1e-12 and abs(pitch) < 1e-12 and abs(yaw) < 1e-12
    q = [scale * c for c in quaternion_from_rpy(0.3, -0.2, 1.1)]
    assert rpy_from_quaternion(*q) == pytest.approx((0.3, -0.2, 1.1), abs=1e-12)


@pytest.mark.parametrize("q, why", [((0.0, 0.0, 0.0, 0.0), "zero"), ((1e-12, 0.0, 0.0, 0.0), "zero"),
                                    ((math.inf, 0.0, 0.0, 1.0), "not finite")])
def test_a_zero_or_infinite_quaternion_is_refused(q, why):
    with pytest.raises(ValueError, match=why):
        rpy_from_quaternion(*q)
