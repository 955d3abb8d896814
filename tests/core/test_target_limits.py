"""Unit and property tests of the TG's clamp / rate limit."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from salamander.constants import NUM_JOINTS
from salamander.robot import target_bounds
from salamander.target_limits import limit_targets
from salamander.tg import joint_targets

LO, HI = target_bounds(0.05)


def test_hand_computed_rate_limit_and_clamp():
    lo, hi = np.array([-1.0, -1.0, -1.0]), np.array([1.0, 1.0, 1.0])
    prev = np.array([0.0, 0.9, -2.0])
    out = limit_targets(np.array([0.5, 5.0, 0.0]), prev, lo, hi, max_step=0.1)
    # 0 -> 0.1 (rate), 0.9 -> 1.0 (rate would allow 1.0, clamp to 1.0), -2 -> -1.9 -> clamp -1.
    np.testing.assert_allclose(out, [0.1, 1.0, -1.0])


def test_non_finite_targets_keep_the_previous_value():
    out = limit_targets(np.array([np.nan, np.inf]), np.array([0.2, 0.3]), -np.ones(2), np.ones(2), 0.5)
    np.testing.assert_allclose(out, [0.2, 0.3])


def test_negative_step_is_refused():
    with pytest.raises(ValueError):
        limit_targets(np.zeros(2), np.zeros(2), -np.ones(2), np.ones(2), -0.1)


def test_tg_targets_lie_inside_the_bounds():
    phases = np.random.default_rng(0).uniform(0, 2 * np.pi, (1000, 5))
    t = joint_targets(phases)
    assert np.all(t >= LO) and np.all(t <= HI)


finite = st.floats(-1e6, 1e6, allow_nan=False)
anything = st.floats(allow_nan=True, allow_infinity=True, width=64)


@settings(max_examples=300, deadline=None)
@given(target=arrays(float, NUM_JOINTS, elements=anything),
       previous=arrays(float, NUM_JOINTS, elements=finite),
       max_step=st.floats(0.0, 10.0))
def test_targets_never_leave_their_limits(target, previous, max_step):
    out = limit_targets(target, previous, LO, HI, max_step)
    assert np.all(np.isfinite(out))
    assert np.all(out >= LO) and np.all(out <= HI)


@settings(max_examples=300, deadline=None)
@given(target=arrays(float, NUM_JOINTS, elements=anything),
       unit=arrays(float, NUM_JOINTS, elements=st.floats(0.0, 1.0)),
       max_step=st.floats(0.0, 1.0))
def test_from_inside_the_limits_steps_never_exceed_the_rate(target, unit, max_step):
    previous = LO + unit * (HI - LO)
    out = limit_targets(target, previous, LO, HI, max_step)
    assert np.all(np.abs(out - previous) <= max_step + 1e-12)


@settings(max_examples=50, deadline=None)
@given(start=arrays(float, NUM_JOINTS, elements=st.floats(-3.0, 3.0)),
       targets=st.lists(arrays(float, NUM_JOINTS, elements=anything), min_size=1, max_size=30))
def test_a_sequence_of_targets_stays_inside(start, targets):
    out = start
    for t in targets:
        out = limit_targets(t, out, LO, HI, 1.5 * 0.02)
        assert np.all(out >= LO) and np.all(out <= HI)
