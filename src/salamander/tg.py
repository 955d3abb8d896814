"""Trajectory generator: five phases -> 15 joint targets u_tg (paper, Sec. "Action Space").

Leg j: theta_j1 = A cos(phi_j), theta_j2 = A sin(phi_j) + offset, theta_j3 = A cos(phi_j);
spine: theta_Sk = A cos(phi_S) for k = 1..3. Batched over any leading shape.
"""

import numpy as np

from salamander.constants import NUM_JOINTS, NUM_LEGS, NUM_PHASES, TG_AMPLITUDE, TG_OFFSET


def joint_targets(phase: np.ndarray, amplitude: float = TG_AMPLITUDE,
                  offset: float = TG_OFFSET) -> np.ndarray:
    """Joint targets (..., 15) in JOINT_NAMES order from phases (..., 5) in BODY_PARTS order."""
    phase = np.asarray(phase, dtype=float)
    if phase.shape[-1] != NUM_PHASES:
        raise ValueError(f"expected {NUM_PHASES} phases, got shape {phase.shape}")
    c, s = amplitude * np.cos(phase), amplitude * np.sin(phase)
    out = np.empty(phase.shape[:-1] + (NUM_JOINTS,))
    legs = out[..., : 3 * NUM_LEGS].reshape(phase.shape[:-1] + (NUM_LEGS, 3))
    legs[..., 0] = c[..., :NUM_LEGS]
    legs[..., 1] = s[..., :NUM_LEGS] + offset
    legs[..., 2] = c[..., :NUM_LEGS]
    out[..., 3 * NUM_LEGS:] = c[..., NUM_LEGS:]
    return out


def rest_posture() -> np.ndarray:
    """The centre of the TG's range: legs (0, offset, 0), straight spine. The safe STAND pose."""
    out = np.zeros(NUM_JOINTS)
    out[1 : 3 * NUM_LEGS : 3] = TG_OFFSET
    return out
