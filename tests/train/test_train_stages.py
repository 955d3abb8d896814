"""Training stages of a preset: validated on load, and applied by `train` from their iteration on."""

import dataclasses

import numpy as np
import pytest
import torch

from salamander.config import ConfigError
from salamander.constants import ACTION_DIM
from salamander.env import EnvConfig, SalamanderEnv
from salamander.reward import RewardConfig
from salamander_train import train as train_module
from salamander_train.presets import TrainStage, load_preset
from salamander_train.train import train

PAPER = [0.1, 0.1, 0.1, 0.1, 0.1, 0.01]
HEAVY_YAW = [0.1, 0.1, 0.1, 0.5, 0.1, 0.01]


def test_settings_follow_the_last_stage_that_set_them():
    cfg = dataclasses.replace(load_preset("paper"), stages=[
        TrainStage(10, weights=HEAVY_YAW),
        TrainStage(20, action_std_max=0.5, reward_shape={"beta": 3.0}),
        TrainStage(30, weights=[0.2] * 6)])
    assert cfg.reward_weights(0) == PAPER and cfg.reward_weights(9) == PAPER
    assert cfg.reward_weights(10) == HEAVY_YAW and cfg.reward_weights(29) == HEAVY_YAW
    assert cfg.reward_weights(30) == [0.2] * 6 and cfg.reward_weights(10**6) == [0.2] * 6
    assert cfg.action_std_max(19) is None and cfg.action_std_max(20) == cfg.action_std_max(99) == 0.5
    assert cfg.reward_config(19) == RewardConfig(weights=HEAVY_YAW)
    assert cfg.reward_config(20) == RewardConfig(beta=3.0, weights=HEAVY_YAW)
    assert cfg.reward_config(30) == RewardConfig(beta=3.0, weights=[0.2] * 6)


def test_shipped_cpu_preset_stages_load():
    cfg = load_preset("cpu")
    assert [s.from_iteration for s in cfg.stages] == sorted(s.from_iteration for s in cfg.stages)
    assert all(s.reason for s in cfg.stages), "every stage says why it deviates from the paper"


@pytest.mark.parametrize("stages, key", [
    ("  - {from_iteration: 5, weights: [0.1, 0.1]}\n", "stages[0].weights"),
    ("  - {from_iteration: 5, weights: [0.1, 0.1, 0.1, -1, 0.1, 0.01]}\n", "stages[0].weights"),
    ("  - {from_iteration: 5, action_std_max: 0}\n", "stages[0].action_std_max"),
    ("  - {from_iteration: 5, mirror_loss_coeff: -1}\n", "stages[0].mirror_loss_coeff"),
    ("  - {from_iteration: 5, reward_shape: {gamma: 1.0}}\n", "stages[0].reward_shape.gamma"),
    ("  - {from_iteration: 5, reward_shape: {beta: -1.0}}\n", "stages[0].reward_shape.beta"),
    ("  - {from_iteration: 5}\n  - {from_iteration: 5}\n", "stages"),
    ("  - {from: 5, weights: [0.1, 0.1, 0.1, 0.1, 0.1, 0.01]}\n", "stages[0].from"),
])
def test_bad_stage_names_file_and_key(tmp_path, stages, key):
    path = tmp_path / "preset.yaml"
    path.write_text("stages:\n" + stages)
    with pytest.raises(ConfigError) as err:
        load_preset(str(path))
    assert str(path) in str(err.value) and key in str(err.value)


def test_coverage_ablation_keeps_w6_zero_in_every_stage():
    env = SalamanderEnv(EnvConfig(num_envs=2, threads=1, coverage_reward=False))
    try:
        env.set_reward(RewardConfig(weights=HEAVY_YAW))
        assert env.reward.weights == [0.1, 0.1, 0.1, 0.5, 0.1, 0.0]
        with pytest.raises(ValueError, match="6 entries"):
            env.set_reward(RewardConfig(weights=[0.1] * 5))
    finally:
        env.close()


def test_env_rewards_progress_with_the_stage_lateral_boost():
    """The same step, rewarded on progress alone: a stage's beta scales r_toward by
    (alpha + beta |v*_y|) / (alpha + 1.5 |v*_y|) for each robot's command."""
    rewards, lateral = [], None
    for beta in (1.5, 3.5):
        env = SalamanderEnv(EnvConfig(num_envs=4, threads=1), seed=3)
        try:
            env.set_reward(RewardConfig(beta=beta, weights=[1.0, 0, 0, 0, 0, 0]))
            _, reward, _, _ = env.step(torch.full((4, ACTION_DIM), 0.5))
            rewards.append(reward.numpy())
            lateral = np.abs(env.controller.command[:, 1])
        finally:
            env.close()
    assert np.any(np.abs(rewards[0]) > 1e-6) and lateral.max() > 0.5  # a lateral command is there
    np.testing.assert_allclose(rewards[1], rewards[0] * (1 + 3.5 * lateral) / (1 + 1.5 * lateral),
                               rtol=1e-5, atol=1e-9)


def test_train_switches_settings_at_the_stage_and_on_resume(tmp_path, monkeypatch):
    weights, betas, stds = [], [], []
    set_reward, cap = SalamanderEnv.set_reward, train_module._cap_action_std

    def spy_reward(self, reward):
        weights.append(list(reward.weights))
        betas.append(reward.beta)
        set_reward(self, reward)

    def spy_cap(runner, value):
        cap(runner, value)
        dist = runner.alg.actor.distribution
        dist.update(torch.zeros(1, ACTION_DIM))  # the std sampled around any mean
        stds.append(float(dist.std.detach().max()))

    modes = []
    set_mode = train_module._set_symmetry_mode

    def spy_mode(runner, coeff):
        set_mode(runner, coeff)
        sym = runner.alg.symmetry
        modes.append((sym.use_data_augmentation, sym.use_mirror_loss, sym.mirror_loss_coeff))

    monkeypatch.setattr(SalamanderEnv, "set_reward", spy_reward)
    monkeypatch.setattr(train_module, "_cap_action_std", spy_cap)
    monkeypatch.setattr(train_module, "_set_symmetry_mode", spy_mode)
    base = load_preset("cpu")
    cfg = dataclasses.replace(
        base, env=dataclasses.replace(base.env, num_envs=4, threads=1),
        network=dataclasses.replace(base.network, init_std=1.0),
        runner=dataclasses.replace(base.runner, num_steps_per_env=4, save_interval=1),
        stages=[TrainStage(2, weights=HEAVY_YAW, action_std_max=0.25, mirror_loss_coeff=0.5,
                           reward_shape={"beta": 3.0})])
    train(cfg, tmp_path / "run", seed=0, resume=False, device="cpu", iterations=3)
    # after env construction: the settings before iterations 0, 1, 2 and after the last one
    assert weights[1:] == [PAPER, PAPER, HEAVY_YAW, HEAVY_YAW]
    assert betas[1:] == [1.5, 1.5, 3.0, 3.0]
    assert stds[0] > 0.9 and stds[1] > 0.9 and stds[2] == pytest.approx(0.25)
    augment, mirror = (True, False, 0.0), (False, True, 0.5)
    assert modes == [augment, augment, mirror, mirror]
    weights.clear()
    betas.clear()
    stds.clear()
    modes.clear()
    train(cfg, tmp_path / "run", seed=0, resume=True, device="cpu", iterations=4)
    assert weights[1] == HEAVY_YAW and betas[1] == 3.0  # resumed inside the stage
    assert stds[0] == pytest.approx(0.25)
    assert modes[0] == mirror
