"""`eval`: deterministic rollouts of a policy per gait, the docs/INTERFACES.md metrics, JSON + table.

The paper evaluates tracking over 10 rollouts of 100 s (deviation angle, deviation distance) and
cumulative reward over 25 s x 3 repetitions; one batch of rollouts serves both, the reward being
summed over the first min(duration, 25) s of every rollout.
"""

import argparse
import dataclasses
import json
import math
import time

import numpy as np

from salamander.constants import BODY_PARTS, GAIT_PERIOD, LEGS
from salamander.gaits import GAITS
from salamander.robot import load_robot_config
from salamander_train import metrics
from salamander_train.checkpoint import load_any
from salamander_train.cli import check_output_file, cli_errors, positive, random_seed
from salamander_train.files import atomic_write_text
from salamander_train.rollout import Command, Rollouts, rollout, steps_for
from salamander_train.success import success_block

REWARD_WINDOW_S = 25.0
"""The paper's cumulative-reward protocol: 25 s per rollout."""


def reward_window_steps(rollouts: Rollouts) -> int:
    """Control steps in the paper's 25 s reward window, or the whole rollout if it is shorter."""
    return round(min(rollouts.duration, REWARD_WINDOW_S) / rollouts.dt)


def parse_gait_sequence(text: str) -> list[int]:
    """Comma-separated repertoire numbers, in order, repeats allowed (e.g. 1,4,2,3,5,6)."""
    try:
        numbers = [int(t) for t in text.split(",") if t.strip()]
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected gait numbers like 1,2,5, got {text!r}") from None
    if not numbers or any(not 1 <= n <= len(GAITS) for n in numbers):
        raise argparse.ArgumentTypeError(f"gaits must be in 1..{len(GAITS)}, got {text!r}")
    return numbers


def parse_gaits(text: str) -> list[int]:
    """`all` or a comma-separated list of repertoire numbers (each evaluated once)."""
    if text.strip().lower() == "all":
        return [g.number for g in GAITS]
    return list(dict.fromkeys(parse_gait_sequence(text)))


def parse_command(text: str) -> Command:
    """`HEADING,TURN`: heading psi* in rad or `none`, turn -1, 0 or 1."""
    try:
        heading_text, turn_text = (t.strip() for t in text.split(","))
        heading = None if heading_text.lower() == "none" else float(heading_text)
        return Command.custom(heading, int(turn_text))
    except ValueError as err:
        raise argparse.ArgumentTypeError(f"expected HEADING,TURN (e.g. 0.785,0 or none,-1): {err}"
                                         ) from None


def summarize(command: Command, rollouts: Rollouts, robots: slice, window_s: float) -> dict:
    """One gait's entry of the JSON: mean/std over its episodes; null where a metric does not apply."""
    pose, duration = rollouts.pose[robots], rollouts.duration
    disp = metrics.net_displacement(pose, heading_window=steps_for(GAIT_PERIOD, rollouts.dt))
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

    window = steps_for(GAIT_PERIOD, rollouts.dt)  # samples, as the controller's phase stack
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
             seed: int, progress: bool = False, robot_config: str | None = None) -> dict:
    """Roll out `checkpoint` and return the `eval --json` document.

    `robot_config` is a robot YAML like config/robot.yaml (the default): a policy trained with
    `train --robot-config FILE` is judged in the physics it was trained in.
    """
    policy = load_any(checkpoint)
    robot_cfg = load_robot_config(robot_config)
    rollouts = rollout(policy, commands, episodes, duration, seed, progress, robot_cfg=robot_cfg)
    window = min(rollouts.duration, REWARD_WINDOW_S)
    results = [(c, summarize(c, rollouts, robots, window)) for c, robots in rollouts.groups()]
    return {
        "checkpoint": str(checkpoint),
        "action_space": policy.action_space,
        "episodes": episodes,
        "duration_s": rollouts.duration,
        "seed": seed,
        "robot": dataclasses.asdict(robot_cfg),
        "cumulative_reward_window_s": window,
        "gaits": [entry for _, entry in results],
        "success": success_block(results),
    }


def _cell(metric: dict | None, digits: int) -> str:
    if metric is None:
        return "-"
    return f"{metric['mean']:.{digits}f} ± {metric['std']:.{digits}f}"


