"""`train`: PPO (rsl-rl-lib's OnPolicyRunner) with symmetry augmentation on the salamander env."""

import contextlib
import dataclasses
import json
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

from salamander.env import SalamanderEnv
from salamander.robot import load_robot_config
from salamander_train.presets import TrainConfig
from salamander_train.provenance import code_commit, code_dirty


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
        "algorithm": {"class_name": "PPO", **dataclasses.asdict(cfg.ppo),
                      "symmetry_cfg": symmetry if cfg.augmentation else None},
    }


def latest_checkpoint(run_dir: Path) -> Path | None:
    """The model_<iteration>.pt with the highest iteration in `run_dir`."""
    found = [(int(m.group(1)), p) for p in run_dir.glob("model_*.pt")
             if (m := re.fullmatch(r"model_(\d+)\.pt", p.name))]
    return max(found)[1] if found else None


def _zero_output_bias(runner: OnPolicyRunner) -> None:
    """Zero-bias output layers (paper): the initial policy has no preferred phase direction."""
    for model in (runner.alg.actor, runner.alg.critic):
        last = [m for m in model.mlp.modules() if isinstance(m, torch.nn.Linear)][-1]
        torch.nn.init.zeros_(last.bias)


class _Progress:
    """One live line: iteration, steps/s, mean episode reward, ETA (rsl-rl's own block -> log)."""

    def __init__(self, runner: OnPolicyRunner, start: int, total: int, steps_per_it: int):
        self.runner, self.steps_per_it = runner, steps_per_it
        self.bar = tqdm(total=total, initial=start, unit="it", file=sys.stderr,
                        dynamic_ncols=True, desc="train")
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


def train(cfg: TrainConfig, run_dir: Path, seed: int, resume: bool, device: str,
          iterations: int | None = None, preset: str | None = None) -> Path:
    """Train (or continue) a run in `run_dir`; returns the final checkpoint path.

    `preset` (the name or file it was loaded from) and the code's commit go into the run's
    records, so an exported policy can say what trained it.
    """
    run_dir.mkdir(parents=True, exist_ok=True)
    checkpoint = latest_checkpoint(run_dir) if resume else None
    if resume and checkpoint is None:
        raise SystemExit(f"--resume: no checkpoint model_*.pt in {run_dir}")
    if not resume and latest_checkpoint(run_dir) is not None:
        raise SystemExit(f"{run_dir} already holds checkpoints; pass --resume or a new --run-dir")
    torch.manual_seed(seed)
    np.random.seed(seed)
    robot_cfg = load_robot_config()
    resolved = {"preset": preset, "train": dataclasses.asdict(cfg),
                "robot": dataclasses.asdict(robot_cfg), "seed": seed, "device": device}
    (run_dir / "config.yaml").write_text(yaml.safe_dump(resolved, sort_keys=False))
    env = SalamanderEnv(cfg.env, robot_cfg, seed=seed)
    rcfg = runner_config(cfg)
    log_file = open(run_dir / "train.log", "a")  # noqa: SIM115 - closed below
    with contextlib.redirect_stdout(log_file):
        runner = OnPolicyRunner(env, rcfg, log_dir=str(run_dir), device=device)
        start = 0
        if checkpoint is not None:
            runner.load(str(checkpoint), map_location=device)
            start = runner.current_learning_iteration + 1
            runner.current_learning_iteration = start
        else:
            _zero_output_bias(runner)
        total = iterations if iterations is not None else cfg.runner.max_iterations
        remaining = max(total - start, 0)
        steps_per_it = cfg.env.num_envs * cfg.runner.num_steps_per_env
        progress = _Progress(runner, start, total, steps_per_it)
        t0 = time.time()
        started_at = datetime.now(UTC).isoformat(timespec="seconds")
        interrupted = False
        previous = signal.signal(signal.SIGTERM, _raise_interrupt)
        try:
            if remaining:
                runner.learn(remaining, init_at_random_ep_len=checkpoint is None)
        except KeyboardInterrupt:  # Ctrl-C or SIGTERM: keep what was learned, --resume goes on
            interrupted = True
            if progress.bar.n > start:  # the bar counts completed iterations
                runner.current_learning_iteration = progress.bar.n - 1
                runner.save(str(run_dir / f"model_{progress.bar.n - 1}.pt"))
        finally:
            signal.signal(signal.SIGTERM, previous)
            progress.bar.close()
    log_file.close()
    elapsed = time.time() - t0
    final = latest_checkpoint(run_dir)
    done = progress.bar.n - start
    summary = {"iterations": progress.bar.n, "interrupted": interrupted,
               "env_steps_this_session": done * steps_per_it,
               "wall_clock_s_this_session": round(elapsed, 1), "checkpoint": final.name,
               "started_at": started_at, "preset": preset, "code_commit": code_commit(),
               "code_dirty": code_dirty()}
    with open(run_dir / "sessions.jsonl", "a") as f:
        f.write(json.dumps(summary) + "\n")
    env.close()
    return final
