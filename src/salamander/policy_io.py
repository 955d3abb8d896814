"""Deployable policy files: export from a training checkpoint, load with metadata checks.

A policy directory holds `policy.pt` (the deterministic actor's weights as a plain tensor state
dict, loaded with `weights_only=True`, so no pickled code ever runs) and `policy.json` (what a
deployment must agree with: joint and phase order, control period, action map, stack length,
observation layout, network shape, action distribution). The loader refuses anything that does
not match this build.

The deterministic action is the action distribution's own: the network output for a Gaussian,
the mean (alpha / (alpha + beta), rescaled to [-1, 1]) for a Beta, computed by the distribution
class's own module for it, so deployment and training agree on what the policy means.
"""

import json
import pickle
import re
import zipfile
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import torch
from rsl_rl.modules import MLP
from rsl_rl.utils import resolve_class

import salamander.constants as C  # noqa: N812 - short alias for many constants
from salamander.policy_metadata import (
    BETA,
    BETAS,
    DISTRIBUTIONS,
    FORMAT,
    GAUSSIAN,
    METADATA_FILE,
    VERSION,
    WEIGHTS_FILE,
    PolicyFileError,
    expected_metadata,
    policy_directory,
    read_metadata,
)

__all__ = [  # the metadata names are re-exported: callers import files and loaders from here
    "BETA", "BETAS", "DISTRIBUTIONS", "FORMAT", "GAUSSIAN", "METADATA_FILE", "VERSION", "WEIGHTS_FILE",
    "Policy", "PolicyFileError", "actor_mlp_state", "checkpoint_distribution", "expected_metadata",
    "export_policy", "load_checkpoint", "load_policy", "policy_directory", "read_metadata",
]

def _pickled_global(err: Exception) -> str:
    """The Python object a weights-only load refused (e.g. ` (mymodule.MyClass)`), if torch
    names it.
    """
    found = re.search(r"GLOBAL ([\w.]+)", str(err))
    return f" ({found.group(1)})" if found else ""


def _load_tensors(path: Path, what: str) -> object:
    """`torch.load(path, weights_only=True)` with a message that says why a file is refused.

    torch's own message for any non-tensor content suggests loading again with weights_only
    off, which would run code from the file; a file that needs pickle is refused here instead.
    """
    try:
        return torch.load(path, map_location="cpu", weights_only=True)
    except Exception as err:  # torch raises many types for truncated or foreign files
        if not zipfile.is_zipfile(path):
            raise PolicyFileError(f"{path}: not a {what} (not a file that torch.save writes)") from None
        if isinstance(err, pickle.UnpicklingError):
            raise PolicyFileError(
                f"{path}: the {what} holds a pickled Python object{_pickled_global(err)}, not only "
                "tensors and plain data; refused, since unpickling runs code from the file") from None
        reason = str(err).strip().splitlines()[0][:200] if str(err).strip() else ""
        raise PolicyFileError(f"{path}: not a readable {what} ({err.__class__.__name__}: {reason})"
                              ) from None


def load_checkpoint(path: str | Path) -> dict:
    """An rsl-rl training checkpoint as plain tensors (weights_only: no arbitrary pickles)."""
    path = Path(path)
    if not path.is_file():
        raise PolicyFileError(f"{path}: checkpoint not found")
    ckpt = _load_tensors(path, "training checkpoint")
    if not isinstance(ckpt, dict) or "actor_state_dict" not in ckpt:
        raise PolicyFileError(f"{path}: not an rsl-rl checkpoint (no actor_state_dict)")
    return ckpt


def actor_mlp_state(ckpt: dict) -> dict[str, torch.Tensor]:
    """The actor's MLP weights ('0.weight', ...) from a checkpoint."""
    state = {k[len("mlp."):]: v for k, v in ckpt["actor_state_dict"].items() if k.startswith("mlp.")}
    if not state:
        raise PolicyFileError("checkpoint actor has no MLP weights")
    return state


def _hidden_dims(state: dict[str, torch.Tensor]) -> tuple[int, int, list[int]]:
    weights = [state[k] for k in sorted((k for k in state if k.endswith(".weight")),
                                        key=lambda k: int(k.split(".")[0]))]
    return weights[0].shape[1], weights[-1].shape[0], [w.shape[0] for w in weights[:-1]]


