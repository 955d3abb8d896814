"""`eval`: deterministic rollouts of a policy per gait; the metrics as JSON and as a table.

The argument types of gait lists, custom commands and rollout sizes live here and serve `plot`,
`render` and `experiment record` too.
"""

import argparse
import json
import math
import time
from pathlib import Path

import numpy as np

from salamander.config import ConfigError
from salamander.files import atomic_write_text
from salamander.gaits import GAITS
from salamander.randomization import RandomizationConfig
from salamander.robot import robot_config_path
from salamander_train.cli import UsageError, check_output_file, cli_errors, fail, positive, random_seed
from salamander_train.evaluation.evaluate import evaluate, rounded
from salamander_train.evaluation.protocol import MAX_DURATION_S, MAX_EPISODES, PROTOCOL
from salamander_train.evaluation.rollout import Command, memory_problem, rollout_bytes, steps_for
from salamander_train.evaluation.table import markdown, success_lines
from salamander_train.presets import load_preset
from salamander_train.runner.checkpoint import policy_inputs

episodes_type = positive(int, MAX_EPISODES)
"""Argparse type of a rollout count per command: 1..MAX_EPISODES."""

duration_type = positive(float, MAX_DURATION_S, " s")
"""Argparse type of a rollout's seconds: (0, MAX_DURATION_S]."""


def parse_gait_sequence(text: str) -> list[int]:
    """Argparse type: comma-separated repertoire numbers, in order, repeats allowed (1,4,2,3,5,6)."""
    try:
        numbers = [int(t) for t in text.split(",") if t.strip()]
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected gait numbers like 1,2,5, got {text!r}") from None
    if not numbers or any(not 1 <= n <= len(GAITS) for n in numbers):
        raise argparse.ArgumentTypeError(f"gaits must be in 1..{len(GAITS)}, got {text!r}")
    return numbers


def parse_gaits(text: str) -> list[int]:
    """Argparse type: `all` or a comma-separated list of repertoire numbers (each once)."""
    if text.strip().lower() == "all":
        return [g.number for g in GAITS]
    return list(dict.fromkeys(parse_gait_sequence(text)))


def parse_command(text: str) -> Command:
    """Argparse type: `HEADING,TURN`, heading psi* in rad or `none`, turn -1, 0 or 1."""
    try:
        heading_text, turn_text = (t.strip() for t in text.split(","))
        heading = None if heading_text.lower() == "none" else float(heading_text)
        return Command.custom(heading, int(turn_text))
    except ValueError as err:
        raise argparse.ArgumentTypeError(f"expected HEADING,TURN (e.g. 0.785,0 or none,-1): {err}"
                                         ) from None


MAX_HEADINGS = 360
"""Ceiling on `eval --headings K`: one heading per degree."""

REPERTOIRE_GRID = math.pi / 8
"""Every heading of the 22 commands is a multiple of pi/8."""

DEFAULT_RANDOMIZE_PRESET = "robust"
"""The preset whose `env.randomization` ranges `eval --randomize` uses when it names none."""


def heading_offset(count: int) -> float:
    """Where `count` evenly spaced headings start, so that none is a repertoire heading: half the
    spacing (pi/count) when the spacing divides the pi/8 grid (count a multiple of 16), else half
    the grid's step (pi/16). Why none coincides: pi (2j + 1) / count = m pi/8 needs
    8 (2j + 1) = m count, whose left side has three factors 2 and the right at least four; and
    pi/16 + 2 pi j / count = m pi/8 needs count (2m - 1) = 32 j, whose left side has at most three.
    """
    return math.pi / count if count % 16 == 0 else REPERTOIRE_GRID / 2


def heading_set(count: int, seed: int | None = None) -> list[float]:
    """`count` headings in [0, 2 pi) off the 22's, sorted: evenly spaced from `heading_offset`
    (modulo 2 pi), or, with `seed`, drawn uniformly (a draw on the pi/8 grid, of probability
    zero, is drawn again).
    """
    if seed is None:
        return sorted(math.fmod(heading_offset(count) + 2 * math.pi * j / count, 2 * math.pi)
                      for j in range(count))
    rng = np.random.default_rng(seed)
    headings = []
    while len(headings) < count:
        h = float(rng.uniform(0.0, 2 * math.pi))
        if not math.isclose(h / REPERTOIRE_GRID, round(h / REPERTOIRE_GRID), abs_tol=1e-9):
            headings.append(h)
    return sorted(headings)


