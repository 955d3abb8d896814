#!/usr/bin/env python3
"""Benchmark: one preset update, collection and learning timed apart, per PPO class, thread count and loop.

Each configuration trains the preset from the same seed for --iterations updates in this process
(rsl-rl's runner, the preset's batch, network and epochs) and reports the
medians of the updates after --skip warm-up ones: collection (env steps and actions), learning
(PPO epochs) and control steps per second. Configurations:
- `rsl_rl`: rsl-rl's PPO, which computes the logged-only mirror loss on every mini-batch;
- `augmented`: AugmentedPPO, the presets' class: the same parameters bit for bit, the mirror loss
  measured once per update;
- with `--learn-threads N`, `augmented` with N torch threads while learning (the physics is idle
  then; a thread count changes the order of torch's sums, so that variant's numbers differ).
Each line also gives the process's CPU seconds per update (every thread together). `--checkpoint` starts every
configuration from a trained checkpoint instead of update 0: walking robots make more contacts,
so the physics costs more than in a new run's first updates.

    scripts/bench/learner.py [--preset cpu] [--iterations 12] [--skip 2] [--learn-threads 2]
        [--checkpoint policies/default/model.pt] [--json OUT]
"""

import argparse
import contextlib
import dataclasses
import io
import json
import statistics
import sys
import time
from pathlib import Path

import torch

from salamander.env import SalamanderEnv
from salamander.files import atomic_write_text
from salamander.policy_io import load_checkpoint
from salamander_train.algorithms.augmented_ppo import ALGORITHM as AUGMENTED
from salamander_train.cli import check_output_file, cli_errors, positive
from salamander_train.presets import load_preset
from salamander_train.runner.distributed import DataParallelRunner
from salamander_train.runner.train import restore_runner, runner_config


@dataclasses.dataclass(frozen=True)
class Setting:
    name: str
    class_name: str
    runner_class: type[DataParallelRunner] = DataParallelRunner
    learn_threads: int | None = None


SETTINGS = (Setting("rsl_rl", "PPO"), Setting("augmented", AUGMENTED))


def time_updates(preset: str, setting: Setting, iterations: int,
                 checkpoint: Path | None = None) -> list[dict]:
    """Collection and learning seconds of each update of `preset` trained as `setting` says."""
    cfg = load_preset(preset)
    torch.manual_seed(0)
    torch.set_num_threads(cfg.env.threads)
    env = SalamanderEnv(cfg.env, seed=0)
    rc = runner_config(cfg)
    rc["algorithm"]["class_name"] = setting.class_name
    with contextlib.redirect_stdout(io.StringIO()):  # the runner prints its networks
        runner = setting.runner_class(env, rc, log_dir=None, device="cpu")
    if checkpoint is not None:
        restore_runner(runner, load_checkpoint(checkpoint), checkpoint)
    out = []
    cpu = [time.process_time()]

    def log(**kw) -> None:
        cpu.append(time.process_time())
        out.append({"collection_s": kw["collect_time"], "learning_s": kw["learn_time"],
                    "cpu_s": cpu[-1] - cpu[-2]})

    runner.logger.log = log
    if setting.learn_threads:
        update = runner.alg.update

        def update_on_threads():
            torch.set_num_threads(setting.learn_threads)
            try:
                return update()
            finally:
                torch.set_num_threads(cfg.env.threads)

        runner.alg.update = update_on_threads
    try:
        runner.learn(iterations)
    finally:
        env.close()
    return out


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--preset", default="cpu")
    parser.add_argument("--iterations", type=positive(int), default=12)
    parser.add_argument("--skip", type=int, default=2, help="warm-up updates left out of the medians")
    parser.add_argument("--learn-threads", type=positive(int),
                        help="also time AugmentedPPO learning on N threads")
    parser.add_argument("--checkpoint", type=Path, help="start from this checkpoint (model_*.pt)")
    parser.add_argument("--json", help="write the medians here")
    args = parser.parse_args(argv)
    if not 0 <= args.skip < args.iterations:
        parser.error(f"--skip must lie in 0..{args.iterations - 1}, got {args.skip}")
    with cli_errors():
        check_output_file(args.json, "--json")
        steps = load_preset(args.preset)
        if args.checkpoint is not None:
            load_checkpoint(args.checkpoint)  # a file that is not a checkpoint is refused first
    batch = steps.env.num_envs * steps.runner.num_steps_per_env
    settings = list(SETTINGS)
    if args.learn_threads:
        settings.append(Setting(f"augmented, {args.learn_threads} learning threads", AUGMENTED,
                                learn_threads=args.learn_threads))
    summary = {}
    for setting in settings:
        name = setting.name
        updates = time_updates(args.preset, setting, args.iterations, args.checkpoint)[args.skip:]
        collect = statistics.median(u["collection_s"] for u in updates)
        learn = statistics.median(u["learning_s"] for u in updates)
        cpu = statistics.median(u["cpu_s"] for u in updates)
        rate = batch / (collect + learn)
        summary[name] = {"collection_s": collect, "learning_s": learn, "cpu_s": cpu, "steps_per_s": rate}
        print(f"{name:40s} collection {collect:.3f} s  learning {learn:.3f} s  "
              f"{rate:,.0f} control steps/s  (CPU {cpu:.2f} s per update)", flush=True)
    base = summary["rsl_rl"]["steps_per_s"]
    for name, s in summary.items():
        print(f"{name:40s} {s['steps_per_s'] / base:.2f}x rsl-rl's PPO")
    if args.json:
        doc = {"preset": args.preset, "batch": batch, **summary}
        atomic_write_text(args.json, json.dumps(doc, indent=1) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
