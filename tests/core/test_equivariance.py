"""Simulated transitions are equivariant under the group: the model and the tables agree."""

import mujoco
import numpy as np
import pytest

from salamander import symmetry as S
from salamander.robot import Robot
from salamander.state_symmetry import map_body_positions, map_state
from salamander.tg import joint_targets

TOL = 1e-4  # m, rad: never loosen this; fix the model instead


def _rollout(robot, qpos, qvel, phase, omega, steps=10):
    m = robot.model
    d = mujoco.MjData(m)
    d.qpos[:], d.qvel[:] = qpos, qvel
    n = robot.n_substeps(0.1)
    for _ in range(steps):
        phase = np.mod(phase + omega * 0.1, 2 * np.pi)
        d.ctrl[:] = joint_targets(phase)
        mujoco.mj_step(m, d, nstep=n)
    mujoco.mj_kinematics(m, d)
    return d.qpos.copy(), d.xpos.copy()


def _random_state(robot, seed):
    """A moving state: settled from a random TG posture, then walked for 0.5 s."""
    rng = np.random.default_rng(seed)
    m = robot.model
    d = mujoco.MjData(m)
    phase = rng.uniform(0, 2 * np.pi, 5)
    omega = rng.uniform(-np.pi / 2, np.pi / 2, 5)
    d.qpos[robot.qpos_adr] = joint_targets(phase)
    d.qpos[2] = 0.11
    d.ctrl[:] = joint_targets(phase)
    mujoco.mj_step(m, d, nstep=60)
    for _ in range(5):
        phase = np.mod(phase + omega * 0.1, 2 * np.pi)
        d.ctrl[:] = joint_targets(phase)
        mujoco.mj_step(m, d, nstep=robot.n_substeps(0.1))
    return d.qpos.copy(), d.qvel.copy(), phase, rng.uniform(-np.pi / 2, np.pi / 2, 5)


def equivariance_error(robot, g, seed) -> float:
    """max |step(g > s, g > a) - g > step(s, a)| over joint angles and body positions, 1 s held."""
    qpos, qvel, phase, omega = _random_state(robot, seed)
    q_a, x_a = _rollout(robot, qpos, qvel, phase, omega)
    gq, gv = map_state(robot, g, qpos, qvel)
    q_b, x_b = _rollout(robot, gq, gv, S.phase_map(g, phase), S.action_matrix(g) @ omega)
    want_q, _ = map_state(robot, g, q_a, np.zeros(robot.model.nv))
    want_x = map_body_positions(robot.model, g, x_a)
    joint_err = np.abs(q_b[robot.qpos_adr] - want_q[robot.qpos_adr]).max()
    return max(joint_err, np.abs(x_b[1:] - want_x[1:]).max())


@pytest.fixture(scope="module")
def robot():
    return Robot()


@pytest.mark.parametrize("g", S.GROUP[1:], ids=lambda g: g.name)
@pytest.mark.parametrize("seed", [0, 1])
def test_transitions_are_equivariant(robot, g, seed):
    assert equivariance_error(robot, g, seed) < TOL


def test_state_moves_enough_to_matter(robot):
    qpos, _, _, _ = _random_state(robot, 0)
    q_a, _ = _rollout(robot, *_random_state(robot, 0))
    assert np.linalg.norm(q_a[:2] - qpos[:2]) > 0.005


def _heavier_left_front_leg(robot):
    for name in ("lf_hip", "lf_thigh", "lf_shank"):
        b = robot.model.body(name).id
        robot.model.body_mass[b] *= 1.05
        robot.model.body_inertia[b] *= 1.05


def _flipped_axis(robot):
    robot.model.jnt_axis[robot.model.joint("rh_3").id] *= -1


@pytest.mark.parametrize("breaker", [_heavier_left_front_leg, _flipped_axis])
def test_the_check_has_teeth(breaker):
    broken = Robot()
    breaker(broken)
    errors = [equivariance_error(broken, g, 0) for g in S.GROUP[1:]]
    assert max(errors) > 3 * TOL
