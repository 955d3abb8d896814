"""Phase integration and the map from raw policy outputs to phase velocities.

The policy's Gaussian samples arrive unbounded; `action_to_phase_velocity` is the one map from
network output to rad/s, used by the training env, by evaluation and by the policy node.
"""

import numpy as np

from salamander.constants import OMEGA_MAX

TWO_PI = 2.0 * np.pi


def action_to_phase_velocity(action: np.ndarray, scale: float = OMEGA_MAX,
                             clip: float = OMEGA_MAX) -> np.ndarray:
    """Omega = clip(scale * action, -clip, clip) [rad/s]."""
    return np.clip(scale * np.asarray(action, dtype=float), -clip, clip)


def integrate_phase(phase: np.ndarray, omega: np.ndarray, dt: float) -> np.ndarray:
    """Phi <- (phi + clip(omega) * dt) mod 2 pi, the paper's phase update (signed velocities)."""
    omega = np.clip(np.asarray(omega, dtype=float), -OMEGA_MAX, OMEGA_MAX)
    phase = np.mod(np.asarray(phase, dtype=float) + omega * dt, TWO_PI)
    return np.where(phase >= TWO_PI, 0.0, phase)  # mod of a tiny negative number rounds to 2 pi
