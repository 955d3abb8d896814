#!/usr/bin/env python3
"""What the model can do without a policy: constant phase velocities on a gait command.

Every sign pattern of the five phase velocities (2^5, magnitude MAG of the maximum) runs from
PER random initial phase relations (the training env's own reset) for 25 s, scored with the
training env's reward and its body-frame velocity. It tells whether a gait that sweeps every
phase circle at a constant rate can earn the gait's reward in this model, so that a learned
policy that oscillates its legs instead can be read as the physics' answer or the learner's.

With --hold-spine the spine does not move: its phase velocity is 0 and its phase is set to 0 or
pi (the largest bend to either side, in turn over the draws), and only the four legs' 2^4 sign
patterns run. That is the paper's lateral gait: the spine bent to one side, the legs driving.

    python scripts/open_loop_gaits.py --gait 3 --per 12 [--mag 0.8] [--threads 2] [--hold-spine]
"""

from __future__ import annotations

import argparse
import itertools
import time

import numpy as np
import torch

from salamander.constants import CTRL_DT
from salamander.env import EnvConfig, SalamanderEnv
from salamander.pose import body_pose_from_girdles

DURATION = 25.0  # [s] the paper's cumulative-reward window


def sign_patterns(hold_spine: bool) -> np.ndarray:
    """Every sign pattern of the phase velocities (LF, LH, RF, RH, S): 2^5 rows, or 2^4 with the
    spine's velocity 0.
    """
    if hold_spine:
        return np.array([signs + (0.0,) for signs in itertools.product([-1.0, 1.0], repeat=4)])
    return np.array(list(itertools.product([-1.0, 1.0], repeat=5)))


def held_spine_phases(phase: np.ndarray) -> np.ndarray:
    """`phase` (N, 5) with the spine's phase at its largest bend, 0 and pi in turn over the rows."""
    held = phase.copy()
    held[:, 4] = np.where(np.arange(len(phase)) % 2 == 0, 0.0, np.pi)
    return held


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--gait", type=int, required=True)
    p.add_argument("--per", type=int, default=12, help="initial phase draws per sign pattern")
    p.add_argument("--mag", type=float, default=0.8, help="|action| (fraction of the maximum phase velocity)")
    p.add_argument("--threads", type=int, default=2)
    p.add_argument("--seed", type=int, default=11)
    p.add_argument("--top", type=int, default=8)
    p.add_argument("--hold-spine", action="store_true", help="spine still, at its largest bend")
    args = p.parse_args()
    patterns = sign_patterns(args.hold_spine)
    n = len(patterns) * args.per
    steps = round(DURATION / CTRL_DT)
    env = SalamanderEnv(EnvConfig(num_envs=n, threads=args.threads, episode_steps=steps + 10),
                        seed=args.seed, gaits=[args.gait])  # fmt: skip
    if args.hold_spine:
        env.controller.set_phase(held_spine_phases(env.controller.phase))
    phase0 = env.controller.phase.copy()
    action = torch.as_tensor(np.repeat(patterns, args.per, axis=0) * args.mag, dtype=torch.float32)
    pose0 = body_pose_from_girdles(env.sim.front, env.sim.hind)
    total = np.zeros(n)
    started = time.monotonic()
    for _ in range(steps):
        total += env.step(action)[1].numpy()
    pose1 = body_pose_from_girdles(env.sim.front, env.sim.hind)
    env.close()
    d = pose1[:, :2] - pose0[:, :2]
    c, s = np.cos(pose0[:, 2]), np.sin(pose0[:, 2])
    v_body = np.stack([c * d[:, 0] + s * d[:, 1], -s * d[:, 0] + c * d[:, 1]], axis=1) / DURATION
    yaw_rate = (pose1[:, 2] - pose0[:, 2]) / DURATION
    print(f"gait {args.gait}: {n} rollouts of {DURATION:g} s at |a| = {args.mag} in "
          f"{time.monotonic() - started:.0f} s; reward mean {total.mean():.2f}, best {total.max():.2f}")
    print("best rollouts (phase relative to LF in degrees, order LF LH RF RH S):")
    for i in np.argsort(-total)[: args.top]:
        rel = np.degrees(np.mod(phase0[i] - phase0[i, 0], 2 * np.pi)).round().astype(int)
        print(f"  reward {total[i]:6.2f}  v_body ({v_body[i, 0]:+.3f}, {v_body[i, 1]:+.3f}) m/s  yaw rate "
              f"{yaw_rate[i]:+.3f} rad/s  signs {patterns[i // args.per].astype(int).tolist()}  "
              f"phases {rel.tolist()}")


if __name__ == "__main__":
    main()
