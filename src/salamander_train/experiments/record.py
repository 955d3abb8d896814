"""`experiment record`: one trained run -> a small committable record of everything the report needs.

The report must be regenerable without training or simulating, so every rollout it draws or
tabulates happens here, once, with the seeds written down: the paper's two evaluation protocols
through `evaluate` (cumulative reward: 3 x 25 s per gait; deviation: 10 x 100 s per gait), one
rollout per gait and the 1->4->2->3->5->6 switching sequence for the figures through `rollout`,
the equivariance error over the states of those rollouts, and how fast the figure rollouts drive
the joints (joint_motion). The record is written into a
temporary sibling and put in place as a whole (files.replace_dir), so a failure leaves no half
record behind.
"""

import dataclasses
import json
import shutil
import time
from datetime import UTC, datetime
from pathlib import Path

import numpy as np

from salamander.files import replace_dir
from salamander.gaits import GAITS
from salamander.policy_io import load_checkpoint
from salamander.reward import TERMS
from salamander_train.evaluation.equivariance import equivariance_error, representations
from salamander_train.evaluation.evaluate import evaluate, rounded
from salamander_train.evaluation.joint_motion import JointMotionRecorder, joint_motion
from salamander_train.evaluation.protocol import PROTOCOL, EvaluationProtocol
from salamander_train.evaluation.rollout import Command, Rollouts, rollout, rollout_sequence
from salamander_train.experiments import data as layout
from salamander_train.presets import PRESET_DIR, TrainConfig, load_preset
from salamander_train.provenance import code_commit
from salamander_train.runner.checkpoint import export_checkpoint, load_any
from salamander_train.runner.run_dir import RunConfig, RunDir, is_setting
from salamander_train.viz.tb_scalars import Series, read_all_scalars

CURVE_TAGS = ("Train/mean_reward", "Episode/total", "Episode/no_coverage",
              *(f"Episode/{t}" for t in (*TERMS, "smoothness")), "Perf/collection_time", "Perf/learning_time")
"""curves.csv columns after iteration, env_steps and wall_time, in this order (those logged)."""


def _column_rank(tag: str) -> tuple[int, str]:
    return (CURVE_TAGS.index(tag) if tag in CURVE_TAGS else len(CURVE_TAGS), tag)


def method_mismatch(method: str, train: TrainConfig) -> dict[str, tuple[object, object]]:
    """{setting: (required, found)} where the run's settings contradict the method."""
    found = {"action_space": train.env.action_space, "coverage_reward": train.env.coverage_reward,
             "augmentation": train.augmentation}
    return {k: (want, found[k]) for k, want in layout.METHOD_FLAGS[method].items() if found[k] != want}


PRESET_PARTS = ("network", "ppo")
"""The config parts that only a preset sets (the CLI cannot), so they identify it."""


def _plain(train: TrainConfig) -> dict:
    return RunConfig(train=train).as_plain()["train"]


def preset_drift(train: TrainConfig, preset: str) -> dict[str, tuple[object, object]]:
    """{"part.key": (run's value, preset's value now)} where a run's network and PPO settings differ
    from those of the named preset as it is today; {} for a preset that is not shipped any more.
    A setting the run's config.yaml predates is compared at its default, which the run trained with.
    """
    path = PRESET_DIR / f"{preset}.yaml"
    if not path.is_file():
        return {}
    run, now = _plain(train), _plain(load_preset(str(path)))
    return {f"{part}.{k}": (run[part][k], v) for part in PRESET_PARTS
            for k, v in now[part].items() if run[part][k] != v}


def infer_preset(train: TrainConfig) -> tuple[str, dict]:
    """(preset name, overrides) whose network and PPO settings the run used; ('custom', {}) if none.

    config.yaml stores the resolved settings, not the preset's name; network and PPO cannot be
    changed from the CLI, so they identify the preset, and what differs elsewhere is listed; of
    presets that share them (cpu and robust), the one with the fewest differences. A setting
    added to the code after the run trained is compared at its default, which is what the run
    trained with.
    """
    run = _plain(train)
    found = []
    for path in sorted(PRESET_DIR.glob("*.yaml")):
        preset = _plain(load_preset(str(path)))
        if all(preset[k] == run[k] for k in PRESET_PARTS):
            overrides = {f"{part}.{k}": v for part in ("env", "runner")
                         for k, v in run[part].items()
                         if preset[part][k] != v and k not in ("action_space", "coverage_reward")
                         and is_setting(f"train.{part}.{k}")}
            found.append((len(overrides), path.stem, overrides))
    if not found:
        return "custom", {}
    _, name, overrides = min(found, key=lambda f: f[0])
    return name, overrides