def randomization_of(preset: str) -> RandomizationConfig:
    """The `env.randomization` ranges of `preset` (a name or a path), for `eval --randomize`;
    UsageError naming the flag where it has none or cannot be read.
    """
    try:
        ranges = load_preset(preset).env.randomization
    except ConfigError as err:
        raise UsageError(f"--randomize {preset}: {err}") from None
    if ranges is None:
        raise UsageError(f"--randomize {preset}: the preset has no randomization (env.randomization is "
                         f"null); name a preset with ranges, e.g. {DEFAULT_RANDOMIZE_PRESET}")
    return ranges


def _commands(args: argparse.Namespace) -> list[Command]:
    """The commands `eval` rolls out: --command, --headings or the --gaits (all by default)."""
    if args.headings_seed is not None and args.headings is None:
        fail("--headings-seed needs --headings K (the number of random headings)")
    if args.command is not None:
        return [args.command]
    if args.headings is not None:
        return [Command.custom(h, 0) for h in heading_set(args.headings, args.headings_seed)]
    return [Command.from_gait(n) for n in (args.gaits if args.gaits is not None else parse_gaits("all"))]


def check_rollout_memory(commands: int, episodes: int, duration: float, flags: str) -> None:
    """Refuse rollouts whose recording would not fit the memory budget, naming the flags."""
    problem = memory_problem(rollout_bytes(commands * episodes, steps_for(duration)),
                             f"{commands} command(s) x {episodes} episode(s) x {duration:g} s")
    if problem is not None:
        raise UsageError(f"{flags}: {problem}")


def policy_and_physics_inputs(checkpoint: str, robot_config: str | None) -> list[tuple[str, Path]]:
    """The (argument, file) inputs of a command that rolls out a policy: the policy's files and
    the robot YAML (config/robot.yaml where none is given).
    """
    physics = robot_config_path(robot_config)
    return ([("--checkpoint", p) for p in policy_inputs(checkpoint)]
            + ([("--robot-config", physics)] if physics is not None else []))


def run(args: argparse.Namespace) -> None:
    commands = _commands(args)
    t0 = time.perf_counter()
    with cli_errors():
        ranges = None if args.randomize is None else randomization_of(args.randomize)
        check_output_file(args.json, "--json", policy_and_physics_inputs(args.checkpoint, args.robot_config))
        check_rollout_memory(len(commands), args.episodes, args.duration,
                             "--episodes, --gaits, --headings, --duration")
        doc = evaluate(args.checkpoint, commands, args.episodes, args.duration, args.seed, progress=True,
                       robot_config=args.robot_config, randomization=ranges)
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
    which = e.add_mutually_exclusive_group()
    which.add_argument("--gaits", type=parse_gaits, default=None, help="all (the default), or e.g. 1,2,5")
    which.add_argument("--command", type=parse_command, default=None, metavar="HEADING,TURN",
                       help="one custom command instead of the repertoire (gait 0): heading in rad or "
                            "'none', turn -1/0/1")
    which.add_argument("--headings", type=positive(int, MAX_HEADINGS), default=None, metavar="K",
                       help=f"K custom commands (gait 0, turn 0) instead of the repertoire "
                            f"(1..{MAX_HEADINGS}): headings 2 pi / K apart, none of them one of the "
                            "22's multiples of pi/8: offset by pi/K (half the spacing) when K is a "
                            "multiple of 16, else by pi/16 (half the repertoire's grid step)")
    e.add_argument("--headings-seed", type=random_seed, default=None, metavar="S",
                   help="with --headings K: K headings drawn uniformly on the circle with seed S instead")
    e.add_argument("--randomize", nargs="?", const=DEFAULT_RANDOMIZE_PRESET, default=None, metavar="PRESET",
                   help="roll out under the env.randomization ranges of PRESET (a name or a path; "
                        f"default {DEFAULT_RANDOMIZE_PRESET}), each rollout its own draw from --seed")
    e.add_argument("--episodes", type=episodes_type, default=PROTOCOL.episodes_dev,
                   help=f"rollouts per gait (at most {MAX_EPISODES})")
    e.add_argument("--duration", type=duration_type, default=PROTOCOL.duration_dev,
                   help=f"seconds per rollout (at most {MAX_DURATION_S:g})")
    e.add_argument("--seed", type=random_seed, default=PROTOCOL.seed,
                   help="seeds the initial phases (and the --randomize draws)")
    e.add_argument("--json", default=None, metavar="OUT", help="write the metrics to this file")
    e.add_argument("--robot-config", default=None, metavar="FILE",
                   help="the physics to evaluate in: a robot YAML like config/robot.yaml (the default)")
    e.set_defaults(func=run)
