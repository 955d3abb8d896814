#!/usr/bin/env python3
"""Whether PPO learns as much per sample when the next rollout is collected while it learns.

On two cores the physics (two worker threads) and the learner (one torch thread) take turns in
rsl-rl's loop. `OverlappedRunner` runs PPO's update in a thread while the main thread collects
the next rollout with a copy of the policy as it was before that update (the behaviour policy):
one update of policy lag. PPO's ratio is taken against the log-probabilities the behaviour
policy stored, its values and returns come from the behaviour critic, as in asynchronous PPO
variants with one update of lag. With R_k the rollout update k learns from and theta_k the
parameters it starts from:

    R_0 collected with theta_0; then for every update k:
        learner thread: theta_k -> theta_{k+1} on R_k
        main thread:    R_{k+1} collected with theta_k

torch's generator is drawn in rsl-rl's order (the update's mini-batch permutation, then the next
rollout's samples): the collection starts once the update has drawn its permutation, and the
learner's actor draws nothing else (`stop_drawing`), so update 0 is rsl-rl's bit for bit and a
seed's run repeats. Logged times: `collect_time` is the collection's wall time, `learn_time` the
wait for the update after it, so their sum is the update's wall time.

    python research/overlapped_loop.py train --seed 0 --iterations 601 --run-dir runs/overlap_cpu_seed0
    python research/overlapped_loop.py time [--iterations 14] [--skip 3]
    python research/overlapped_loop.py compare --baseline experiments/ours_seed0 experiments/ours_seed1
        --overlapped runs/overlap_cpu_seed0 runs/overlap_cpu_seed1 --figure OUT.png [--json OUT.json]

`train` trains the cpu preset (or `--preset`) with this loop into a run directory (no resume).
`time` gives the medians of rsl-rl's loop and this one from update 0 (scripts/bench/learner.py's
timing). `compare` puts runs of both loops side by side at equal control steps: the reward curve
and, at the last update both reached, the success bar and gait quality from `eval` on every gait.
"""

from __future__ import annotations

import argparse
import copy
import json
import os
import statistics
import sys
import threading
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import torch
from rsl_rl.storage import RolloutStorage
from rsl_rl.utils import check_nan
from tensordict import TensorDict

from salamander.beta_mode import ModeBetaDistribution
from salamander.files import atomic_write_text
from salamander.gaits import GAITS
from salamander_train.cli import check_output_file, cli_errors, fail, positive, random_seed
from salamander_train.evaluation.cli import duration_type, episodes_type
from salamander_train.evaluation.evaluate import evaluate, rounded
from salamander_train.evaluation.rollout import Command
from salamander_train.evaluation.success import bar_summary
from salamander_train.experiments.data import CURVES, read_curves
from salamander_train.presets import load_preset
from salamander_train.runner.distributed import DataParallelRunner
from salamander_train.runner.run_dir import RunDir
from salamander_train.runner.train import train
from salamander_train.viz.tb_scalars import read_scalars, smooth

ROOT = Path(__file__).resolve().parents[1]
REWARD = "Train/mean_reward"


def stop_drawing(dist: ModeBetaDistribution) -> None:
    """Make `dist.sample()` return the mean without drawing from torch's generator: rsl-rl's
    update asks the learner's actor for samples it discards, which must leave the generator to
    the collection running beside it.
    """
    def mean() -> torch.Tensor:
        return (dist._alpha / (dist._alpha + dist._beta)) * dist._range_scale + dist._range_offset

    dist.sample = mean


class _Update(threading.Thread):
    """PPO's update of the algorithm's storage in a thread, with a signal once it has drawn its
    mini-batch permutation (the first mini-batch), and its result or exception for the caller.
    """

    def __init__(self, alg):
        super().__init__(name="ppo-update", daemon=True)
        self.alg = alg
        self.permutation_drawn = threading.Event()
        self.result: dict | None = None
        self.error: BaseException | None = None

    def run(self) -> None:
        storage = self.alg.storage
        generator = storage.mini_batch_generator

        def signalling(*args, **kwargs):
            batches = generator(*args, **kwargs)
            first = next(batches)  # draws the permutation from torch's generator
            self.permutation_drawn.set()
            yield first
            yield from batches

        storage.mini_batch_generator = signalling
        try:
            self.result = self.alg.update()
        except BaseException as err:  # re-raised in the main thread by `finish`
            self.error = err
        finally:
            del storage.mini_batch_generator
            self.permutation_drawn.set()

    def finish(self) -> dict:
        self.join()
        if self.error is not None:
            raise self.error
        return self.result


