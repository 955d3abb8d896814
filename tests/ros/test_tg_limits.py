"""Property test: tg_node's joint targets never leave their limits.

tg_node computes every target with the core's PhaseGenerator (integration, STAND / WALK /
HOLD, ramp) and `limit_targets`, with the envelope of config/robot.yaml; this drives that
exact path with arbitrary phase velocities (non-finite, out of range), arbitrary tick timing
(late, repeated, a clock that jumps back) and arbitrary gaps, no ROS needed. The function-level
properties of `limit_targets` are in tests/core/test_target_limits.py.
"""

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from salamander.phase_generator import PhaseGenerator, TgSettings
from salamander.robot import load_robot_config, target_bounds

ROBOT = load_robot_config()
LO, HI = target_bounds(ROBOT.targets.margin)
PERIOD = 0.02

velocity = st.one_of(st.floats(-100, 100), st.just(float("nan")), st.just(float("inf")))
event = st.tuples(
    st.floats(-0.5, 1.0),  # time advance to the next tick (negative: the clock jumped back)
    st.one_of(st.none(), st.lists(velocity, min_size=5, max_size=5)),  # phase_velocity or none
)


@settings(max_examples=200, deadline=None)
@given(initial=st.lists(st.floats(-10, 10), min_size=5, max_size=5),
       events=st.lists(event, min_size=1, max_size=80))
def test_tg_targets_stay_inside_the_envelope_and_rate_limit(initial, events):
    tg = PhaseGenerator(TgSettings(PERIOD, 0.3, 0.5, tuple(initial), LO, HI, ROBOT.targets.max_rate))
    now, previous = 0.0, tg.targets.copy()
    for k, (advance, omega) in enumerate(events):
        now += advance
        if omega is not None:
            tg.command(np.array(omega), now)
        tg.step(now)
        assert np.all(np.isfinite(tg.targets))
        assert np.all(tg.targets >= LO) and np.all(tg.targets <= HI)
        dt = PERIOD if k == 0 else min(max(advance, 0.0), 0.1)  # the TG's step: elapsed, clipped
        step_limit = ROBOT.targets.max_rate * dt + 1e-12
        assert np.all(np.abs(tg.targets - previous) <= step_limit)
        assert np.all((tg.phase >= 0) & (tg.phase < 2 * np.pi))
        previous = tg.targets.copy()
