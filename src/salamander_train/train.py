"""`train`: PPO (rsl-rl-lib's OnPolicyRunner) with symmetry augmentation on the salamander env."""

import contextlib
import dataclasses
import json
import os
import re
import signal
import sys
import time
from datetime import UTC, datetime
from pathlib import Path

import numpy as np
import torch
import yaml
from rsl_rl.runners import OnPolicyRunner
from tqdm import tqdm

from salamander import config
from salamander.env import SalamanderEnv
from salamander.policy_io import PolicyFileError, load_checkpoint
from salamander.robot import RobotConfig, load_robot_config
from salamander.state import StateError
from salamander_train.advantage_groups import CategoryAdvantages
from salamander_train.cli import UsageError
from salamander_train.distributed import (
    DataParallelRunner,
    DigestLog,
    World,
    barrier,
    distributed_record,
    process_group,
    rank_device,
    rank_env_config,
    rank_seed,
    world_from_env,
)
from salamander_train.lr_steps import LearningRateSteps
from salamander_train.presets import ALGORITHMS, TrainConfig
from salamander_train.provenance import code_commit, code_dirty
from salamander_train.resume import ResumePoint, restore, saved_resume_state


def runner_config(cfg: TrainConfig) -> dict:
    """The nested dict rsl-rl-lib 5.5 expects, built from a validated preset."""
    net = cfg.network
    symmetry = {"use_data_augmentation": True, "use_mirror_loss": False, "mirror_loss_coeff": 0.0,
                "data_augmentation_func": "salamander_train.augmentation:augment"}
    return {
        "num_steps_per_env": cfg.runner.num_steps_per_env,
        "save_interval": cfg.runner.save_interval,
        "obs_groups": {"actor": ["policy"], "critic": ["policy"]},
        "logger": "tensorboard",
        "actor": {"class_name": "MLPModel", "hidden_dims": list(net.hidden_dims),
                  "activation": net.activation, "obs_normalization": False,
                  "distribution_cfg": net.distribution_cfg()},
        "critic": {"class_name": "MLPModel", "hidden_dims": list(net.hidden_dims),
                   "activation": net.activation, "obs_normalization": False},
        "algorithm": {"class_name": ALGORITHMS[net.value_network, cfg.ppo.advantage_normalization],
                      **cfg.ppo.rsl_rl_args(),
                      "symmetry_cfg": symmetry if cfg.augmentation else None},
    }


def run_checkpoints(run_dir: Path) -> list[tuple[int, Path]]:
    """(iteration, path) of every model_<iteration>.pt in `run_dir`, in iteration order."""
    return sorted((int(m.group(1)), p) for p in run_dir.glob("model_*.pt")
                  if (m := re.fullmatch(r"model_(\d+)\.pt", p.name)))


def latest_checkpoint(run_dir: Path) -> Path | None:
    """The model_<iteration>.pt with the highest iteration in `run_dir`."""
    found = run_checkpoints(run_dir)
    return found[-1][1] if found else None


def run_dir_checkpoint(run_dir: Path, resume: bool) -> Path | None:
    """The checkpoint to resume from (None for a new run); refuses a run directory that does not
    fit the request before anything is written into it.
    """
    if run_dir.exists() and not run_dir.is_dir():
        raise UsageError(f"--run-dir {run_dir}: exists and is not a directory")
    checkpoint = latest_checkpoint(run_dir) if run_dir.is_dir() else None
    if resume and checkpoint is None:
        raise UsageError(f"--resume: no checkpoint model_*.pt in {run_dir}")
    if not resume and checkpoint is not None:
        raise UsageError(f"--run-dir {run_dir} already holds checkpoints; pass --resume or a new --run-dir")
    return checkpoint


