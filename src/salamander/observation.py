"""The paper's 20-D observation s_t, in the order of OBS_LAYOUT."""

import numpy as np

from salamander.constants import NUM_LEGS, OBS_DIM


def observation(command: np.ndarray, pose_change: np.ndarray, phase: np.ndarray,
                coverage: np.ndarray) -> np.ndarray:
    """[v*_x, v*_y, omega*, dx, dy, dpsi, (sin phi_i, cos phi_i) x 5, cov_i x 4], batched (N, 20)."""
    n = command.shape[0]
    sc = np.empty((n, phase.shape[1], 2))
    sc[..., 0], sc[..., 1] = np.sin(phase), np.cos(phase)
    obs = np.concatenate([command, pose_change, sc.reshape(n, -1), coverage[:, :NUM_LEGS]], axis=1)
    assert obs.shape[1] == OBS_DIM
    return obs
