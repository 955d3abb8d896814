#!/usr/bin/env python3
"""What a policy's gait earns, and where it walks, with a constant bias on one part's action.

The reward reads the pose change over the 5 s pose stack, while the success bar reads a 100 s
path in the world frame. This script asks how the two rank gaits that a policy nearly walks. It
keeps the policy and adds a constant bias to the normalised phase-velocity action of one body
part (clipped to [-1, 1]), one rollout batch per bias, each with the same starts (the eval
seed), and prints for each bias:
- the reward in the first 25 s (the paper's window) and in the last 25 s;
- the deviation angle of the whole path, the body-frame error and the yaw rate;
- the speed and the mean leg coverage.

    python scripts/bias_parts.py --checkpoint runs/RUN/model_K.pt --gait 11 \
        --bias RF:-0.1,RF:0.1,LF:-0.1 [--episodes 10] [--duration 100] [--seed 0]
"""

import argparse
import sys
from collections.abc import Callable

import numpy as np

from salamander.constants import BODY_PARTS, STACK_LENGTH
from salamander_train import metrics
from salamander_train.checkpoint import load_any
from salamander_train.evaluate import REWARD_WINDOW_S, reward_window_steps, summarize
from salamander_train.rollout import Command, rollout


def parse_biases(text: str) -> list[tuple[int, float]]:
    """(part index, bias) pairs from `PART:BIAS,...` (`RF:-0.1,S:0.05`); an argparse type."""
    pairs = []
    for item in (part.strip() for part in text.split(",") if part.strip()):
        name, _, value = item.partition(":")
        try:
            bias = float(value)
        except ValueError:
            bias = float("nan")
        if name not in BODY_PARTS or not np.isfinite(bias) or not -2.0 <= bias <= 2.0:
            raise argparse.ArgumentTypeError(
                f"{item!r}: give PART:BIAS with PART one of {', '.join(BODY_PARTS)} and BIAS in [-2, 2]")
        pairs.append((BODY_PARTS.index(name), bias))
    if not pairs:
        raise argparse.ArgumentTypeError(f"{text!r}: no PART:BIAS pairs")
    return pairs


def with_bias(policy: Callable[[np.ndarray], np.ndarray], part: int, bias: float
              ) -> Callable[[np.ndarray], np.ndarray]:
    """`policy` with `bias` added to the action of `part`, clipped to the action bound [-1, 1]."""

    def act(obs: np.ndarray) -> np.ndarray:
        action = np.array(policy(obs), dtype=np.float32)
        action[:, part] = np.clip(action[:, part] + bias, -1.0, 1.0)
        return action

    act.action_space = policy.action_space  # type: ignore[attr-defined]
    return act


def row(label: str, command: Command, policy: Callable, episodes: int, duration: float, seed: int) -> str:
    """One table row: the means over `episodes` rollouts of `policy` on `command`."""
    r = rollout(policy, [command], episodes, duration, seed)
    s = summarize(command, r, slice(0, episodes), REWARD_WINDOW_S)
    window = reward_window_steps(r)
    last = r.reward[:, -window:].sum(axis=1).mean()
    coverage = metrics.leg_coverage(r.phase, window=STACK_LENGTH).mean()
    mean = {key: s[key]["mean"] for key in ("cumulative_reward", "deviation_angle_deg",
                                             "body_direction_error_deg", "yaw_rate_rps", "speed_mps")}
    return (f"| {label} | {mean['cumulative_reward']:.2f} | {last:.2f} | {mean['deviation_angle_deg']:.1f} "
            f"| {mean['body_direction_error_deg']:+.1f} | {mean['yaw_rate_rps']:+.4f} "
            f"| {mean['speed_mps']:.3f} | {coverage:.2f} |")


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--checkpoint", required=True, help="a checkpoint or an exported policy dir")
    ap.add_argument("--gait", type=int, required=True, help="a translational gait (1-4, 11-22)")
    ap.add_argument("--bias", type=parse_biases, required=True,
                    help="PART:BIAS pairs, the bias in units of the action bound (omega_max)")
    ap.add_argument("--episodes", type=int, default=10)
    ap.add_argument("--duration", type=float, default=100.0)
    ap.add_argument("--seed", type=int, default=0)
    args = ap.parse_args(argv)
    command = Command.from_gait(args.gait)
    if command.heading is None or command.turn != 0:
        ap.error(f"gait {args.gait} is not translational")
    if args.episodes < 1 or args.duration <= 0:
        ap.error("--episodes must be >= 1 and --duration > 0")
    policy = load_any(args.checkpoint)
    if policy.action_space != "phase":
        ap.error(f"{args.checkpoint}: needs a phase-velocity policy, this one acts in "
                 f"{policy.action_space}")
    print(f"{args.checkpoint}, gait {args.gait} {command.name}, {args.episodes} x {args.duration:.0f} s, "
          f"eval seed {args.seed}")
    print("| bias | reward, first 25 s | reward, last 25 s | deviation [deg] | body-frame error [deg] "
          "| yaw rate [rad/s] | speed [m/s] | mean leg coverage |")
    print("| --- | --- | --- | --- | --- | --- | --- | --- |")
    print(row("none", command, policy, args.episodes, args.duration, args.seed), flush=True)
    for part, bias in args.bias:
        print(row(f"{BODY_PARTS[part]} {bias:+.2f}", command, with_bias(policy, part, bias),
                  args.episodes, args.duration, args.seed), flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
