"""The reward the env trains on: the paper's weights, w_6 = 0 for the coverage ablation and the
joint-space baseline, and one clear error for a malformed weight list.
"""

import dataclasses

import pytest

from salamander.env import EnvConfig, SalamanderEnv
from salamander.reward import RewardConfig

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
