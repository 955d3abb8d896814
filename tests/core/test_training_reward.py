"""The reward the env trains on: the paper's weights, w_6 = 0 for the coverage ablation and the
joint-space baseline, its split into weighted terms, and one clear error for a malformed weight
list.
"""

import dataclasses

import numpy as np
import pytest
import torch

from salamander.env import EnvConfig, SalamanderEnv
from salamander.reward import TERMS, RewardConfig

PAPER = [0.1, 0.1, 0.1, 0.1, 0.1, 0.01]


@pytest.mark.parametrize("cfg, weights", [
    (EnvConfig(num_envs=2, threads=1), PAPER),
    (EnvConfig(num_envs=2, threads=1, coverage_reward=False), [0.1, 0.1, 0.1, 0.1, 0.1, 0.0]),
    (EnvConfig(num_envs=2, threads=1, action_space="joint"), [0.1, 0.1, 0.1, 0.1, 0.1, 0.0]),
], ids=["ours", "wo_cov", "e2e"])
def test_env_trains_on_the_paper_weights_less_the_ablated_term(cfg, weights):
    env = SalamanderEnv(cfg)
    try:
        assert env.reward.weights == weights
        assert cfg.reward.weights == PAPER  # the configuration itself is left as it was
    finally:
        env.close()


def test_malformed_weights_are_refused_before_the_simulation_starts():
    cfg = dataclasses.replace(EnvConfig(num_envs=1, threads=1), reward=RewardConfig(weights=[0.1] * 5))
    with pytest.raises(ValueError, match="6 entries"):
        SalamanderEnv(cfg)


@pytest.mark.parametrize("cfg, extra", [
    (EnvConfig(num_envs=3, threads=1), ()),
    (EnvConfig(num_envs=3, threads=1, coverage_reward=False), ()),
    (EnvConfig(num_envs=3, threads=1, action_space="joint", smoothness_weight=0.5), ("smoothness",)),
], ids=["ours", "wo_cov", "e2e"])
def test_the_weighted_terms_of_a_step_sum_to_its_reward(cfg, extra):
    env = SalamanderEnv(cfg, seed=3)
    try:
        actions = torch.as_tensor(np.random.default_rng(0).uniform(-1, 1, (3, env.num_actions)),
                                  dtype=torch.float32)
        for _ in range(3):
            _, reward, _, _ = env.step(actions)
            actions = -actions  # the joint baseline's smoothness term needs a changing action
        terms = env.weighted_terms
        assert tuple(terms) == (*TERMS, *extra)
        np.testing.assert_allclose(sum(terms.values()), reward.numpy(), rtol=1e-6, atol=1e-7)
        if not cfg.coverage_reward or cfg.action_space == "joint":
            assert not terms["coverage"].any()  # w_6 = 0: the ablated term adds nothing
        else:
            assert terms["coverage"].min() > 0  # legs that moved cover part of their circle
        if extra:
            assert terms["smoothness"].max() < 0  # a penalty, and the reversed action is paid for
    finally:
        env.close()
