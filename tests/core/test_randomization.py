"""Domain randomisation: ranges validated by key, drawn values inside them and in each robot's own
MjModel, the latency's held targets, and noise that is absent when its range is [0, 0].
"""

import copy

import mujoco
import numpy as np
import pytest
import torch
import yaml

from salamander.config import ConfigError
from salamander.env import EnvConfig, SalamanderEnv
from salamander.randomization import RandomizationConfig
from salamander.robot import Robot
from salamander.sim import BatchSim
from salamander_train.presets import PRESET_DIR, load_preset

RANGES = RandomizationConfig(friction_scale=(0.6, 1.4), mass_scale=(0.9, 1.1), kp_scale=(0.8, 1.2),
                             damping_scale=(0.7, 1.3), latency_steps=(0, 4), pose_noise_m=(1e-4, 1e-3))


def _env(randomization: RandomizationConfig | None, num: int = 4, seed: int = 0,
         steps: int = 300) -> SalamanderEnv:
    return SalamanderEnv(EnvConfig(num_envs=num, threads=1, episode_steps=steps,
                                   randomization=randomization), seed=seed)


@pytest.mark.parametrize("block, message", [
    ({"kp_scale": [1.2, 0.8]}, "env.randomization.kp_scale: high must be >= low, got [1.2, 0.8]"),
    ({"mass_scale": [0.0, 1.0]}, "env.randomization.mass_scale: must be > 0"),
    ({"friction_scale": [1.0]}, "env.randomization.friction_scale: must be a range [low, high], got [1.0]"),
    ({"latency_steps": [0, 5]}, "env.randomization.latency_steps: must lie in 0..4"),
    ({"latency_steps": [0.5, 1]}, "env.randomization.latency_steps[0]: expected an integer"),
    ({"pose_noise_m": [0.0, 0.5]}, "env.randomization.pose_noise_m: must lie in [0, 0.01] m"),
    ({"frction_scale": [1, 1]}, "unknown key env.randomization.frction_scale"),
])
def test_ranges_are_validated_on_load_naming_the_key(block, message, tmp_path):
    preset = yaml.safe_load((PRESET_DIR / "robust.yaml").read_text())
    preset["env"]["randomization"] = block
    path = tmp_path / "preset.yaml"
    path.write_text(yaml.safe_dump(preset))
    with pytest.raises(ConfigError) as err:
        load_preset(str(path))
    assert str(err.value).startswith(f"{path}: ") and message in str(err.value)


def test_the_shipped_presets_randomise_only_in_robust():
    assert load_preset("cpu").env.randomization is None and load_preset("paper").env.randomization is None
    robust = load_preset("robust")
    assert robust.env.randomization == RANGES and robust.env.commands == "continuous"
    assert robust.network == load_preset("cpu").network and robust.ppo == load_preset("cpu").ppo


def test_the_drawn_values_lie_in_their_ranges_and_reach_each_robots_model():
    env = _env(RANGES)
    robot, r = env.robot, env.randomizer
    base = Robot(robot.config).model  # the robot YAML's physics, untouched
    assert len({id(m) for m in env.sim.models}) == 4 and all(m is not robot.model for m in env.sim.models)
    for low, high, values in ((0.6, 1.4, r.friction), (0.9, 1.1, r.mass[:, 1:]), (0.8, 1.2, r.kp),
                              (0.7, 1.3, r.damping), (1e-4, 1e-3, r.noise_std)):
        assert np.all((values >= low) & (values <= high)) and np.unique(values).size == values.size
    assert np.all((r.latency >= 0) & (r.latency <= 4)) and r.latency.dtype.kind == "i"
    np.testing.assert_array_equal(r.mass[:, 0], 1.0)  # the world body
    dofs = robot.qvel_adr
    for i, m in enumerate(env.sim.models):
        assert m.geom_friction[robot.floor_geom, 0] == base.geom_friction[robot.floor_geom, 0] * r.friction[i]
        np.testing.assert_array_equal(m.body_mass, base.body_mass * r.mass[i])
        np.testing.assert_array_equal(m.body_inertia, base.body_inertia * r.mass[i][:, None])
        np.testing.assert_array_equal(m.actuator_gainprm[:, 0], base.actuator_gainprm[:, 0] * r.kp[i])
        np.testing.assert_array_equal(m.actuator_biasprm[:, 1], -base.actuator_gainprm[:, 0] * r.kp[i])
        np.testing.assert_array_equal(m.dof_damping[dofs], base.dof_damping[dofs] * r.damping[i])
        assert m.body_subtreemass[0] == pytest.approx(m.body_mass.sum())  # derived constants follow
    np.testing.assert_array_equal(robot.model.body_mass, base.body_mass)  # the shared model is not changed