def curve_columns(scalars: dict[str, Series], last_iteration: int, steps_per_iteration: int
                  ) -> dict[str, np.ndarray]:
    """Iteration-indexed columns up to the recorded checkpoint (later iterations are another policy)."""
    iterations = sorted({int(s) for series in scalars.values() for s in series.steps if s <= last_iteration})
    index = {it: i for i, it in enumerate(iterations)}
    n = len(iterations)
    wall = np.full(n, np.nan)
    its = np.array(iterations, dtype=float)
    columns: dict[str, np.ndarray] = {"iteration": its, "env_steps": (its + 1) * steps_per_iteration,
                                      "wall_time": wall}
    for tag in sorted(scalars, key=_column_rank):
        col = np.full(n, np.nan)
        for step, w, v in zip(scalars[tag].steps, scalars[tag].wall_time, scalars[tag].values, strict=True):
            if step <= last_iteration:
                col[index[int(step)]] = v
                wall[index[int(step)]] = np.fmax(wall[index[int(step)]], w)
        columns[tag] = col
    return columns


def _figure_arrays(figs: Rollouts, seq: Rollouts) -> dict[str, np.ndarray]:
    """The figures' rollouts as compact float32 arrays (phases only for a phase policy)."""
    arrays = {"dt": np.float32(figs.dt), "gaits": np.array([c.gait for c in figs.commands], np.int16),
              "pose": figs.pose.astype(np.float32),
              "sequence": np.array(layout.TRANSITION_SEQUENCE, np.int16),
              "sequence_pose": seq.pose[0].astype(np.float32)}
    if figs.phase is not None:
        arrays["phase"] = figs.phase.astype(np.float32)
        arrays["sequence_phase"] = seq.phase[0].astype(np.float32)
    return arrays


def _eval(policy_dir: Path, final_policy: str, episodes: int, duration: float, seed: int) -> dict:
    t0 = time.perf_counter()
    doc = evaluate(str(policy_dir), [Command.from_gait(g.number) for g in GAITS], episodes, duration, seed)
    doc["checkpoint"] = final_policy
    doc["wall_clock_s"] = round(time.perf_counter() - t0, 1)
    return rounded(doc)


def _write_json(path: Path, doc: dict) -> None:
    path.write_text(json.dumps(doc, indent=2) + "\n")


def _run_summary(run: RunDir, ckpt: Path, train: TrainConfig, columns: dict[str, np.ndarray],
                 sessions: list[dict]) -> dict:
    """Budget of the checkpoint's lineage: iterations, env steps, episodes, compute wall-clock."""
    iteration = int(load_checkpoint(ckpt)["iter"])
    per_it = train.env.num_envs * train.runner.num_steps_per_env
    compute = np.nansum(columns.get("Perf/collection_time", np.zeros(1))) + np.nansum(
        columns.get("Perf/learning_time", np.zeros(1)))
    return {"dir": str(run.path), "checkpoint": ckpt.name, "iteration": iteration,
            "iterations": iteration + 1, "steps_per_iteration": per_it, "env_steps": (iteration + 1) * per_it,
            "episode_steps": train.env.episode_steps,
            "episodes": (iteration + 1) * per_it / train.env.episode_steps,
            "wall_clock_s": round(float(compute), 1),
            "wall_clock_note": "sum of the logged per-iteration collection + learning times of the "
                               "checkpoint's lineage",
            "sessions": len(sessions),
            "sessions_wall_clock_s": round(sum(s.get("wall_clock_s_this_session", 0.0) for s in sessions), 1),
            "run_finished_at_checkpoint": bool(sessions) and sessions[-1].get("checkpoint") == ckpt.name}


def _checked_inputs(run: RunDir, method: str, out: Path, checkpoint: str | None, stand_in: bool,
                    force: bool) -> tuple[Path, RunConfig, dict]:
    """(checkpoint path, run config, method mismatch) or RecordError before anything is written."""
    ckpt = run.latest_checkpoint()
    if checkpoint:  # a name inside the run directory, or a path to one: curves and config are the run's
        if Path(checkpoint).parent not in (Path("."), run.path):
            raise layout.RecordError(f"--checkpoint {checkpoint} is not inside --run-dir {run.path}")
        ckpt = run.path / Path(checkpoint).name
    if ckpt is None or not ckpt.is_file():
        raise layout.RecordError(f"{run.path}: no checkpoint {checkpoint or 'model_*.pt'}")
    if not run.has_config():
        raise layout.RecordError(f"{run.config_path}: missing (not a training run directory)")
    if out.exists() and not force:
        raise layout.RecordError(f"{out} exists; pass --force to replace it")
    cfg = run.config()
    mismatch = method_mismatch(method, cfg.train)
    if mismatch and not stand_in:
        raise layout.RecordError(f"{run.path} was not trained as {method}: " + ", ".join(
            f"{k} is {got!r}, {method} needs {want!r}" for k, (want, got) in mismatch.items())
            + " (pass --stand-in to record it anyway, marked as a stand-in)")
    return ckpt, cfg, mismatch