def checkpoint_distribution(ckpt: dict, source: str | Path) -> dict:
    """The actor's action distribution, read from its weights: a Gaussian's network outputs the
    action itself (one output per phase or joint; its std is a separate parameter), a Beta's
    outputs alpha and beta heads, twice as many, and it has no std parameter.
    """
    actor = ckpt["actor_state_dict"]
    _, out_dim, _ = _hidden_dims(actor_mlp_state(ckpt))
    has_std = any(k in actor for k in ("distribution.std_param", "distribution.log_std_param"))
    if has_std or out_dim in (C.ACTION_DIM, C.NUM_JOINTS):
        return GAUSSIAN
    if out_dim in (2 * C.ACTION_DIM, 2 * C.NUM_JOINTS):
        return BETA
    raise PolicyFileError(f"{source}: actor has neither a Gaussian std nor Beta heads "
                          f"(output width {out_dim})")


def _net(meta: dict) -> torch.nn.Module:
    """The deterministic actor that `meta` describes: MLP, then the distribution's mean."""
    net_meta = meta["network"]
    distribution = meta.get("distribution", GAUSSIAN)
    if distribution in BETAS:
        mlp = MLP(net_meta["obs_dim"], [2, net_meta["action_dim"]], net_meta["hidden_dims"],
                  net_meta["activation"])
        head_class, kwargs = resolve_class(distribution)
        kwargs["action_range"] = tuple(kwargs["action_range"])
        head = head_class(net_meta["action_dim"], **kwargs)
        return torch.nn.Sequential(mlp, head.as_deterministic_output_module())
    return MLP(net_meta["obs_dim"], net_meta["action_dim"], net_meta["hidden_dims"],
               net_meta["activation"])


def export_policy(ckpt_path: str | Path, out_dir: str | Path, action_space: str,
                  activation: str = "elu", beta: dict = BETA) -> Path:
    """Write policy.pt and policy.json for the checkpoint; all-or-nothing (temp files + rename).

    A Beta actor's weights do not say which of the Betas (`BETAS`) read them: `beta` names it
    (the run's config.yaml does, salamander_train.checkpoint).
    """
    if beta not in BETAS:
        raise ValueError(f"beta must be one of {BETAS}, got {beta!r}")
    ckpt = load_checkpoint(ckpt_path)
    state = actor_mlp_state(ckpt)
    obs_dim, out_dim, hidden = _hidden_dims(state)
    distribution = checkpoint_distribution(ckpt, ckpt_path)
    if distribution in BETAS:
        distribution = beta
    act_dim = out_dim // 2 if distribution in BETAS else out_dim
    meta = expected_metadata(action_space)
    if sum(w for _, w in meta["observation_layout"]) != obs_dim:
        raise PolicyFileError(f"{ckpt_path}: actor input {obs_dim} does not fit the "
                              f"{action_space} observation layout")
    meta.update({"network": {"obs_dim": obs_dim, "action_dim": act_dim, "hidden_dims": hidden,
                             "activation": activation},
                 "distribution": distribution,
                 "source_checkpoint": Path(ckpt_path).name, "iteration": int(ckpt.get("iter", -1))})
    if distribution in BETAS:  # the deterministic net is Sequential(MLP, mean): keys "0.<layer>"
        state = {f"0.{k}": v for k, v in state.items()}
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    tmp_w, tmp_m = out / (WEIGHTS_FILE + ".tmp"), out / (METADATA_FILE + ".tmp")
    torch.save({k: v.clone() for k, v in state.items()}, tmp_w)
    tmp_m.write_text(json.dumps(meta, indent=2) + "\n")
    tmp_w.replace(out / WEIGHTS_FILE)
    tmp_m.replace(out / METADATA_FILE)
    return out


@dataclass
class Policy:
    """A loaded deterministic policy: raw network output for a batch of observations."""

    net: torch.nn.Module
    metadata: dict

    @property
    def action_space(self) -> str:
        return self.metadata["action_space"]

    @torch.no_grad()
    def __call__(self, obs: np.ndarray) -> np.ndarray:
        x = torch.as_tensor(np.asarray(obs, dtype=np.float32))
        return self.net(x).numpy().astype(float)


def load_policy(path: str | Path) -> Policy:
    """Load a policy directory (or its policy.json), refusing foreign or mismatched files."""
    weights_path = policy_directory(path) / WEIGHTS_FILE
    meta = read_metadata(path)
    if not weights_path.is_file():
        raise PolicyFileError(f"{weights_path}: policy file not found")
    state = _load_tensors(weights_path, "policy weights file")
    try:
        net = _net(meta)
        net.load_state_dict(state)
    except Exception as err:
        raise PolicyFileError(f"{weights_path}: cannot load policy weights ({err.__class__.__name__}: "
                              f"{str(err).splitlines()[0][:200]})") from None
    net.eval()
    return Policy(net, meta)
