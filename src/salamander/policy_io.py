"""Deployable policy files: export from a training checkpoint, load with metadata checks.

A policy directory holds `policy.pt` (the deterministic actor's weights as a plain tensor state
dict, loaded with `weights_only=True`, so no pickled code ever runs) and `policy.json` (what a
deployment must agree with: joint and phase order, control period, action map, stack length,
observation layout, network shape). The loader refuses anything that does not match this build.
"""

import json
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import torch
from rsl_rl.modules import MLP

import salamander.constants as C  # noqa: N812 - short alias for many constants

FORMAT = "salamander-policy"
VERSION = 1
WEIGHTS_FILE = "policy.pt"
METADATA_FILE = "policy.json"


class PolicyFileError(RuntimeError):
    """A policy or checkpoint file that is missing, corrupt, foreign or mismatched."""


def expected_metadata(action_space: str) -> dict:
    """The fields a policy must carry for this build of the controller."""
    phase = action_space == "phase"
    return {
        "format": FORMAT,
        "version": VERSION,
        "action_space": action_space,
        "joint_names": list(C.JOINT_NAMES),
        "body_parts": list(C.BODY_PARTS),
        "control_period": C.CTRL_DT,
        "action_scale": C.OMEGA_MAX if phase else C.TG_AMPLITUDE,
        "action_clip": C.OMEGA_MAX if phase else 1.0,
        "stack_length": C.STACK_LENGTH,
        "observation_layout": ([list(b) for b in C.OBS_LAYOUT] if phase else
                               [["command", 3], ["pose_change", 3], ["last_action", C.NUM_JOINTS]]),
        "tg": {"amplitude": C.TG_AMPLITUDE, "offset": C.TG_OFFSET},
    }


def load_checkpoint(path: str | Path) -> dict:
    """An rsl-rl training checkpoint as plain tensors (weights_only: no arbitrary pickles)."""
    path = Path(path)
    if not path.is_file():
        raise PolicyFileError(f"{path}: checkpoint not found")
    try:
        ckpt = torch.load(path, map_location="cpu", weights_only=True)
    except Exception as err:  # torch raises many types for truncated or foreign files
        raise PolicyFileError(f"{path}: not a readable training checkpoint ({err.__class__.__name__}: "
                              f"{str(err).splitlines()[0][:200]})") from None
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


def export_policy(ckpt_path: str | Path, out_dir: str | Path, action_space: str,
                  activation: str = "elu") -> Path:
    """Write policy.pt and policy.json for the checkpoint; all-or-nothing (temp files + rename)."""
    ckpt = load_checkpoint(ckpt_path)
    state = actor_mlp_state(ckpt)
    obs_dim, act_dim, hidden = _hidden_dims(state)
    meta = expected_metadata(action_space)
    if sum(w for _, w in meta["observation_layout"]) != obs_dim:
        raise PolicyFileError(f"{ckpt_path}: actor input {obs_dim} does not fit the "
                              f"{action_space} observation layout")
    meta.update({"network": {"obs_dim": obs_dim, "action_dim": act_dim, "hidden_dims": hidden,
                             "activation": activation},
                 "source_checkpoint": Path(ckpt_path).name, "iteration": int(ckpt.get("iter", -1))})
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


def _compare(meta: dict, expected: dict, source: Path) -> None:
    for key, want in expected.items():
        got = meta.get(key)
        same = (math.isclose(got, want, rel_tol=1e-9) if isinstance(want, float)
                and isinstance(got, int | float) else got == want)
        if isinstance(want, dict) and isinstance(got, dict):
            same = got.keys() == want.keys() and all(
                math.isclose(got[k], want[k], rel_tol=1e-9) for k in want)
        if not same:
            raise PolicyFileError(f"{source}: metadata '{key}' is {got!r}, this controller needs {want!r}")


def load_policy(path: str | Path) -> Policy:
    """Load a policy directory (or its policy.json), refusing foreign or mismatched files."""
    path = Path(path)
    directory = path.parent if path.suffix == ".json" else path
    meta_path, weights_path = directory / METADATA_FILE, directory / WEIGHTS_FILE
    for p in (meta_path, weights_path):
        if not p.is_file():
            raise PolicyFileError(f"{p}: policy file not found")
    try:
        meta = json.loads(meta_path.read_text())
    except (json.JSONDecodeError, UnicodeDecodeError) as err:
        raise PolicyFileError(f"{meta_path}: not valid JSON ({err})") from None
    if not isinstance(meta, dict) or meta.get("format") != FORMAT:
        raise PolicyFileError(f"{meta_path}: not a {FORMAT} metadata file")
    if meta.get("action_space") not in ("phase", "joint"):
        raise PolicyFileError(f"{meta_path}: unknown action_space {meta.get('action_space')!r}")
    _compare(meta, expected_metadata(meta["action_space"]), meta_path)
    try:
        state = torch.load(weights_path, map_location="cpu", weights_only=True)
        net_meta = meta["network"]
        net = MLP(net_meta["obs_dim"], net_meta["action_dim"], net_meta["hidden_dims"],
                  net_meta["activation"])
        net.load_state_dict(state)
    except Exception as err:
        raise PolicyFileError(f"{weights_path}: cannot load policy weights ({err.__class__.__name__}: "
                              f"{str(err).splitlines()[0][:200]})") from None
    net.eval()
    return Policy(net, meta)