class OverlappedRunner(DataParallelRunner):
    """rsl-rl-lib's on-policy runner with the next rollout collected while PPO learns."""

    def __init__(self, env, train_cfg: dict, log_dir: str | None = None, device: str = "cpu"):
        super().__init__(env, train_cfg, log_dir=log_dir, device=device)
        if not isinstance(self.alg.actor.distribution, ModeBetaDistribution):
            raise ValueError("runner.overlap needs the mode_beta action distribution")
        self.behaviour = copy.copy(self.alg)
        self.behaviour.actor, self.behaviour.critic = copy.deepcopy((self.alg.actor, self.alg.critic))
        self.behaviour.storage = copy.deepcopy(self.alg.storage)
        self.behaviour.transition = RolloutStorage.Transition()
        stop_drawing(self.alg.actor.distribution)
        self._pending = False  # behaviour.storage holds a rollout the next update learns from

    def _sync_behaviour(self) -> None:
        """The behaviour policy becomes the learner's current one, with its return settings (a
        population member's explored lambda reaches the returns it computes).
        """
        b, alg = self.behaviour, self.alg
        b.actor.load_state_dict(alg.actor.state_dict())
        b.critic.load_state_dict(alg.critic.state_dict())
        b.gamma, b.lam = alg.gamma, alg.lam
        b.normalize_advantage_per_mini_batch = alg.normalize_advantage_per_mini_batch

    def _collect(self, obs: TensorDict) -> TensorDict:
        """One rollout into the behaviour's storage, with its returns: rsl-rl's loop body."""
        b = self.behaviour
        with torch.inference_mode():
            for _ in range(self.cfg["num_steps_per_env"]):
                actions = b.act(obs)
                obs, rewards, dones, extras = self.env.step(actions.to(self.env.device))
                if self.cfg.get("check_for_nan", True):
                    check_nan(obs, rewards, dones)
                obs, rewards, dones = (obs.to(self.device), rewards.to(self.device), dones.to(self.device))
                b.process_env_step(obs, rewards, dones, extras)
                self.logger.process_env_step(rewards, dones, extras, None)
            b.compute_returns(obs)
        self._pending = True
        return obs

    def _hand_over(self) -> None:
        """The collected rollout becomes the learner's; its emptied storage the behaviour's."""
        self.alg.storage, self.behaviour.storage = self.behaviour.storage, self.alg.storage
        self.behaviour.storage.clear()
        self._pending = False

    def learn(self, num_learning_iterations: int, init_at_random_ep_len: bool = False) -> None:
        if init_at_random_ep_len:
            self.env.episode_length_buf = torch.randint_like(
                self.env.episode_length_buf, high=int(self.env.max_episode_length))
        obs = self.env.get_observations().to(self.device)
        self.alg.train_mode()
        self.behaviour.train_mode()
        self.logger.init_logging_writer()
        start_it = self.current_learning_iteration
        total_it = start_it + num_learning_iterations
        if not self._pending:
            self._sync_behaviour()
            obs = self._collect(obs)
        for it in range(start_it, total_it):
            start = time.time()
            self._hand_over()
            update = _Update(self.alg)
            update.start()
            try:
                update.permutation_drawn.wait()
                obs = self._collect(obs)
                collect_time = time.time() - start
            finally:  # a Ctrl-C in the collection lets the update finish before it propagates
                loss_dict = update.finish()
            learn_time = time.time() - start - collect_time
            self._sync_behaviour()
            self.current_learning_iteration = it
            self.logger.log(it=it, start_it=start_it, total_it=total_it, collect_time=collect_time,
                            learn_time=learn_time, loss_dict=loss_dict,
                            learning_rate=self.alg.learning_rate,
                            action_std=self.alg.get_policy().output_std, rnd_weight=None)
            if self.logger.writer is not None and it % self.cfg["save_interval"] == 0:
                self.save(os.path.join(self.logger.log_dir, f"model_{it}.pt"))
        if self.logger.writer is not None:
            self.save(os.path.join(self.logger.log_dir, f"model_{self.current_learning_iteration}.pt"))
            self.logger.stop_logging_writer()


