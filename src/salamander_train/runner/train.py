"""`train`: PPO (rsl-rl-lib's OnPolicyRunner) with symmetry augmentation on the salamander env."""

import contextlib
import os
import signal
import sys
import time
from collections.abc import Callable
from dataclasses import asdict
from datetime import UTC, datetime
from pathlib import Path

import numpy as np
import torch
from rsl_rl.algorithms import PPO
from rsl_rl.runners import OnPolicyRunner
from tqdm import tqdm

from salamander.env import SalamanderEnv
from salamander.policy_io import PolicyFileError, load_checkpoint
from salamander.robot import RobotConfig, load_robot_config
from salamander.state import StateError
from salamander_train.presets import ALGORITHMS, PPOConfig, TrainConfig
from salamander_train.provenance import code_commit, code_dirty
from salamander_train.runner.distributed import (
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
from salamander_train.runner.resume import ResumePoint, restore, saved_resume_state
from salamander_train.runner.run_dir import RunConfig, RunDir

AUGMENTATION = "salamander_train.algorithms.symmetry_augmentation:augment"
"""rsl-rl-lib's `data_augmentation_func` of the symmetry extension."""


def runner_config(cfg: TrainConfig) -> dict:
    """The nested dict rsl-rl-lib 5.5 expects, built from a validated preset."""
    net = cfg.network
    symmetry = {"use_data_augmentation": True, "use_mirror_loss": False, "mirror_loss_coeff": 0.0,
                "data_augmentation_func": AUGMENTATION}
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
        "algorithm": {"class_name": ALGORITHMS[net.value_network],
                      **cfg.ppo.rsl_rl_args(),
                      "symmetry_cfg": symmetry if cfg.augmentation else None},
    }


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


def apply_ppo_settings(alg: PPO, ppo: PPOConfig) -> None:
    """Put the run's PPO settings on a restored algorithm: the optimizer's saved state brings back
    the learning rate it was saved with, and a population member that copied another member's
    checkpoint trains on with its own explored settings. PPO keeps each constructor argument
    under its own name and reads it at every update.
    """
    for key, value in asdict(ppo).items():
        setattr(alg, key, value)
    for group in alg.optimizer.param_groups:
        group["lr"] = ppo.learning_rate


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
                  ckpt: dict | None, checkpoint: Path | None, world: World,
                  runner_class: type[DataParallelRunner]
                  ) -> tuple[DataParallelRunner, ResumePoint, int, str]:
    """The runner, restored from the checkpoint or freshly initialised, the resume point that
    captures it, its first iteration, and how it started: "new", "exact" (the checkpoint's env
    and generator state restored: the run goes on bit for bit) or "fresh episodes" (a checkpoint
    without that state, or data-parallel).
    """
    runner = runner_class(env, runner_config(cfg), log_dir=str(run_dir), device=device)
    resume_point = ResumePoint(runner, env, with_env=not world.distributed)
    if ckpt is None:
        _zero_output_bias(runner)
        return runner, resume_point, 0, "new"
    restore_runner(runner, ckpt, checkpoint)
    apply_ppo_settings(runner.alg, cfg.ppo)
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
          robot_cfg: RobotConfig | None = None,
          started: Callable[[OnPolicyRunner, int], None] | None = None,
          runner_class: type[DataParallelRunner] = DataParallelRunner) -> Path:
    """Train (or continue) a run in `run_dir`; returns the final checkpoint path.

    `preset` (the name or file it was loaded from) and the code's commit go into the run's
    records, so an exported policy can say what trained it. `robot_cfg` is the physics (default
    config/robot.yaml); the run's config.yaml records it, so a resume in other physics is refused
    like any other changed setting. Under torchrun every rank calls this
    with the same arguments: each steps its share of the envs with seed + rank, and only rank 0
    writes into `run_dir` (runner/distributed.py). `started` is called with the runner and its
    first iteration once the runner is built or restored, before it learns (a population member
    records the settings its algorithm trains with). `runner_class` is the training loop:
    rsl-rl's, or a subclass of it with another loop (a research probe's).
    """
    world = world_from_env()
    run = RunDir(run_dir)
    env_cfg = rank_env_config(cfg.env, cfg.ppo.num_mini_batches, cfg.runner.num_steps_per_env, world)
    own_seed = rank_seed(seed, world)
    device = rank_device(device, world)
    checkpoint = run.checkpoint_to_resume(resume)
    ckpt = load_checkpoint(checkpoint) if checkpoint is not None else None
    robot_cfg = load_robot_config() if robot_cfg is None else robot_cfg
    shared = distributed_record(world, env_cfg, device) if world.distributed else None
    wanted = RunConfig(preset, cfg, robot_cfg, seed, device, shared)
    if resume:
        run.check_resume(wanted)
    with process_group(world, device):
        # The learner's numbers depend on torch's CPU thread count (the order of its float sums),
        # which defaults to the machine's cores; fixed to the run's own setting, a seed's run is
        # the same on any machine. The physics gives the same numbers on any thread count.
        torch.set_num_threads(env_cfg.threads)
        torch.manual_seed(own_seed)
        np.random.seed(own_seed)
        # The env is built before anything is written: the physics it compiles is the last check
        # of the configuration, and a run directory exists only for a run that can start.
        env = SalamanderEnv(env_cfg, robot_cfg, seed=own_seed)
        if world.main:
            run_dir.mkdir(parents=True, exist_ok=True)
            if not resume:
                run.write_config(wanted)
        log_path = run.log_path if world.main else os.devnull
        with open(log_path, "a") as log_file, contextlib.redirect_stdout(log_file):
            runner, resume_point, start, how = _start_runner(cfg, env, run_dir, device, ckpt,
                                                             checkpoint, world, runner_class)
            if started is not None:
                started(runner, start)
            total = iterations if iterations is not None else cfg.runner.max_iterations
            steps_per_it = cfg.env.num_envs * cfg.runner.num_steps_per_env
            DigestLog(runner, world).write("start", start)
            progress = _Progress(runner, start, total, steps_per_it, shown=world.main)
            t0 = time.time()
            session = {"started_at": datetime.now(UTC).isoformat(timespec="seconds"), "start": how,
                       "preset": preset, "code_commit": code_commit(),  # the code it starts with
                       "code_dirty": code_dirty()}
            interrupted = _learn(runner, resume_point, progress, max(total - start, 0),
                                 checkpoint is None, run_dir, world)
        if not interrupted:
            barrier(world)  # rank 0 has saved the final checkpoint
    elapsed = time.time() - t0
    final = run.latest_checkpoint()
    if world.main:
        completed = resume_point.completed(start)  # the progress bar can lag its last update
        run.append_session({"iterations": completed, "interrupted": interrupted,
                            "env_steps_this_session": (completed - start) * steps_per_it,
                            "wall_clock_s_this_session": round(elapsed, 1), "checkpoint": final.name,
                            **session, **({"world_size": world.size} if world.distributed else {})})
    env.close()
    return final