def resolved_config(cfg: TrainConfig, robot_cfg: RobotConfig, preset: str | None, seed: int,
                    device: str, distributed: dict | None = None) -> dict:
    """What config.yaml records, as the plain data that reading the file back gives.

    `distributed` (world size, envs per rank) is recorded for a multi-process run only; `train`
    always holds the preset's settings for the whole run (num_envs of all ranks together).
    """
    resolved = {"preset": preset, "train": dataclasses.asdict(cfg),
                "robot": dataclasses.asdict(robot_cfg), "seed": seed, "device": device}
    if distributed is not None:
        resolved["distributed"] = distributed
    return as_read_back(resolved)


def as_read_back(data: dict) -> dict:
    """`data` as writing it to YAML and reading it back gives it (tuples become lists, ...)."""
    return yaml.safe_load(yaml.safe_dump(data, sort_keys=False))


NOT_SETTINGS: tuple[str, ...] = ("preset", "train.notes", "train.env.physics_threads", "device",
                                 "distributed")
"""config.yaml keys a resumed session may change: the preset's name or path (a renamed copy of
the same settings trains the same), the preset's free-text notes, the physics' thread count
(the physics gives the same numbers on any), the learner's device (a run started on a CPU may
go on on a GPU) and the number of processes (the batch of all ranks together, which the preset
sets, stays the same).
"""


def config_differences(recorded: object, wanted: object, prefix: str = "") -> list[str]:
    """Dotted keys (`train.ppo.learning_rate`, `train.network.hidden_dims`) whose values differ."""
    if isinstance(recorded, dict) and isinstance(wanted, dict):
        found = []
        for key in list(recorded) + [k for k in wanted if k not in recorded]:
            path = f"{prefix}.{key}" if prefix else str(key)
            if key not in recorded or key not in wanted:
                found.append(path)
            else:
                found += config_differences(recorded[key], wanted[key], path)
        return found
    return [] if recorded == wanted else [prefix or "<top level>"]


def _lookup(data: object, dotted: str) -> object:
    for key in dotted.split("."):
        data = data.get(key, "<absent>") if isinstance(data, dict) else "<absent>"
    return data


def with_defaults(recorded: dict) -> dict:
    """A recorded config.yaml with the settings it does not name filled in with their defaults.

    A setting added after a run started is given a default that keeps the earlier behaviour, so
    for that run it is the value it was trained with; a section that no longer loads is left as
    recorded and compared key by key.
    """
    filled = dict(recorded)
    for key, cls in (("train", TrainConfig), ("robot", RobotConfig)):
        if isinstance(recorded.get(key), dict):
            with contextlib.suppress(config.ConfigError):
                filled[key] = as_read_back(dataclasses.asdict(config.from_dict(cls, recorded[key], key)))
    return filled


def check_resume_config(run_dir: Path, resolved: dict) -> bool:
    """Refuse to resume a run with other settings than it was trained with, naming each differing
    key: one run directory must hold one experiment, and its config.yaml the settings of all its
    checkpoints. Returns whether the run already has a config.yaml (it is then left as it is).
    """
    path = run_dir / "config.yaml"
    if not path.is_file():
        return False
    try:
        recorded = yaml.safe_load(path.read_text())
    except yaml.YAMLError as err:
        raise UsageError(f"--resume: {path} is not valid YAML ({str(err).splitlines()[0]})") from None
    if not isinstance(recorded, dict):
        raise UsageError(f"--resume: {path} does not hold a mapping of settings")
    differing = [k for k in config_differences(with_defaults(recorded), resolved)
                 if not any(k == n or k.startswith(n + ".") for n in NOT_SETTINGS)]
    if differing:
        shown = "; ".join(f"{k}: run {_lookup(recorded, k)!r}, now {_lookup(resolved, k)!r}"
                          for k in differing[:4])
        more = f" and {len(differing) - 4} more" if len(differing) > 4 else ""
        raise UsageError(f"--resume: the settings differ from {path} ({shown}{more}); resume with the "
                         "run's own settings or train into a new --run-dir")
    return True


