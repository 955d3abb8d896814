"""Phases stay in [0, 2 pi) (docs/INTERFACES.md), also for a tiny negative increment."""

import numpy as np

from salamander.phase import TWO_PI, integrate_phase


def test_a_tiny_negative_step_from_zero_wraps_to_zero_not_two_pi():
    out = integrate_phase(np.zeros(5), np.full(5, -1e-17), 0.1)
    assert np.all(out >= 0.0) and np.all(out < TWO_PI)
    np.testing.assert_array_equal(out, 0.0)


def test_ordinary_wrap():
    np.testing.assert_allclose(integrate_phase(np.array([0.01]), np.array([-1.0]), 0.1), TWO_PI - 0.09)