def test_each_episode_draws_anew_at_its_reset():
    env = _env(RANGES, num=2, steps=3)
    env.episode_length_buf[:] = torch.tensor([0, 1])  # robot 1's episode ends one step earlier
    first = env.randomizer.state_dict()
    env.step(torch.zeros(2, 5))
    env.step(torch.zeros(2, 5))
    after = env.randomizer.state_dict()
    assert after["kp"][0] == first["kp"][0] and after["kp"][1] != first["kp"][1]
    model = env.sim.models[1]
    assert model.actuator_gainprm[0, 0] == env.robot.model.actuator_gainprm[0, 0] * after["kp"][1]


def test_a_latency_holds_the_previous_targets_for_its_physics_steps():
    robot = Robot()
    sim = BatchSim(robot, 1, n_substeps=20)
    start = np.full((1, 15), 0.1)
    sim.reset(np.array([0]), start, height=0.12, settle_steps=10)
    reference = mujoco.MjData(robot.model)
    mujoco.mj_copyData(reference, robot.model, sim.data[0])
    targets = np.full((1, 15), -0.2)
    sim.step(targets, hold_steps=np.array([3]))
    assert np.array_equal(reference.ctrl, start[0])  # by hand: 3 steps on the old targets, 17 on the new
    mujoco.mj_step(robot.model, reference, nstep=3)
    reference.ctrl[:] = targets[0]
    mujoco.mj_step(robot.model, reference, nstep=17)
    np.testing.assert_array_equal(sim.data[0].qpos, reference.qpos)
    np.testing.assert_array_equal(sim.data[0].ctrl, targets[0])
    sim.step(targets * 2, hold_steps=np.array([0]))  # no latency: all 20 steps on the new targets
    mujoco.mj_step(robot.model, reference, nstep=0)
    reference.ctrl[:] = targets[0] * 2
    mujoco.mj_step(robot.model, reference, nstep=20)
    np.testing.assert_array_equal(sim.data[0].qpos, reference.qpos)


def test_a_latency_as_long_as_the_control_period_is_refused():
    with pytest.raises(ValueError, match=r"latency_steps \[0, 4\] must stay below the control period's 4"):
        from salamander.randomization import Randomizer

        robot = Robot()
        Randomizer(RANGES, robot, [copy.copy(robot.model)], np.random.default_rng(0), n_substeps=4)


def _observations(env: SalamanderEnv, steps: int) -> list[torch.Tensor]:
    actions = torch.Generator().manual_seed(5)
    return [env.step(torch.randn(env.num_envs, 5, generator=actions))[0]["policy"] for _ in range(steps)]


def test_ranges_at_the_robots_own_values_and_no_noise_give_bit_identical_observations():
    plain, identity = _env(None, num=3), _env(RandomizationConfig(), num=3)
    assert torch.equal(plain.get_observations()["policy"], identity.get_observations()["policy"])
    for a, b in zip(_observations(plain, 8), _observations(identity, 8), strict=True):
        assert torch.equal(a, b)


def test_pose_noise_reaches_the_observation_and_nothing_else():
    quiet = RandomizationConfig()
    noisy = RandomizationConfig(pose_noise_m=(1e-3, 1e-3))
    a, b = _env(quiet, num=2), _env(noisy, num=2)
    np.testing.assert_array_equal(a.sim.front, b.sim.front)  # the same physics at the reset
    change_a, change_b = a.get_observations()["policy"][:, 3:6], b.get_observations()["policy"][:, 3:6]
    assert torch.equal(change_a, torch.zeros_like(change_a)) and torch.equal(change_a, change_b)
    oa, ob = _observations(a, 1)[0], _observations(b, 1)[0]
    assert torch.equal(oa[:, :3], ob[:, :3])  # the command
    assert not torch.equal(oa[:, 3:6], ob[:, 3:6])
    assert float((oa[:, 3:5] - ob[:, 3:5]).abs().max()) < 0.01  # millimetres of noise
