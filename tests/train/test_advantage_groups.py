"""Advantages standardised within each gait category: every category pulls on the policy with the
weight of its samples, whatever the spread of its returns.
"""

import dataclasses
from pathlib import Path

import numpy as np
import pytest
import torch
import yaml
from rsl_rl.runners import OnPolicyRunner
from train_cli import cli

from salamander import config
from salamander.env import SalamanderEnv
from salamander.gaits import CATEGORIES, COMMAND_TABLE, GAITS
from salamander_train.advantage_groups import (
    CategoryPPO,
    CategorySharedBackbonePPO,
    command_categories,
    standardise_within,
)
from salamander_train.presets import load_preset
from salamander_train.train import runner_config


def test_each_repertoire_command_is_read_as_its_gaits_category():
    got = command_categories(torch.as_tensor(COMMAND_TABLE, dtype=torch.float32)).tolist()
    assert [CATEGORIES[i] for i in got] == [g.category for g in GAITS]


def test_a_stack_of_commands_keeps_its_shape():
    # (steps, envs, 3) as the rollout storage holds them: forward, left lateral, cw rotational
    cmd = torch.tensor([[[1.0, 0.0, 0.0], [0.0, 1.0, 0.0]], [[0.0, 0.0, -1.0], [1.0, 0.0, 0.0]]])
    assert command_categories(cmd).tolist() == [[0, 1], [2, 0]]


def test_values_are_standardised_within_each_group_by_hand():
    values = torch.tensor([1.0, 3.0, 10.0, 20.0, 30.0, 5.0])
    groups = torch.tensor([0, 0, 1, 1, 1, 2])
    got = standardise_within(values, groups)
    # group 0: mean 2, std sqrt(2); group 1: mean 20, std 10; group 2 is one sample: 0
    s = 1 / np.sqrt(2)
    np.testing.assert_allclose(got.numpy(), [-s, s, -1.0, 0.0, 1.0, 0.0], atol=1e-6)


def test_a_small_spread_category_weighs_as_much_as_a_large_one():
    """Batch-wide, the category whose returns spread 10x less gets 1/10 of the weight per sample;
    within categories both get the same."""
    rng = np.random.default_rng(0)
    small, large = rng.normal(0, 0.01, 500), rng.normal(0, 0.1, 500)
    values = torch.as_tensor(np.concatenate([small, large]), dtype=torch.float32)
    groups = torch.tensor([1] * 500 + [0] * 500)
    batch = (values - values.mean()) / values.std()
    assert batch[:500].abs().sum() / batch[500:].abs().sum() < 0.15
    within = standardise_within(values, groups)
    assert within[:500].abs().sum() / within[500:].abs().sum() == pytest.approx(1.0, abs=0.05)


def _runner(value_network: str, normalization: str) -> tuple[OnPolicyRunner, SalamanderEnv]:
    cfg = load_preset("cpu")
    cfg = dataclasses.replace(
        cfg, env=dataclasses.replace(cfg.env, num_envs=8, threads=1, gaits=(1, 3, 5, 7)),
        network=dataclasses.replace(cfg.network, hidden_dims=[16, 8], value_network=value_network),
        ppo=dataclasses.replace(cfg.ppo, advantage_normalization=normalization),
        runner=dataclasses.replace(cfg.runner, num_steps_per_env=8))
    env = SalamanderEnv(cfg.env)
    return OnPolicyRunner(env, runner_config(cfg), log_dir=None, device="cpu"), env


def _rollout(runner: OnPolicyRunner, env: SalamanderEnv) -> None:
    """Eight steps of the stochastic policy into the rollout storage, as training collects them."""
    alg, obs = runner.alg, env.get_observations()
    with torch.inference_mode():
        for _ in range(8):
            obs, rew, dones, extras = env.step(alg.act(obs))
            alg.process_env_step(obs, rew, dones, extras)
    runner.last_obs = obs


@pytest.mark.parametrize(("value_network", "algorithm"),
                         [("separate", CategoryPPO), ("shared", CategorySharedBackbonePPO)])
def test_a_rollouts_advantages_have_mean_0_std_1_in_every_category(value_network, algorithm):
    runner, env = _runner(value_network, "category")
    try:
        assert type(runner.alg) is algorithm
        _rollout(runner, env)
        alg = runner.alg
        alg.compute_returns(runner.last_obs)
        st = alg.storage
        adv = st.advantages.squeeze(-1)
        groups = command_categories(st.observations["policy"][..., :3])
        assert sorted(torch.unique(groups).tolist()) == [0, 1, 2, 3]  # linear .. curved
        for g in range(4):
            a = adv[groups == g]
            assert float(a.mean()) == pytest.approx(0.0, abs=1e-5)
            assert float(a.std()) == pytest.approx(1.0, abs=1e-4)
        raw = st.returns - st.values  # the raw advantages are left as rsl-rl computed them
        assert not torch.allclose(raw, st.advantages)
        assert runner.alg.normalize_advantage_per_mini_batch is False
    finally:
        env.close()


