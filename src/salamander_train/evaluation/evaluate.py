"""The `eval --json` document: deterministic rollouts of a policy per gait, summarised.

The paper evaluates tracking over 10 rollouts of 100 s (deviation angle, deviation distance) and
cumulative reward over 3 x 25 s; one batch of rollouts serves both, the reward being summed over
the reward window of every rollout (evaluation.protocol). The metrics are docs/INTERFACES.md's.
"""

import dataclasses
import math

import numpy as np

from salamander.constants import BODY_PARTS, LEGS
from salamander.randomization import RandomizationConfig
from salamander.robot import load_robot_config
from salamander_train.evaluation import metrics
from salamander_train.evaluation.protocol import PROTOCOL
from salamander_train.evaluation.rollout import Command, Rollouts, rollout
from salamander_train.evaluation.success import success_block
from salamander_train.runner.checkpoint import load_any


def summarize(command: Command, rollouts: Rollouts, robots: slice, window_s: float) -> dict:
    """One gait's entry of the JSON: mean/std over its episodes; null where a metric does not apply."""
    pose, duration = rollouts.pose[robots], rollouts.duration
    disp = metrics.net_displacement(pose, heading_window=PROTOCOL.gait_period_steps(rollouts.dt))
    instant = metrics.net_displacement(pose)
    heading = command.heading
    translational = command.translates and command.turn == 0
    return {
        "gait": command.gait, "name": command.name, "category": command.category,
        "heading_rad": heading, "turn": command.turn,
        "deviation_angle_deg": (metrics.mean_std(metrics.deviation_angle_deg(disp, heading))
                                if translational else None),
        "deviation_angle_instant_deg": (metrics.mean_std(metrics.deviation_angle_deg(instant, heading))
                                        if translational else None),
        "body_direction_error_deg": (metrics.mean_std(metrics.body_direction_error_deg(pose, heading))
                                     if translational else None),
        "deviation_distance_m": (None if command.translates
                                 else metrics.mean_std(metrics.deviation_distance_m(pose))),
        "cumulative_reward": metrics.mean_std(
            metrics.cumulative_reward(rollouts.reward[robots], rollouts.dt, window_s)),
        "cumulative_reward_terms": ({
            name: metrics.mean_std(metrics.cumulative_reward(values[robots], rollouts.dt, window_s))
            for name, values in rollouts.reward_terms.items()} if rollouts.reward_terms else None),
        "speed_mps": metrics.mean_std(metrics.speed_mps(pose, duration)),
        "yaw_rate_rps": metrics.mean_std(metrics.yaw_rate_rps(pose, duration)),
        "progress_m": metrics.mean_std(metrics.progress_m(pose, heading)) if command.translates else None,
        **gait_quality(command, rollouts, robots),
    }


TROT_GAITS = (1, 2)
"""Forward and backward: the gaits whose leg phase differences eval reports (a trot in the paper)."""


def gait_quality(command: Command, rollouts: Rollouts, robots: slice) -> dict:
    """How the legs move: coverage over the last T*, net cycles and reversals per second over the
    rollout's second half, and for forward/backward the LF-RH and LF-RF phase differences.
    Null for a joint-space policy, which has no phases.
    """
    keys = ("leg_coverage", "leg_cycles_per_s", "leg_reversals_per_s", "phase_difference_rad")
    if rollouts.phase is None:
        return dict.fromkeys(keys)
    phase, omega = rollouts.phase[robots], rollouts.omega[robots]

    def per_part(values: np.ndarray, names: tuple[str, ...]) -> dict:
        return {name: metrics.mean_std(values[:, i]) for i, name in enumerate(names)}

    window = PROTOCOL.gait_period_steps(rollouts.dt)  # samples, as the controller's phase stack
    lf, lh, rf, rh = (BODY_PARTS.index(p) for p in LEGS)
    return {
        "leg_coverage": per_part(metrics.leg_coverage(phase, window), LEGS),
        "leg_cycles_per_s": per_part(metrics.cycles_per_s(omega), BODY_PARTS),
        "leg_reversals_per_s": per_part(metrics.reversals_per_s(omega, rollouts.dt), LEGS),
        "phase_difference_rad": ({
            "LF-RH": metrics.circular_mean_std(metrics.phase_difference_rad(phase, lf, rh)),
            "LF-RF": metrics.circular_mean_std(metrics.phase_difference_rad(phase, lf, rf)),
        } if command.gait in TROT_GAITS else None),
    }


def evaluate(checkpoint: str, commands: list[Command], episodes: int, duration: float,
             seed: int, progress: bool = False, robot_config: str | None = None,
             randomization: RandomizationConfig | None = None) -> dict:
    """Roll out `checkpoint` and return the `eval --json` document.

    `robot_config` is a robot YAML like config/robot.yaml (the default): a policy trained with
    `train --robot-config FILE` is judged in the physics it was trained in. `randomization`:
    every rollout in physics drawn within these ranges around it (from the env's generator,
    seeded by `seed`).
    """
    policy = load_any(checkpoint)
    robot_cfg = load_robot_config(robot_config)
    rollouts = rollout(policy, commands, episodes, duration, seed, progress, robot_cfg=robot_cfg,
                       randomization=randomization)
    window = PROTOCOL.reward_window_s(rollouts.duration)
    results = [(c, summarize(c, rollouts, robots, window)) for c, robots in rollouts.groups()]
    return {
        "checkpoint": str(checkpoint),
        "action_space": policy.action_space,
        "episodes": episodes,
        "duration_s": rollouts.duration,
        "seed": seed,
        "robot": dataclasses.asdict(robot_cfg),
        "randomization": None if randomization is None else dataclasses.asdict(randomization),
        "cumulative_reward_window_s": window,
        "gaits": [entry for _, entry in results],
        "success": success_block(results),
    }


def rounded(x):
    """Floats to 6 decimals for a readable JSON; exact enough for metres, degrees and rewards."""
    if isinstance(x, float):
        return round(x, 6) if math.isfinite(x) else None
    if isinstance(x, dict):
        return {k: rounded(v) for k, v in x.items()}
    if isinstance(x, list):
        return [rounded(v) for v in x]
    if isinstance(x, np.bool_ | np.integer | np.floating):
        return rounded(x.item())
    return x
