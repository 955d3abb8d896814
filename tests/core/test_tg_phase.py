import math

import numpy as np
import pytest

from salamander.constants import JOINT_NAMES, OMEGA_MAX, TG_AMPLITUDE, TG_OFFSET
from salamander.phase import action_to_phase_velocity, integrate_phase
from salamander.tg import joint_targets, rest_posture

A, OFF = math.pi / 12, 31 * math.pi / 180


def test_paper_constants():
    assert TG_AMPLITUDE == pytest.approx(A) and TG_OFFSET == pytest.approx(OFF)
    assert OMEGA_MAX == pytest.approx(math.pi / 2)


def test_tg_hand_values():
    # LF at 0, LH at pi/2, RF at pi, RH at 3pi/2, spine at pi
    u = joint_targets(np.array([0.0, math.pi / 2, math.pi, 3 * math.pi / 2, math.pi]))
    expected = [A, OFF, A,  0.0, OFF + A, 0.0,  -A, OFF, -A,  0.0, OFF - A, 0.0,  -A, -A, -A]
    np.testing.assert_allclose(u, expected, atol=1e-12)
    assert u.shape == (len(JOINT_NAMES),)


def test_tg_batched_and_bounds():
    rng = np.random.default_rng(1)
    phases = rng.uniform(0, 2 * math.pi, size=(7, 3, 5))
    u = joint_targets(phases)
    assert u.shape == (7, 3, 15)
    np.testing.assert_allclose(u[2, 1], joint_targets(phases[2, 1]))
    legs2 = u[..., [1, 4, 7, 10]]
    assert legs2.min() >= OFF - A - 1e-12 and legs2.max() <= OFF + A + 1e-12


def test_rest_posture():
    np.testing.assert_allclose(rest_posture(), [0, OFF, 0] * 4 + [0, 0, 0])


def test_phase_integration_wraps_both_ways():
    dt = 0.1
    up = integrate_phase(np.array([2 * math.pi - 0.05]), np.array([math.pi / 2]), dt)
    np.testing.assert_allclose(up, [math.pi / 2 * dt - 0.05])
    down = integrate_phase(np.array([0.05]), np.array([-math.pi / 2]), dt)
    np.testing.assert_allclose(down, [2 * math.pi + 0.05 - math.pi / 2 * dt])


def test_phase_velocity_is_clipped():
    np.testing.assert_allclose(integrate_phase(np.zeros(2), np.array([10.0, -10.0]), 0.1),
                               [math.pi / 20, 2 * math.pi - math.pi / 20])
    np.testing.assert_allclose(action_to_phase_velocity(np.array([0.5, 3.0, -3.0])),
                               [math.pi / 4, math.pi / 2, -math.pi / 2])