def _extreme(per_leg: dict | None, pick) -> str:
    """The smallest or largest per-leg mean, with its leg (e.g. `0.91 RH`)."""
    if per_leg is None:
        return "-"
    leg = pick(per_leg, key=lambda k: per_leg[k]["mean"])
    return f"{per_leg[leg]['mean']:.2f} {leg}"


def markdown(doc: dict) -> str:
    """The JSON's per-gait metrics and verdicts as a Markdown table."""
    verdict = {g["gait"]: ("pass" if g["passed"] else "FAIL") for g in doc["success"]["gaits"]}
    window = doc["cumulative_reward_window_s"]
    head = ["gait", "name", "category", "dev. angle [deg]", "at start instant [deg]", "body dir. error [deg]",
            "dev. dist. [m]", f"cum. reward ({window:g} s)", "speed [m/s]", "yaw rate [rad/s]",
            "progress [m]", "min leg cov.", "max rev. [1/s]", "bar"]
    rows = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for g in doc["gaits"]:
        cells = [str(g["gait"]), g["name"], g["category"], _cell(g["deviation_angle_deg"], 2),
                 _cell(g["deviation_angle_instant_deg"], 2), _cell(g["body_direction_error_deg"], 2),
                 _cell(g["deviation_distance_m"], 3), _cell(g["cumulative_reward"], 2),
                 _cell(g["speed_mps"], 4), _cell(g["yaw_rate_rps"], 4), _cell(g["progress_m"], 3),
                 _extreme(g["leg_coverage"], min), _extreme(g["leg_reversals_per_s"], max),
                 verdict.get(g["gait"], "-")]
        rows.append("| " + " | ".join(cells) + " |")
    return "\n".join(rows)


def success_lines(block: dict) -> str:
    """Human summary of the success block."""
    failed = ", ".join(map(str, block["failed_gaits"])) or "none"
    verdict = "MET" if block["meets_bar"] else "NOT MET"
    scope = "" if block["repertoire_complete"] else " (only part of the repertoire was evaluated)"
    quality = block["gait_quality"]
    q_failed = ", ".join(map(str, quality["failed_gaits"])) or "none"
    return (f"success bar: {verdict}{scope}; failed gaits: {failed}\n"
            + "\n".join(f"  {k}: {v}" for k, v in block["criteria"].items())
            + f"\ngait quality: {'MET' if quality['passed'] else 'NOT MET'}; failed gaits: {q_failed}\n"
            + "\n".join(f"  {k}: {v}" for k, v in quality["criteria"].items()))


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


def run(args: argparse.Namespace) -> None:
    commands = [args.command] if args.command is not None else [Command.from_gait(n) for n in args.gaits]
    t0 = time.perf_counter()
    with cli_errors():
        check_output_file(args.json, "--json")
        doc = evaluate(args.checkpoint, commands, args.episodes, args.duration, args.seed, progress=True,
                       robot_config=args.robot_config)
    wall = time.perf_counter() - t0
    doc["wall_clock_s"] = round(wall, 1)
    doc = rounded(doc)
    print(markdown(doc))
    print()
    print(success_lines(doc["success"]))
    print(f"eval: {len(commands)} command(s) x {args.episodes} episode(s) x {doc['duration_s']:g} s "
          f"in {wall:.1f} s wall-clock")
    if args.json is not None:
        atomic_write_text(args.json, json.dumps(doc, indent=2) + "\n")
        print(f"wrote {args.json}")


def add_parser(sub) -> None:
    e = sub.add_parser("eval", help="evaluate a policy on the gait repertoire (JSON + table)")
    e.add_argument("--checkpoint", required=True,
                   help="training checkpoint model_*.pt, or an exported policy dir / its policy.json")
    e.add_argument("--gaits", type=parse_gaits, default=parse_gaits("all"), help="all, or e.g. 1,2,5")
    e.add_argument("--episodes", type=positive(int), default=10, help="rollouts per gait")
    e.add_argument("--duration", type=positive(float), default=100.0, help="seconds per rollout")
    e.add_argument("--command", type=parse_command, default=None, metavar="HEADING,TURN",
                   help="one custom command instead of the repertoire (gait 0): heading in rad or "
                        "'none', turn -1/0/1")
    e.add_argument("--seed", type=random_seed, default=0, help="seeds the initial phases")
    e.add_argument("--json", default=None, metavar="OUT", help="write the metrics to this file")
    e.add_argument("--robot-config", default=None, metavar="FILE",
                   help="the physics to evaluate in: a robot YAML like config/robot.yaml (the default)")
    e.set_defaults(func=run)