def _write_rollouts(tmp: Path, policy_dir: Path, final_policy: str, p: EvaluationProtocol) -> None:
    """Both evaluations, the figure arrays and the equivariance error, all from the exported policy."""
    _write_json(tmp / layout.EVAL_REWARD,
                _eval(policy_dir, final_policy, p.episodes_reward, p.duration_reward, p.seed))
    _write_json(tmp / layout.EVAL_DEVIATION,
                _eval(policy_dir, final_policy, p.episodes_dev, p.duration_dev, p.seed))
    policy = load_any(policy_dir)
    joints = JointMotionRecorder()
    figs = rollout(policy, [g.number for g in GAITS], 1, p.duration_figures, p.seed, observe=joints)
    motion = joint_motion(joints, [c.gait for c in figs.commands])
    motion["source"] = "every control step of the figure rollouts (22 gaits, one each)"
    _write_json(tmp / layout.JOINT_MOTION, rounded(motion))
    seq = rollout_sequence(policy, list(layout.TRANSITION_SEQUENCE), p.segment, p.seed)
    np.savez_compressed(tmp / layout.ARRAYS, **_figure_arrays(figs, seq))
    states = np.concatenate([figs.obs.reshape(-1, figs.obs.shape[-1]), seq.obs[0]])
    eq = equivariance_error(policy, states, representations(policy.action_space))
    eq["source"] = ("every control step of the figure rollouts (22 gaits, one each) and of the "
                    "transition sequence")
    _write_json(tmp / layout.EQUIVARIANCE, rounded(eq))


def _manifest(method: str, mismatch: dict, cfg: RunConfig, run: dict, protocol: EvaluationProtocol) -> dict:
    t = cfg.train
    preset, overrides = infer_preset(t)
    return {
        "format": layout.FORMAT, "version": layout.VERSION, "method": method,
        "label": layout.METHODS[method], "stand_in": bool(mismatch),
        "stand_in_for": {k: {"method_needs": w, "run_has": g} for k, (w, g) in mismatch.items()} or None,
        "run": run,
        "training": {"seed": cfg.seed, "preset": preset, "preset_overrides": overrides,
                     "action_space": t.env.action_space, "coverage_reward": t.env.coverage_reward,
                     "augmentation": t.augmentation, "hidden_dims": list(t.network.hidden_dims)},
        "protocol": dataclasses.asdict(protocol),
        "recorded_at": datetime.now(UTC).isoformat(timespec="seconds"),
        "code_commit": code_commit(),
    }


def record(run_dir: str | Path, method: str, out: str | Path, checkpoint: str | None = None,
           protocol: EvaluationProtocol = PROTOCOL, stand_in: bool = False, force: bool = False) -> Path:
    """Write the record of `run_dir` (its latest or the named checkpoint) as `method` into `out`."""
    run, out = RunDir(run_dir), Path(out)
    ckpt, cfg, mismatch = _checked_inputs(run, method, out, checkpoint, stand_in, force)
    t0 = time.perf_counter()

    def build(tmp: Path) -> None:
        shutil.copy2(run.config_path, tmp / layout.CONFIG)
        sessions = run.sessions()
        if sessions:
            shutil.copy2(run.sessions_path, tmp / layout.SESSIONS)
        iteration = int(load_checkpoint(ckpt)["iter"])
        per_it = cfg.train.env.num_envs * cfg.train.runner.num_steps_per_env
        columns = curve_columns(read_all_scalars(run.path, CURVE_TAGS), iteration, per_it)
        layout.write_curves(tmp / layout.CURVES, columns)
        policy_dir = export_checkpoint(ckpt, tmp / layout.POLICY_DIR)
        _write_rollouts(tmp, policy_dir, str(out / layout.POLICY_DIR), protocol)
        manifest = _manifest(method, mismatch, cfg, _run_summary(run, ckpt, cfg.train, columns, sessions),
                             protocol)
        manifest["record_wall_clock_s"] = round(time.perf_counter() - t0, 1)
        manifest["files"] = {str(f.relative_to(tmp)): f.stat().st_size
                             for f in sorted(tmp.rglob("*")) if f.is_file()}
        _write_json(tmp / layout.MANIFEST, manifest)

    replace_dir(out, build)
    return out
