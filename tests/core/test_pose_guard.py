"""The pose plausibility bound with hand-made poses (bound: 2 m/s + 0.03 m, 4 rad/s + 0.1 rad)."""

import math

import numpy as np
import pytest

from salamander.pose_guard import (
    MAX_BODY_SPEED,
    MAX_BODY_YAW_RATE,
    POSITION_SLACK,
    YAW_SLACK,
    PoseGuard,
    implausibility,
)

ORIGIN = (np.zeros(3), 1.0)


def test_the_bound_is_the_documented_one():
    assert (MAX_BODY_SPEED, MAX_BODY_YAW_RATE, POSITION_SLACK, YAW_SLACK) == (2.0, 4.0, 0.03, 0.1)


@pytest.mark.parametrize("bad", [(math.nan, 0, 0), (0, math.inf, 0), (0, 0, -math.inf)])
def test_non_finite_poses_are_rejected_even_as_the_first(bad):
    assert "not finite" in implausibility(np.array(bad, dtype=float), 1.0, None)
    assert "not finite" in implausibility(np.array(bad, dtype=float), 1.1, ORIGIN)


def test_wrong_shape_is_rejected():
    assert "shape (2,)" in implausibility(np.zeros(2), 1.0, None)


@pytest.mark.parametrize(
    ("pose", "t", "ok"),
    [
        ((0.23, 0.0, 0.0), 1.1, True),  # 2 m/s * 0.1 s + 0.03 m = 0.23 m: exactly allowed
        ((0.24, 0.0, 0.0), 1.1, False),
        ((0.0, -0.03, 0.0), 1.0, True),  # no time passed: the slack alone
        ((0.03, 0.03, 0.0), 1.0, False),  # 0.042 m in 0 s
        ((1.5, 1.5, 0.0), 2.1, True),  # 2.12 m in 1.1 s <= 2.23 m
        ((0.0, 0.0, 0.5), 1.1, True),  # 4 rad/s * 0.1 s + 0.1 rad = 0.5 rad
        ((0.0, 0.0, -0.51), 1.1, False),
        ((0.0, 0.0, math.pi), 1.01, False),  # front and hind swapped within one frame
    ],
)
def test_jumps_against_speed_times_elapsed_time_plus_slack(pose, t, ok):
    reason = implausibility(np.array(pose), t, ORIGIN)
    assert (reason is None) is ok, reason


def test_yaw_is_compared_across_the_wrap():
    last = (np.array([0.0, 0.0, math.pi - 0.04]), 0.0)
    assert implausibility(np.array([0.0, 0.0, -math.pi + 0.04]), 0.0, last) is None  # 0.08 rad
    assert implausibility(np.array([0.0, 0.0, -math.pi + 0.07]), 0.0, last) is not None  # 0.11


def test_a_jump_names_distance_time_and_bound():
    reason = implausibility(np.array([1.0, 0.0, 0.0]), 1.1, ORIGIN)
    assert reason.startswith("jumped 1.000 m in 0.100 s (at most 2.0 m/s + 0.03 m)")


def test_a_time_before_the_reference_is_judged_alone():
    assert implausibility(np.array([5.0, 0.0, 0.0]), 0.5, ORIGIN) is None  # a restarted sim clock


def test_guard_counts_rejections_and_keeps_the_last_good_reference():
    guard = PoseGuard()
    assert guard.check(np.zeros(3), 0.0) is None
    assert guard.check(np.array([np.nan, 0.0, 0.0]), 0.01) is not None
    assert guard.check(np.array([3.0, 0.0, 0.0]), 0.02) is not None  # 3 m in 20 ms
    assert (guard.rejected, guard.streak) == (2, 2)
    assert guard.last_reason.startswith("jumped 3.000 m in 0.020 s")
    assert guard.check(np.array([0.01, 0.0, 0.0]), 0.03) is None  # near the last good one
    assert (guard.rejected, guard.streak) == (2, 0)


def test_a_consistent_relocation_is_accepted_once_time_explains_it():
    guard = PoseGuard()
    guard.check(np.zeros(3), 0.0)
    assert guard.check(np.array([1.03, 0.0, 0.0]), 0.4) is not None  # needs 0.5 s at 2 m/s
    assert guard.check(np.array([1.03, 0.0, 0.0]), 0.5) is None


def test_reset_forgets_the_reference():
    guard = PoseGuard()
    guard.check(np.zeros(3), 0.0)
    guard.reset()
    assert guard.check(np.array([9.0, 9.0, 1.0]), 0.0) is None
