"""scripts/advantage_by_gait.py: each category's share of a batch's samples and of its policy
gradient weight (|advantage| after rsl-rl's batch-wide standardisation)."""

import numpy as np
import pytest
from rsl_rl.runners import OnPolicyRunner

from salamander.env import SalamanderEnv
from salamander_train.presets import load_preset
from salamander_train.train import runner_config


@pytest.fixture(scope="module")
def script(import_script):
    return import_script("advantage_by_gait")


def test_shares_by_hand(script):
    gait = np.array([[1, 2], [3, 4]])  # forward, backward (linear); left, right lateral
    raw = np.array([[1.0, -1.0], [0.1, -0.1]])
    reward = np.array([[0.2, 0.4], [0.0, 0.02]])
    got = script.category_shares(gait, raw, reward)
    assert list(got) == ["linear", "lateral"]
    # batch std sqrt(0.505); |normalised| sums 2 / s and 0.2 / s: weights 2 / 2.2 and 0.2 / 2.2
    assert got["linear"] == pytest.approx({"samples": 0.5, "reward": 0.3, "adv_std": 1.0,
                                           "weight": 2 / 2.2})
    assert got["lateral"] == pytest.approx({"samples": 0.5, "reward": 0.01, "adv_std": 0.1,
                                            "weight": 0.2 / 2.2})


def test_a_short_rollout_of_a_new_run_covers_the_batch(script, tmp_path):
    cfg = load_preset("cpu")
    env = SalamanderEnv(cfg.env)
    runner = OnPolicyRunner(env, runner_config(cfg), log_dir=None, device="cpu")
    runner.save(str(tmp_path / "model_0.pt"))
    env.close()
    gait, raw, reward = script.collect(tmp_path / "model_0.pt", "cpu", num_envs=8, rollouts=2, seed=0)
    steps = cfg.runner.num_steps_per_env
    assert gait.shape == raw.shape == reward.shape == (2 * steps, 8)
    assert np.isfinite(raw).all() and set(np.unique(gait)) <= set(range(1, 23))
    shares = script.category_shares(gait, raw, reward)
    assert sum(r["samples"] for r in shares.values()) == pytest.approx(1.0)
    assert sum(r["weight"] for r in shares.values()) == pytest.approx(1.0)
