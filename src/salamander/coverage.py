"""Per-leg phase coverage from the largest circular gap of the stored phases."""

import numpy as np

TWO_PI = 2.0 * np.pi


def phase_coverage(phases: np.ndarray) -> np.ndarray:
    """Coverage in [0, 1] of samples along the last axis: (2 pi - largest gap) / 2 pi.

    `phases` (..., K) in [0, 2 pi). The gaps between sorted samples include the wrap-around gap
    from the largest back to the smallest sample, so samples on both sides of 0 count as close.
    """
    p = np.sort(np.mod(phases, TWO_PI), axis=-1)
    gaps = np.diff(p, axis=-1)
    wrap = TWO_PI - (p[..., -1] - p[..., 0])
    d_max = np.maximum(gaps.max(axis=-1, initial=0.0), wrap)
    return (TWO_PI - d_max) / TWO_PI