@dataclass(frozen=True)
class Run:
    """One run's reward per update and the policy to evaluate at a given update."""

    path: Path
    iterations: np.ndarray
    reward: np.ndarray

    @classmethod
    def load(cls, path: Path) -> Run:
        if (path / CURVES).is_file():
            curves = read_curves(path / CURVES)
            return cls(path, curves["iteration"].astype(int), curves[REWARD])
        scalars = read_scalars(path, REWARD)
        if scalars is None:
            fail(f"{path}: neither an experiment record ({CURVES}) nor a run directory with {REWARD}")
        return cls(path, scalars[0].astype(int), scalars[1])

    def policy_at(self, iteration: int) -> Path:
        """The record's exported policy (recorded at its last update) or the run's checkpoint."""
        if (self.path / CURVES).is_file():
            if int(self.iterations[-1]) != iteration:
                fail(f"{self.path}: the record's policy is update {self.iterations[-1]}, not {iteration}")
            return self.path / "policy"
        checkpoint = self.path / f"model_{iteration}.pt"
        if not checkpoint.is_file():
            fail(f"{self.path}: no checkpoint of update {iteration} ({checkpoint.name})")
        return checkpoint


def _compare(args: argparse.Namespace, parser: argparse.ArgumentParser) -> int:
    if len(args.baseline) != len(args.overlapped):
        parser.error("--baseline and --overlapped need one run per seed each, in the same order")
    with cli_errors():
        check_output_file(args.figure, "--figure", suffixes=(".png",))
        check_output_file(args.json, "--json")
        runs = {"rsl-rl loop": [Run.load(p) for p in args.baseline],
                "overlapped": [Run.load(p) for p in args.overlapped]}
        last = min(int(r.iterations[-1]) for side in runs.values() for r in side)
        commands = [Command.from_gait(g.number) for g in GAITS]
        doc = {"updates": last + 1, "episodes": args.episodes, "duration_s": args.duration,
               "window": args.window, "runs": {}}
        for side, members in runs.items():
            for run in members:
                seed = RunDir(run.path).config().seed
                keep = run.iterations <= last
                mean, _ = smooth(run.reward[keep], args.window)
                policy = run.policy_at(last)
                bar = bar_summary(evaluate(str(policy), commands, args.episodes, args.duration, seed=0))
                doc["runs"][f"{side}, seed {seed}"] = {
                    "run": str(run.path), "policy": str(policy), "final_reward": float(mean[-1]),
                    "mean_reward_over_run": float(np.mean(run.reward[keep])), **bar}
                quality = "met" if bar["quality_met"] else f"failed {bar['quality_failed_gaits']}"
                print(f"{side:12s} seed {seed}: reward {mean[-1]:.2f} (mean over the run "
                      f"{np.mean(run.reward[keep]):.2f}), success {bar['gaits_passed']}/"
                      f"{bar['gaits_judged']}, gait quality {quality}, min mean coverage "
                      f"{bar['min_mean_leg_coverage']:.2f}", flush=True)
        _plot(runs, last, args.window, doc, args.figure)
        if args.json:
            atomic_write_text(args.json, json.dumps(rounded(doc), indent=1) + "\n")
    return 0


