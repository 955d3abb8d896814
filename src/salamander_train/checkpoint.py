"""Where the offline tools get a policy from: a training checkpoint or an exported policy dir.

`eval` and `plot` accept either; a checkpoint is exported into a temporary directory with the
core's `export_policy` and loaded back with `load_policy`, so evaluation runs exactly the network
and metadata checks that deployment runs, not a second copy of the actor.
"""

import tempfile
from pathlib import Path

import yaml

from salamander.controllers import CONTROLLERS
from salamander.policy_io import (
    BETA,
    BETAS,
    DISTRIBUTIONS,
    METADATA_FILE,
    WEIGHTS_FILE,
    Policy,
    PolicyFileError,
    actor_mlp_state,
    expected_metadata,
    export_policy,
    load_checkpoint,
    load_policy,
)
from salamander_train.training_record import write_training_record

ACTION_SPACES: tuple[str, ...] = tuple(CONTROLLERS)


def _obs_dim(action_space: str) -> int:
    return sum(width for _, width in expected_metadata(action_space)["observation_layout"])


def checkpoint_action_space(ckpt: dict, source: str | Path) -> str:
    """'phase' or 'joint' from the actor's input width (20 = phase, 21 = end-to-end joint)."""
    try:
        first = actor_mlp_state(ckpt)["0.weight"]
    except (PolicyFileError, KeyError, AttributeError, TypeError):
        raise PolicyFileError(f"{source}: checkpoint actor has no MLP input layer") from None
    width = int(first.shape[1]) if getattr(first, "ndim", 0) == 2 else -1
    for space in ACTION_SPACES:
        if width == _obs_dim(space):
            return space
    raise PolicyFileError(f"{source}: actor input width {width} matches neither the phase "
                          f"({_obs_dim('phase')}) nor the joint ({_obs_dim('joint')}) observation")


def _run_network_setting(ckpt_path: Path, key: str, default: str) -> str:
    """`train.network.<key>` of the run's config.yaml beside the checkpoint, or `default`.

    Checkpoints carry weights only; a run trained with another activation or Beta would otherwise
    export a network that silently computes something else.
    """
    cfg_file = ckpt_path.parent / "config.yaml"
    try:
        data = yaml.safe_load(cfg_file.read_text())
        return str(data["train"]["network"][key])
    except (OSError, yaml.YAMLError, KeyError, TypeError):
        return default


def run_activation(ckpt_path: Path) -> str:
    """The actor activation the run trained with (default elu)."""
    return _run_network_setting(ckpt_path, "activation", "elu")


def run_beta(ckpt_path: Path) -> dict:
    """The Beta a Beta actor of the run is read with: `mode_beta` where its config.yaml says so,
    rsl-rl's Beta otherwise (runs from before the choice existed).
    """
    chosen = DISTRIBUTIONS.get(_run_network_setting(ckpt_path, "distribution", "beta"))
    return chosen if chosen in BETAS else BETA


def export_checkpoint(ckpt_path: str | Path, out_dir: str | Path) -> Path:
    """Export a training checkpoint with its detected action space, and its run's training
    record (training.json) where it has one; nothing written on error.
    """
    ckpt_path = Path(ckpt_path)
    ckpt = load_checkpoint(ckpt_path)
    space = checkpoint_action_space(ckpt, ckpt_path)
    out = export_policy(ckpt_path, out_dir, space, activation=run_activation(ckpt_path),
                        beta=run_beta(ckpt_path))
    write_training_record(ckpt_path, int(ckpt.get("iter", -1)), out)
    return out


def is_policy_dir(path: Path) -> bool:
    """An exported policy: a directory, or its policy.json / policy.pt named directly."""
    return path.is_dir() or path.name in (METADATA_FILE, WEIGHTS_FILE)


def load_any(path: str | Path) -> Policy:
    """A deterministic policy from an exported policy dir (or its policy.json) or a model_*.pt."""
    path = Path(path)
    if is_policy_dir(path):
        return load_policy(path.parent if path.name == WEIGHTS_FILE else path)
    with tempfile.TemporaryDirectory(prefix="salamander_policy_") as tmp:
        policy = load_policy(export_checkpoint(path, tmp))
    policy.metadata["source_checkpoint"] = str(path)
    return policy
