import numpy as np
import pytest

from salamander.pose import body_pose_from_girdles
from salamander.robot import load_robot_config
from salamander.sim_runner import RealTimePacer, SimRunner
from salamander.tg import rest_posture


@pytest.fixture(scope="module")
def runner():
    r = SimRunner(load_robot_config(), 0.01)
    yield r
    r.close()


def test_starts_settled_in_the_rest_posture_at_the_origin(runner):
    pos, vel, _ = runner.joint_state()
    np.testing.assert_allclose(pos, rest_posture(), atol=0.03)  # sag under the PD servo
    assert np.max(np.abs(vel)) < 0.05
    np.testing.assert_allclose(body_pose_from_girdles(*runner.girdles()), 0.0, atol=1e-3)
    assert runner.robot.n_substeps(0.01) == runner.sim.n_substeps == 2


def test_targets_by_name(runner):
    assert runner.set_targets(["s_2", "lf_1"], [0.1, -0.2]) is None
    assert runner.targets[13] == 0.1 and runner.targets[0] == -0.2
    assert "unknown" in runner.set_targets(["tail"], [0.0])
    assert "names" in runner.set_targets(["s_1"], [0.0, 1.0])
    assert "finite" in runner.set_targets(["s_1"], [float("nan")])
    assert runner.targets[12] == 0.0
    t0 = runner.time
    runner.step()
    assert runner.time == pytest.approx(t0 + 0.01)


def test_pacer_tracks_the_real_time_factor():
    p = RealTimePacer(3.0, 0.01, max_burst=10)
    assert p.due(100.0) == 0
    assert p.due(100.01) == 3  # 0.03 s of sim time due after 0.01 s wall
    assert p.due(100.01) == 0
    assert p.due(100.02) == 3


def test_pacer_drops_a_backlog_beyond_the_burst():
    p = RealTimePacer(1.0, 0.01, max_burst=5)
    p.due(0.0)
    assert p.due(1.0) == 5 and p.dropped == 95
    assert p.due(1.01) == 1