def _plot(runs: dict[str, list[Run]], last: int, window: int, doc: dict, path: str) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, (curves, bars) = plt.subplots(1, 2, figsize=(11, 4), gridspec_kw={"width_ratios": [3, 2]})
    colors = {"rsl-rl loop": "tab:blue", "overlapped": "tab:orange"}
    for side, members in runs.items():
        for k, run in enumerate(members):
            keep = run.iterations <= last
            mean, _ = smooth(run.reward[keep], window)
            curves.plot(run.iterations[keep], mean, color=colors[side], ls=("-", "--", ":")[k % 3],
                        label=f"{side}, seed {RunDir(run.path).config().seed}")
    curves.set_xlabel("update (equal control steps per update)")
    curves.set_ylabel(f"mean episode reward ({window}-update trailing mean)")
    curves.legend(fontsize=8)
    names = list(doc["runs"])
    x = np.arange(len(names))
    passed = [doc["runs"][n]["gaits_passed"] for n in names]
    quality = [22 - len(doc["runs"][n]["quality_failed_gaits"]) for n in names]
    bars.bar(x - 0.2, passed, 0.4, label="success bar")
    bars.bar(x + 0.2, quality, 0.4, label="gait quality")
    bars.set_xticks(x, [n.replace(", ", "\n") for n in names], fontsize=8)
    bars.set_ylabel(f"gaits of 22 at update {last}")
    bars.set_ylim(0, 23)
    bars.legend(fontsize=8, loc="lower right")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def _train(args: argparse.Namespace, parser: argparse.ArgumentParser) -> int:
    with cli_errors():
        cfg = load_preset(args.preset)
        if args.run_dir.exists() and any(args.run_dir.iterdir()):
            fail(f"--run-dir {args.run_dir}: not empty (this probe starts runs, it does not resume them)")
        train(cfg, args.run_dir, args.seed, resume=False, device="cpu", iterations=args.iterations,
              preset=args.preset, runner_class=OverlappedRunner)
    return 0


def _time(args: argparse.Namespace, parser: argparse.ArgumentParser) -> int:
    sys.path.insert(0, str(ROOT / "scripts" / "bench"))
    import learner

    if not 0 <= args.skip < args.iterations:
        parser.error(f"--skip must lie in 0..{args.iterations - 1}, got {args.skip}")
    cfg = load_preset(args.preset)
    batch = cfg.env.num_envs * cfg.runner.num_steps_per_env
    rates = {}
    for setting in (learner.Setting("rsl-rl loop", learner.AUGMENTED),
                    learner.Setting("overlapped", learner.AUGMENTED, runner_class=OverlappedRunner)):
        updates = learner.time_updates(args.preset, setting, args.iterations)[args.skip:]
        collect = statistics.median(u["collection_s"] for u in updates)
        learn = statistics.median(u["learning_s"] for u in updates)
        cpu = statistics.median(u["cpu_s"] for u in updates)
        rates[setting.name] = batch / (collect + learn)
        print(f"{setting.name:12s} collection {collect:.3f} s  learning {learn:.3f} s  "
              f"{rates[setting.name]:,.0f} control steps/s  (CPU {cpu:.2f} s per update)", flush=True)
    gain = rates["overlapped"] / rates["rsl-rl loop"]
    print(f"overlapped: {gain:.2f}x the rsl-rl loop (AugmentedPPO in both)")
    return 0


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    sub = parser.add_subparsers(dest="command", required=True)
    t = sub.add_parser("train", help="train a run with the overlapped loop")
    t.add_argument("--preset", default="cpu")
    t.add_argument("--seed", type=random_seed, default=0)
    t.add_argument("--iterations", type=positive(int), required=True)
    t.add_argument("--run-dir", type=Path, required=True)
    m = sub.add_parser("time", help="time rsl-rl's loop and the overlapped one")
    m.add_argument("--preset", default="cpu")
    m.add_argument("--iterations", type=positive(int), default=14)
    m.add_argument("--skip", type=int, default=3, help="warm-up updates left out of the medians")
    c = sub.add_parser("compare", help="learning per sample of both loops at equal control steps")
    c.add_argument("--baseline", nargs="+", type=Path, required=True,
                   help="rsl-rl's loop, one per seed: run directories or experiment records")
    c.add_argument("--overlapped", nargs="+", type=Path, required=True,
                   help="the same seeds in the same order, overlapped")
    c.add_argument("--episodes", type=episodes_type, default=5)
    c.add_argument("--duration", type=duration_type, default=100.0)
    c.add_argument("--window", type=positive(int), default=50, help="updates in the reward's trailing mean")
    c.add_argument("--figure", required=True)
    c.add_argument("--json")
    args = parser.parse_args(argv)
    return {"train": _train, "time": _time, "compare": _compare}[args.command](args, parser)


if __name__ == "__main__":
    sys.exit(main())
