import math

import numpy as np
import pytest

from salamander.constants import OMEGA_MAX
from salamander.phase_generator import Mode, PhaseGenerator, TgSettings
from salamander.robot import target_bounds
from salamander.tg import joint_targets, rest_posture

LO, HI = target_bounds(0.05)


def make(**kw) -> PhaseGenerator:
    s = dict(period=0.02, velocity_timeout=0.3, ramp_time=0.5, initial_phase=(0.0,) * 5,
             lower=LO, upper=HI, max_rate=1.5)
    s.update(kw)
    return PhaseGenerator(TgSettings(**s))


def test_stands_in_the_rest_posture_until_the_first_velocity():
    g = make(initial_phase=(1.0, 2.0, 3.0, 4.0, 5.0))
    for k in range(100):
        assert g.step(0.02 * k) is Mode.STAND
    np.testing.assert_allclose(g.targets, rest_posture())
    np.testing.assert_allclose(g.phase, [1, 2, 3, 4, 5])


def test_walks_with_fixed_steps_and_rate_limited_targets():
    g = make()
    assert g.command(np.array([1.0, 0.5, -1.0, 0.0, 10.0]), now=0.0) is None
    assert g.step(0.02) is Mode.WALK
    # omega 10 is clipped to pi/2; one fixed step of 0.02 s.
    np.testing.assert_allclose(g.phase, np.mod([0.02, 0.01, -0.02, 0.0, 0.02 * OMEGA_MAX], 2 * np.pi))
    # from the rest posture the TG target (A cos 0.02 ...) is 0.26 rad away: 1.5 * 0.02 per step.
    assert np.max(np.abs(g.targets - rest_posture())) == pytest.approx(0.03)
    for k in range(2, 20):
        g.command(np.array([1.0, 0.5, -1.0, 0.0, 10.0]), now=0.02 * k)
        g.step(0.02 * k)
    np.testing.assert_allclose(g.targets, joint_targets(g.phase))  # caught up after ~9 steps


def test_stale_velocities_ramp_to_zero_and_hold():
    g = make()
    g.command(np.full(5, 1.0), now=0.0)
    t = 0.0
    while t < 0.3 - 1e-9:
        t += 0.02
        assert g.step(t) is Mode.WALK
    decay = OMEGA_MAX * 0.02 / 0.5  # 0.0628 rad/s per step
    omegas = []
    for _ in range(20):
        t += 0.02
        assert g.step(t) is Mode.HOLD
        omegas.append(g.omega[0])
    assert omegas[0] == pytest.approx(1.0 - decay)
    assert omegas[1] == pytest.approx(1.0 - 2 * decay)
    assert omegas[-1] == 0.0 and math.ceil(1.0 / decay) == 16
    held = g.phase.copy()
    g.step(t + 0.02)
    np.testing.assert_allclose(g.phase, held)
    g.command(np.full(5, 0.5), now=t + 0.04)  # fresh again: walks on from the held phases
    assert g.step(t + 0.04) is Mode.WALK
    np.testing.assert_allclose(g.phase, held + 0.01)


def test_zero_velocities_hold():
    g = make()
    g.command(np.zeros(5), now=0.0)
    assert g.step(0.02) is Mode.HOLD


def test_unusable_velocities_are_refused():
    g = make()
    assert "not finite" in g.command(np.array([np.nan, 0, 0, 0, 0]), 0.0)
    assert "shape" in g.command(np.zeros(4), 0.0)
    assert g.step(0.02) is Mode.STAND


def test_clock_jump_back_restarts_the_timeout():
    g = make()
    g.command(np.full(5, 1.0), now=100.0)
    assert g.step(0.02) is Mode.WALK  # sim restarted at 0: not stale, not "in the future"


def test_settings_refuse_disabled_watchdog():
    with pytest.raises(ValueError):
        make(velocity_timeout=0.0)
    with pytest.raises(ValueError):
        make(initial_phase=(0.0,) * 4)


def test_a_late_tick_integrates_the_elapsed_time_up_to_one_control_period():
    g = make()
    g.command(np.full(5, 1.0), now=0.0)
    g.step(0.02)
    g.step(0.05)  # 0.03 s late tick
    np.testing.assert_allclose(g.phase, 0.05)
    g.command(np.full(5, 1.0), now=5.0)
    g.step(5.0)  # a 4.95 s stall counts as one control period
    np.testing.assert_allclose(g.phase, 0.15)
    g.step(4.0)  # clock jumped back: no step
    np.testing.assert_allclose(g.phase, 0.15)
