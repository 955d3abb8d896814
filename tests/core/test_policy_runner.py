import numpy as np
import pytest

from salamander.constants import OMEGA_MAX
from salamander.policy_runner import PolicyRunner


class Recorder:
    """A stand-in policy: a constant raw action, remembering what it observed."""

    def __init__(self, action):
        self.action = np.asarray(action, dtype=float)
        self.observations = []

    def __call__(self, obs):
        self.observations.append(obs.copy())
        return self.action[None]


def fed(runner, now, pose=(0.0, 0.0, 0.0), phase=(0.0,) * 5):
    runner.on_pose(np.array(pose), now)
    runner.on_phase(np.array(phase), now)
    return runner.tick(now)


def test_nothing_before_the_first_command():
    r = PolicyRunner(Recorder([0.5] * 5), pose_timeout=0.5)
    tick = fed(r, 0.1)
    assert tick.omega is None and tick.status == "standby"


def test_walks_with_mapped_and_clipped_velocities():
    p = Recorder([0.5, -0.5, 2.0, -3.0, 0.0])
    r = PolicyRunner(p, pose_timeout=0.5)
    r.set_command(np.array([1.0, 0.0, 0.0]))
    tick = fed(r, 0.1)
    assert tick.status == "walk"
    np.testing.assert_allclose(tick.omega, [0.5 * OMEGA_MAX, -0.5 * OMEGA_MAX, OMEGA_MAX, -OMEGA_MAX, 0])
    obs = p.observations[0][0]
    np.testing.assert_allclose(obs[:3], [1, 0, 0])
    np.testing.assert_allclose(obs[3:6], 0)  # fresh stacks: no pose change yet
    np.testing.assert_allclose(obs[6:16], [0, 1] * 5)  # sin, cos of the measured phases


def test_measured_pose_and_phase_enter_the_stacks():
    p = Recorder([0.0] * 5)
    r = PolicyRunner(p, pose_timeout=0.5)
    r.set_command(np.array([1.0, 0.0, 0.0]))
    fed(r, 0.1, pose=(1.0, 2.0, 0.5))
    fed(r, 0.2, pose=(1.0 + np.cos(0.5) * 0.1, 2.0 + np.sin(0.5) * 0.1, 0.6), phase=(1.0,) * 5)
    obs = p.observations[1][0]
    np.testing.assert_allclose(obs[3:6], [0.1, 0.0, 0.1], atol=1e-12)  # in the first body frame
    np.testing.assert_allclose(obs[6:8], [np.sin(1.0), np.cos(1.0)])


def test_stop_publishes_zeros():
    r = PolicyRunner(Recorder([1.0] * 5), pose_timeout=0.5)
    r.set_command(np.zeros(3))
    tick = fed(r, 0.1)
    assert tick.status == "stop"
    assert np.array_equal(tick.omega, np.zeros(5))


def test_stale_inputs_give_zeros_once_logged_then_resume_with_fresh_stacks():
    p = Recorder([1.0] * 5)
    r = PolicyRunner(p, pose_timeout=0.5)
    r.set_command(np.array([1.0, 0.0, 0.0]))
    fed(r, 0.1, pose=(0.0, 0.0, 0.0))
    stale = [r.tick(t) for t in (0.5, 0.7, 0.9)]
    assert stale[0].status == "walk"  # 0.4 s old: still fresh
    assert [t.status for t in stale[1:]] == ["stale", "stale"]
    assert "body_pose 0.60 s old" in stale[1].note and stale[2].note is None
    assert np.array_equal(stale[1].omega, np.zeros(5))
    back = fed(r, 1.0, pose=(1.0, 0.0, 0.0))
    assert back.status == "walk" and "resuming" in back.note
    np.testing.assert_allclose(p.observations[-1][0][3:6], 0)  # no jump 0 -> 1 m in the stack


def test_clock_jump_back_drops_the_inputs_and_resets():
    p = Recorder([1.0] * 5)
    r = PolicyRunner(p, pose_timeout=0.5)
    r.set_command(np.array([1.0, 0.0, 0.0]))
    fed(r, 10.0, pose=(5.0, 0.0, 0.0))
    tick = r.tick(0.1)
    assert "jumped back" in tick.note and tick.status == "stale"
    fed(r, 0.2, pose=(0.0, 0.0, 0.0))
    np.testing.assert_allclose(p.observations[-1][0][3:6], 0)