def restore_runner(runner: OnPolicyRunner, ckpt: dict, source: Path) -> None:
    """What OnPolicyRunner.load does once it has the checkpoint's dict, for a dict read with
    weights_only=True: rsl-rl's own load unpickles whatever the file holds.
    """
    try:
        if runner.alg.load(ckpt, None, True):
            runner.current_learning_iteration = int(ckpt["iter"])
    except (KeyError, RuntimeError, ValueError) as err:
        reason = str(err).strip().splitlines()[0][:200] if str(err).strip() else type(err).__name__
        raise PolicyFileError(f"{source}: does not fit this run's networks ({reason})") from None


def _zero_output_bias(runner: OnPolicyRunner) -> None:
    """Zero-bias output layers (paper): the initial policy has no preferred phase direction."""
    for model in (runner.alg.actor, runner.alg.critic):
        last = [m for m in model.mlp.modules() if isinstance(m, torch.nn.Linear)][-1]
        torch.nn.init.zeros_(last.bias)


class _Progress:
    """One live line: iteration, steps/s, mean episode reward, ETA (rsl-rl's own block -> log)."""

    def __init__(self, runner: OnPolicyRunner, start: int, total: int, steps_per_it: int,
                 shown: bool = True):
        self.runner, self.steps_per_it = runner, steps_per_it
        self.bar = tqdm(total=total, initial=start, unit="it", file=sys.stderr,
                        dynamic_ncols=True, desc="train", disable=not shown)
        self._log = runner.logger.log
        runner.logger.log = self.log

    def log(self, **kw) -> None:
        rew = self.runner.logger.rewbuffer
        mean = float(np.mean(rew)) if len(rew) else float("nan")
        self._log(**kw)
        sps = self.steps_per_it / max(kw["collect_time"] + kw["learn_time"], 1e-9)
        self.bar.set_postfix_str(f"steps/s {sps:,.0f} reward {mean:.2f}")
        self.bar.update(1)


def _raise_interrupt(signum, frame) -> None:
    raise KeyboardInterrupt


def _learn(runner: OnPolicyRunner, resume_point: ResumePoint, progress: _Progress, remaining: int,
           fresh: bool, run_dir: Path, world: World) -> bool:
    """Run the updates; returns whether Ctrl-C or SIGTERM stopped them. A stopped run keeps what
    it learned: rank 0 saves the last completed update, which --resume goes on from.
    """
    previous = signal.signal(signal.SIGTERM, _raise_interrupt)
    try:
        if remaining:
            runner.learn(remaining, init_at_random_ep_len=fresh)
    except KeyboardInterrupt:
        if world.main:
            resume_point.save_last(run_dir)
        return True
    finally:
        signal.signal(signal.SIGTERM, previous)
        progress.bar.close()
    return False


def _start_runner(cfg: TrainConfig, env: SalamanderEnv, run_dir: Path, device: str,
                  ckpt: dict | None, checkpoint: Path | None, world: World
                  ) -> tuple[OnPolicyRunner, ResumePoint, int, str]:
    """The runner, restored from the checkpoint or freshly initialised, the resume point that
    captures it, its first iteration, and how it started: "new", "exact" (the checkpoint's env
    and generator state restored: the run goes on bit for bit) or "fresh episodes" (a checkpoint
    without that state, or data-parallel).
    """
    runner = DataParallelRunner(env, runner_config(cfg), log_dir=str(run_dir), device=device)
    resume_point = ResumePoint(runner, env, with_env=not world.distributed)
    if ckpt is None:
        _zero_output_bias(runner)
        return runner, resume_point, 0, "new"
    restore_runner(runner, ckpt, checkpoint)
    start = runner.current_learning_iteration + 1
    runner.current_learning_iteration = start
    state = saved_resume_state(ckpt)
    if state is None or world.distributed:
        why = "data-parallel run" if world.distributed else "the checkpoint holds no env state"
        print(f"train --resume: {why}; the envs start new episodes, so the run goes on close to, "
              "not exactly as, an uninterrupted one", file=sys.stderr)
        return runner, resume_point, start, "fresh episodes"
    try:
        restore(runner, env, state)
    except StateError as err:
        raise PolicyFileError(f"{checkpoint}: its env state does not fit this run ({err})") from None
    return runner, resume_point, start, "exact"


