#!/usr/bin/env python3
"""How much of a PPO update each gait category drives: the advantages of a training rollout, by
the category of the command each sample was collected under.

rsl-rl normalises the advantages over the whole batch (mean 0, std 1) before the surrogate loss,
so a sample's weight in the policy gradient is its normalised advantage. A category whose raw
advantages are small beside the others' pulls on the shared network with little weight, however
many samples it has. This rolls out a checkpoint of a run as training does (the stochastic
policy, the paper's episode sampler, --rollouts rollouts of the preset's num_steps_per_env
steps from random episode clocks, the learner untouched), computes the advantages with the run's
critic and GAE, and prints per category: its share of the samples, the mean reward per step,
the std of the raw advantages, and its share of the batch's total |normalised advantage|.

    python scripts/advantage_by_gait.py runs/NAME/model_500.pt [...] [--preset cpu]
        [--num-envs 32] [--rollouts 8] [--seed 0]
"""

import argparse
import contextlib
import dataclasses
import io
import sys
from pathlib import Path

import numpy as np
import torch
from rsl_rl.runners import OnPolicyRunner

from salamander.env import SalamanderEnv
from salamander.gaits import CATEGORIES, GAITS
from salamander.policy_io import load_checkpoint
from salamander_train.presets import load_preset
from salamander_train.train import restore_runner, runner_config


def category_shares(gait: np.ndarray, raw: np.ndarray, reward: np.ndarray) -> dict[str, dict]:
    """Per category of the gait numbers `gait` (same shape as the raw advantages `raw` and the
    rewards): sample share, mean reward, raw advantage std, share of sum |normalised advantage|.
    """
    norm = np.abs((raw - raw.mean()) / (raw.std() + 1e-8))
    category = np.array([GAITS[g - 1].category for g in gait.ravel()]).reshape(gait.shape)
    out = {}
    for name in CATEGORIES:
        m = category == name
        if m.any():
            out[name] = {"samples": float(m.mean()), "reward": float(reward[m].mean()),
                         "adv_std": float(raw[m].std()), "weight": float(norm[m].sum() / norm.sum())}
    return out


def collect(checkpoint: Path, preset: str, num_envs: int, rollouts: int, seed: int
            ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(gait, raw advantage, reward), each (rollouts x steps, envs), from `checkpoint`."""
    cfg = load_preset(preset)
    env = SalamanderEnv(dataclasses.replace(cfg.env, num_envs=num_envs, threads=1), seed=seed)
    torch.manual_seed(seed)
    with contextlib.redirect_stdout(io.StringIO()):  # rsl-rl prints the networks
        runner = OnPolicyRunner(env, runner_config(cfg), log_dir=None, device="cpu")
    restore_runner(runner, load_checkpoint(checkpoint), checkpoint)
    alg, steps = runner.alg, cfg.runner.num_steps_per_env
    env.episode_length_buf = torch.randint_like(env.episode_length_buf, high=int(env.max_episode_length))
    gaits, advantages, rewards = [], [], []
    obs = env.get_observations()
    with torch.inference_mode():
        for _ in range(rollouts):
            for _ in range(steps):
                gaits.append(env.gait.copy())
                actions = alg.act(obs)
                obs, rew, dones, extras = env.step(actions)
                rewards.append(rew.numpy().copy())
                alg.process_env_step(obs, rew, dones, extras)
            alg.compute_returns(obs)
            st = alg.storage
            advantages.append((st.returns - st.values).squeeze(-1).numpy().copy())
            st.clear()
    env.close()
    return np.array(gaits), np.concatenate(advantages), np.array(rewards)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("checkpoints", nargs="+", type=Path)
    ap.add_argument("--preset", default="cpu")
    ap.add_argument("--num-envs", type=int, default=32)
    ap.add_argument("--rollouts", type=int, default=8)
    ap.add_argument("--seed", type=int, default=0)
    args = ap.parse_args(argv)
    torch.set_num_threads(1)
    for path in args.checkpoints:
        gait, raw, reward = collect(path, args.preset, args.num_envs, args.rollouts, args.seed)
        print(f"{path}: {raw.size} samples")
        print(f"  {'category':<11} {'samples':>7} {'reward/step':>11} {'raw adv std':>11} {'weight':>7}")
        for name, row in category_shares(gait, raw, reward).items():
            print(f"  {name:<11} {row['samples']:7.3f} {row['reward']:11.4f} {row['adv_std']:11.4f} "
                  f"{row['weight']:7.3f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
