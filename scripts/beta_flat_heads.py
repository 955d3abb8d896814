#!/usr/bin/env python3
"""Where a Beta policy's heads sit on the flat part of softplus: how often, and what it does.

rsl-rl's Beta distribution makes alpha = softplus(a) + 1 and beta = softplus(b) + 1 from the
actor's raw outputs a, b. Where a raw output is far below zero its parameter is ~1 and its
gradient, sigmoid(a), is ~0: the network can no longer move that parameter. One flat head is how
the policy asks for the bound (beta ~1: the leg runs at +omega_max); two flat heads make the
leg's Beta uniform on [-1, 1], whose mean, the deterministic action, is a phase velocity of 0.

Each checkpoint (or exported policy dir) is rolled out as `eval` does (deterministic, every gait of
the repertoire, --episodes x --duration s, --seed), and printed: the share of leg outputs with
one flat head, of leg states with both flat (alpha and beta both within `FLAT` of 1), and the
rollouts whose legs stop (mean |omega| over the last T* under `STOPPED` of omega_max).

    python scripts/beta_flat_heads.py runs/cpu_ours_seed0/model_1000.pt [...] [--episodes 2]
        [--duration 60] [--seed 0]
"""

import argparse
import sys

import numpy as np
import torch

from salamander.constants import GAIT_PERIOD, NUM_LEGS, OMEGA_MAX
from salamander.gaits import GAITS
from salamander.policy_io import BETA
from salamander_train.checkpoint import load_any
from salamander_train.rollout import Command, rollout, steps_for

FLAT = 0.01
"""alpha - 1 (or beta - 1) below this: softplus' slope there is under 0.01."""
STOPPED = 0.05
"""Mean |omega| / omega_max of the legs over the last T* below this: the rollout stands still."""


def flat_heads(raw: np.ndarray) -> tuple[float, float]:
    """(share of leg heads with exactly one flat parameter, share of legs with both flat) for raw
    Beta outputs (..., 2, action_dim), alpha first; the legs are the first NUM_LEGS actions.
    """
    flat = np.logaddexp(0.0, raw[..., :NUM_LEGS]) < FLAT  # softplus(x) < FLAT
    one = flat[..., 0, :] ^ flat[..., 1, :]
    both = flat[..., 0, :] & flat[..., 1, :]
    return float(one.mean()), float(both.mean())


def stopped_rollouts(omega: np.ndarray, window: int) -> int:
    """Rollouts (N, T, parts) whose legs' mean |omega| over the last `window` steps is under STOPPED."""
    return int((np.abs(omega[:, -window:, :NUM_LEGS]).mean(axis=(1, 2)) < STOPPED * OMEGA_MAX).sum())


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("checkpoints", nargs="+")
    ap.add_argument("--episodes", type=int, default=2)
    ap.add_argument("--duration", type=float, default=60.0)
    ap.add_argument("--seed", type=int, default=0)
    args = ap.parse_args(argv)
    commands = [Command.from_gait(g.number) for g in GAITS]
    for path in args.checkpoints:
        policy = load_any(path)
        if policy.metadata.get("distribution") != BETA:
            print(f"{path}: not read with rsl-rl's Beta, whose heads these are", file=sys.stderr)
            return 2
        r = rollout(policy, commands, args.episodes, args.duration, args.seed)
        with torch.no_grad():
            mlp = policy.net[0]  # Sequential(MLP, mean): the raw alpha/beta outputs
            raw = mlp(torch.as_tensor(r.obs.reshape(-1, r.obs.shape[-1]))).numpy()
        one, both = flat_heads(raw)
        stopped = stopped_rollouts(r.omega, steps_for(GAIT_PERIOD, r.dt))
        print(f"{path}: one head flat {one:.3f} of leg outputs, both flat (uniform) {both:.3f}; "
              f"{stopped} of {len(r.commands)} rollouts stand still")
    return 0


if __name__ == "__main__":
    sys.exit(main())