def train(cfg: TrainConfig, run_dir: Path, seed: int, resume: bool, device: str,
          iterations: int | None = None, preset: str | None = None,
          robot_cfg: RobotConfig | None = None) -> Path:
    """Train (or continue) a run in `run_dir`; returns the final checkpoint path.

    `preset` (the name or file it was loaded from) and the code's commit go into the run's
    records, so an exported policy can say what trained it. `robot_cfg` is the physics (default
    config/robot.yaml); the run's config.yaml records it, so a resume in other physics is refused
    like any other changed setting. Under torchrun every rank calls this
    with the same arguments: each steps its share of the envs with seed + rank, and only rank 0
    writes into `run_dir` (distributed.py).
    """
    world = world_from_env()
    env_cfg = rank_env_config(cfg.env, cfg.ppo.num_mini_batches, cfg.runner.num_steps_per_env, world)
    own_seed = rank_seed(seed, world)
    device = rank_device(device, world)
    checkpoint = run_dir_checkpoint(run_dir, resume)
    ckpt = load_checkpoint(checkpoint) if checkpoint is not None else None
    robot_cfg = load_robot_config() if robot_cfg is None else robot_cfg
    shared = distributed_record(world, env_cfg, device) if world.distributed else None
    resolved = resolved_config(cfg, robot_cfg, preset, seed, device, shared)
    recorded = resume and check_resume_config(run_dir, resolved)
    with process_group(world, device):
        if world.main:
            run_dir.mkdir(parents=True, exist_ok=True)
            if not recorded:
                (run_dir / "config.yaml").write_text(yaml.safe_dump(resolved, sort_keys=False))
        # The learner's numbers depend on torch's CPU thread count (the order of its float sums),
        # which defaults to the machine's cores; fixed to the run's own setting, a seed's run is
        # the same on any machine. The physics gives the same numbers on any thread count.
        torch.set_num_threads(env_cfg.threads)
        torch.manual_seed(own_seed)
        np.random.seed(own_seed)
        env = SalamanderEnv(env_cfg, robot_cfg, seed=own_seed)
        log_path = run_dir / "train.log" if world.main else os.devnull
        with open(log_path, "a") as log_file, contextlib.redirect_stdout(log_file):
            runner, resume_point, start, how = _start_runner(cfg, env, run_dir, device, ckpt,
                                                             checkpoint, world)
            if isinstance(runner.alg, CategoryAdvantages):
                runner.alg.schedule_categories(cfg.ppo.category_advantages_from, start)
            if cfg.ppo.learning_rate_steps:
                LearningRateSteps(runner.alg, cfg.ppo.learning_rate, cfg.ppo.learning_rate_steps,
                                  start)
            total = iterations if iterations is not None else cfg.runner.max_iterations
            steps_per_it = cfg.env.num_envs * cfg.runner.num_steps_per_env
            DigestLog(runner, world).write("start", start)
            progress = _Progress(runner, start, total, steps_per_it, shown=world.main)
            t0 = time.time()
            started_at = datetime.now(UTC).isoformat(timespec="seconds")
            commit, dirty = code_commit(), code_dirty()  # the code this session starts with
            interrupted = _learn(runner, resume_point, progress, max(total - start, 0),
                                 checkpoint is None, run_dir, world)
        if not interrupted:
            barrier(world)  # rank 0 has saved the final checkpoint
    elapsed = time.time() - t0
    final = latest_checkpoint(run_dir)
    if world.main:
        completed = resume_point.completed(start)  # the progress bar can lag its last update
        done = completed - start
        summary = {"iterations": completed, "interrupted": interrupted,
                   "env_steps_this_session": done * steps_per_it,
                   "wall_clock_s_this_session": round(elapsed, 1), "checkpoint": final.name,
                   "started_at": started_at, "start": how, "preset": preset, "code_commit": commit,
                   "code_dirty": dirty}
        if world.distributed:
            summary["world_size"] = world.size
        with open(run_dir / "sessions.jsonl", "a") as f:
            f.write(json.dumps(summary) + "\n")
    env.close()
    return final
