"""The safety envelope applied to joint targets before they leave the trajectory generator.

The TG's own targets never leave `robot.target_bounds()`, but the envelope must hold whatever
comes in (a start from another posture, a future TG, a bug), so it is a separate pure function
with a property test, not an assumption.
"""

import numpy as np


def limit_targets(target: np.ndarray, previous: np.ndarray, lower: np.ndarray, upper: np.ndarray,
                  max_step: float) -> np.ndarray:
    """`target` moved at most `max_step` [rad] from `previous`, then clamped to [lower, upper].

    Clamping comes last so the bounds hold even when `previous` lies outside them (the bounds
    win over the rate limit); non-finite targets are replaced by `previous` (then clamped).
    """
    if max_step < 0:
        raise ValueError(f"max_step must be >= 0, got {max_step}")
    target = np.asarray(target, dtype=float)
    previous = np.asarray(previous, dtype=float)
    target = np.where(np.isfinite(target), target, previous)
    stepped = previous + np.clip(target - previous, -max_step, max_step)
    return np.clip(stepped, lower, upper)
