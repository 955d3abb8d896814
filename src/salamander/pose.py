"""Planar body pose from the two girdles, and pose change between two poses.

The body frame (docs/INTERFACES.md): origin midway between the girdles, x from the hind girdle
toward the front girdle, z up. The mocap node and the simulator both call `body_pose_from_girdles`,
so the pose that training saw is the pose that deployment computes.
"""

import numpy as np


def wrap_angle(angle: np.ndarray | float) -> np.ndarray:
    """Wrap angles to [-pi, pi)."""
    return (np.asarray(angle) + np.pi) % (2.0 * np.pi) - np.pi


def body_pose_from_girdles(front: np.ndarray, hind: np.ndarray) -> np.ndarray:
    """Planar pose (x, y, yaw) from girdle positions; any leading batch shape, last axis >= 2.

    Only x and y of the inputs are used: the robot's yaw is the direction hind -> front in the
    ground plane, which is all the paper's pose stack needs.
    """
    front = np.asarray(front, dtype=float)
    hind = np.asarray(hind, dtype=float)
    if front.shape[-1] < 2 or hind.shape[-1] < 2:
        raise ValueError("girdle positions need at least x and y")
    axis = front[..., :2] - hind[..., :2]
    if np.any(np.hypot(axis[..., 0], axis[..., 1]) < 1e-9):
        raise ValueError("front and hind girdle coincide: the body yaw is undefined")
    centre = 0.5 * (front[..., :2] + hind[..., :2])
    yaw = np.arctan2(axis[..., 1], axis[..., 0])
    return np.concatenate([centre, yaw[..., None]], axis=-1)


def pose_change(earliest: np.ndarray, newest: np.ndarray) -> np.ndarray:
    """(dx, dy, dpsi) of `newest` in the body frame of `earliest`; poses are (..., 3) x, y, yaw.

    The yaw difference is taken as given (not wrapped), so a caller that stores unwrapped yaw gets
    turns larger than pi right; the pose stack does exactly that.
    """
    earliest = np.asarray(earliest, dtype=float)
    newest = np.asarray(newest, dtype=float)
    d = newest[..., :2] - earliest[..., :2]
    c, s = np.cos(earliest[..., 2]), np.sin(earliest[..., 2])
    dx = c * d[..., 0] + s * d[..., 1]
    dy = -s * d[..., 0] + c * d[..., 1]
    return np.stack([dx, dy, newest[..., 2] - earliest[..., 2]], axis=-1)
