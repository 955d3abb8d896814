import math

import numpy as np
import pytest

from salamander.coverage import phase_coverage
from salamander.pose import body_pose_from_girdles, pose_change
from salamander.stacks import PhaseStack, PoseStack


def test_coverage_wrap_around_gap():
    # samples on both sides of 0: they are 0.2 rad apart across the wrap
    cov = phase_coverage(np.array([0.1, 2 * math.pi - 0.1]))
    assert cov == pytest.approx(0.2 / (2 * math.pi))


def test_coverage_hand_values():
    assert phase_coverage(np.full(50, 1.3)) == pytest.approx(0.0)
    uniform = np.arange(50) * 2 * math.pi / 50
    assert phase_coverage(uniform) == pytest.approx(49 / 50)
    # three samples at 0, pi/2, pi: largest gap pi (from pi back to 2 pi) -> half covered
    assert phase_coverage(np.array([0.0, math.pi / 2, math.pi])) == pytest.approx(0.5)


def test_coverage_batched_per_leg():
    x = np.stack([np.full(10, 0.5), np.linspace(0, math.pi, 10)])
    np.testing.assert_allclose(phase_coverage(x), [0.0, 0.5])


def test_body_pose_from_girdles():
    pose = body_pose_from_girdles(np.array([1.0, 1.0, 0.07]), np.array([0.0, 0.0, 0.07]))
    np.testing.assert_allclose(pose, [0.5, 0.5, math.pi / 4])
    with pytest.raises(ValueError, match="coincide"):
        body_pose_from_girdles(np.zeros(3), np.zeros(3))


def test_pose_change_in_earliest_frame():
    # facing +y at (1, 2); moved 1 m along +y and turned 0.1 rad: 1 m straight ahead
    change = pose_change(np.array([1.0, 2.0, math.pi / 2]), np.array([1.0, 3.0, math.pi / 2 + 0.1]))
    np.testing.assert_allclose(change, [1.0, 0.0, 0.1], atol=1e-12)
    # facing -x, moved to the robot's left (world -y)
    change = pose_change(np.array([0.0, 0.0, math.pi]), np.array([0.0, -0.5, math.pi]))
    np.testing.assert_allclose(change, [0.0, 0.5, 0.0], atol=1e-12)


def test_pose_stack_unwraps_yaw_across_pi():
    stack = PoseStack(1, length=3)
    stack.reset(np.array([0]), np.array([[0.0, 0.0, 3.1]]))
    stack.push(np.array([[0.0, 0.0, -3.1]]))  # crossed +pi: a small CCW turn
    assert stack.change()[0, 2] == pytest.approx(2 * math.pi - 6.2)
    stack.push(np.array([[0.0, 0.0, -3.0]]))
    assert stack.change()[0, 2] == pytest.approx(2 * math.pi - 6.1)


def test_stack_drops_earliest():
    stack = PhaseStack(2, length=3)
    stack.reset(np.array([0, 1]), np.zeros((2, 5)))
    for k in (1.0, 2.0, 3.0):
        stack.push(np.full((2, 5), k))
    assert stack.earliest()[0, 0] == 1.0 and stack.newest()[1, 0] == 3.0
    assert sorted(stack.values()[0, :, 0]) == [1.0, 2.0, 3.0]