def test_batch_normalization_keeps_rsl_rls_own_ppo():
    runner, env = _runner("separate", "batch")
    try:
        assert runner_config(load_preset("paper"))["algorithm"]["class_name"] == (
            "salamander_train.shared_backbone:SharedBackbonePPO")
        assert type(runner.alg).__name__ == "PPO"
    finally:
        env.close()


def test_an_unknown_advantage_normalization_is_refused_by_name(tmp_path):
    data = config.to_dict(load_preset("cpu"))
    data["ppo"]["advantage_normalization"] = "per_gait"
    path = tmp_path / "bad.yaml"
    path.write_text(yaml.safe_dump(data))
    with pytest.raises(config.ConfigError,
                       match=r"ppo\.advantage_normalization: must be one of batch, category"):
        load_preset(str(path))


def test_updates_before_category_advantages_from_standardise_over_the_batch():
    """Scheduled from update 3, a run resumed at update 2 standardises its update 2 over the whole
    batch as rsl-rl does, and its update 3 within each category."""
    runner, env = _runner("separate", "category")
    try:
        _rollout(runner, env)
        alg, st = runner.alg, runner.alg.storage
        alg.schedule_categories(first_update=3, next_update=2)
        alg.compute_returns(runner.last_obs)
        raw = (st.returns - st.values).squeeze(-1)
        batch = (raw - raw.mean()) / (raw.std() + 1e-8)
        torch.testing.assert_close(st.advantages.squeeze(-1), batch)
        alg.compute_returns(runner.last_obs)  # update 3: the same rollout, within categories
        groups = command_categories(st.observations["policy"][..., :3])
        torch.testing.assert_close(st.advantages.squeeze(-1), standardise_within(raw, groups))
        assert alg.next_update == 4
    finally:
        env.close()


@pytest.mark.parametrize(("ppo", "message"), [
    ({"advantage_normalization": "category", "category_advantages_from": -1},
     r"ppo\.category_advantages_from: must be >= 0, got -1"),
    ({"advantage_normalization": "batch", "category_advantages_from": 5},
     r"ppo\.category_advantages_from: applies to advantage_normalization 'category' only"),
])
def test_a_bad_category_advantages_from_is_refused_by_name(tmp_path, ppo, message):
    data = config.to_dict(load_preset("cpu"))
    data["ppo"] |= ppo
    path = tmp_path / "bad.yaml"
    path.write_text(yaml.safe_dump(data))
    with pytest.raises(config.ConfigError, match=message):
        load_preset(str(path))


TINY = ["--num-envs", "8", "--steps-per-env", "8", "--threads", "1", "--seed", "0"]


def _tiny_preset(tmp_path: Path, name: str, **ppo) -> str:
    data = config.to_dict(load_preset("cpu"))
    data["ppo"] |= ppo
    data["network"]["hidden_dims"] = [16, 8]
    data["runner"]["save_interval"] = 1
    path = tmp_path / f"{name}.yaml"
    path.write_text(yaml.safe_dump(data))
    return str(path)


def _actor(run: Path, update: int) -> dict[str, torch.Tensor]:
    return torch.load(run / f"model_{update}.pt", weights_only=True)["actor_state_dict"]


def _same(a: dict[str, torch.Tensor], b: dict[str, torch.Tensor]) -> bool:
    return all(torch.equal(a[k], b[k]) for k in a)


def test_a_run_switches_to_category_advantages_at_the_update_its_preset_names(tmp_path):
    """With `category_advantages_from: 2` updates 0-1 are the batch-standardised run's bit for bit
    and update 2 is not; a run stopped after update 1 and resumed switches at the same update as
    the uninterrupted one."""
    batch = _tiny_preset(tmp_path, "batch")
    scheduled = _tiny_preset(tmp_path, "scheduled", advantage_normalization="category",
                             category_advantages_from=2)
    runs = {name: tmp_path / name for name in ("batch", "whole", "resumed")}
    for name, preset, iterations in (("batch", batch, "3"), ("whole", scheduled, "3"),
                                     ("resumed", scheduled, "2")):
        done = cli("train", "--preset", preset, "--iterations", iterations, "--run-dir",
                   str(runs[name]), *TINY)
        assert done.returncode == 0, done.stderr[-2000:]
    done = cli("train", "--preset", scheduled, "--iterations", "3", "--run-dir",
               str(runs["resumed"]), "--resume", *TINY)
    assert done.returncode == 0, done.stderr[-2000:]
    assert _same(_actor(runs["batch"], 1), _actor(runs["whole"], 1))
    assert not _same(_actor(runs["batch"], 2), _actor(runs["whole"], 2))
    assert _same(_actor(runs["whole"], 2), _actor(runs["resumed"], 2))