@pytest.mark.parametrize(("reset", "expected_dx"), [(True, 0.0), (False, 0.2)])
def test_command_switch_resets_the_stacks_when_asked(reset, expected_dx):
    p = Recorder([0.0] * 5)
    r = PolicyRunner(p, pose_timeout=0.5, reset_on_command=reset)
    r.set_command(np.array([1.0, 0.0, 0.0]))
    fed(r, 0.1, pose=(0.0, 0.0, 0.0))
    fed(r, 0.2, pose=(0.1, 0.0, 0.0))
    r.set_command(np.array([1.0, 0.0, 0.0]))  # the same command again: no reset
    fed(r, 0.3, pose=(0.2, 0.0, 0.0))
    assert p.observations[-1][0][3] == pytest.approx(0.2)
    r.set_command(np.array([0.0, -1.0, 0.0]))
    fed(r, 0.4, pose=(0.2, 0.0, 0.0))
    assert p.observations[-1][0][3] == pytest.approx(expected_dx)


@pytest.mark.parametrize("bad", [(np.nan, 0.0, 0.0), (0.0, 0.0, np.inf), (2.0, 0.0, 0.0)])
def test_a_bad_pose_is_rejected_and_ages_into_stale_then_good_poses_resume(bad):
    """NaN, inf or a 2 m jump in 0.1 s: the last good pose stays, goes stale, phases held."""
    p = Recorder([1.0] * 5)
    r = PolicyRunner(p, pose_timeout=0.5)
    r.set_command(np.array([1.0, 0.0, 0.0]))
    assert fed(r, 0.1).status == "walk"
    ticks = []
    for t in (0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8):
        assert r.on_pose(np.array(bad), t) is not None
        r.on_phase(np.zeros(5), t)
        ticks.append(r.tick(t))
    assert [t.status for t in ticks] == ["walk"] * 5 + ["stale"] * 2  # 0.7 - 0.1 > 0.5
    assert np.array_equal(ticks[5].omega, np.zeros(5))
    assert "6 rejected since, last: " in ticks[5].note and ticks[6].note is None
    assert (r.pose_guard.rejected, len(p.observations)) == (7, 6)
    back = fed(r, 0.9, pose=(0.05, 0.0, 0.0))
    assert back.status == "walk" and "resuming" in back.note
    assert r.pose_guard.streak == 0


def test_a_rejected_pose_never_reaches_the_stacks():
    p = Recorder([0.0] * 5)
    r = PolicyRunner(p, pose_timeout=0.5)
    r.set_command(np.array([1.0, 0.0, 0.0]))
    fed(r, 0.1, pose=(1.0, 0.0, 0.0))
    assert "jumped" in r.on_pose(np.array([5.0, 0.0, 0.0]), 0.15)
    r.on_phase(np.zeros(5), 0.2)
    r.tick(0.2)
    np.testing.assert_allclose(p.observations[-1][0][3:6], 0)  # still the pose of t = 0.1


def test_the_motion_bound_is_timed_by_the_measurement_stamp_not_the_arrival():
    """A walk of 0.05 m per 0.1 s delivered in one burst after a stall: plausible by its stamps.

    Judged by arrival (all at t = 1.0) each 0.05 m step exceeds the 0.03 m slack; judged by the
    stamps it is 0.5 m/s, well under the 2 m/s bound.
    """
    burst = [((0.05 * k, 0.0, 0.0), 0.5 + 0.1 * k) for k in range(5)]
    stamped = PolicyRunner(Recorder([0.0] * 5), pose_timeout=0.5)
    assert [stamped.on_pose(np.array(pose), 1.0, measured_at=t) for pose, t in burst] == [None] * 5
    by_arrival = PolicyRunner(Recorder([0.0] * 5), pose_timeout=0.5)
    reasons = [by_arrival.on_pose(np.array(pose), 1.0) for pose, _ in burst]
    assert reasons[0] is None and all("jumped" in r for r in reasons[1:])


def test_clock_jump_back_also_resets_the_pose_reference():
    r = PolicyRunner(Recorder([0.0] * 5), pose_timeout=0.5)
    r.set_command(np.array([1.0, 0.0, 0.0]))
    fed(r, 10.0, pose=(5.0, 0.0, 0.0))
    r.tick(0.1)  # the simulation restarted
    assert r.on_pose(np.array([0.0, 0.0, 0.0]), 0.1) is None
