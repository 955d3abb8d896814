"""Evaluation metrics of recorded rollouts (shared/INTERFACES.md, `eval --json`).

Pure functions of pose and reward arrays, batched over episodes, so that tests can check them
against numbers worked out by hand. Directions are measured in the body frame at the start of the
rollout, where the command psi* is defined.
"""

import numpy as np

from salamander.pose import pose_change, wrap_angle


def net_displacement(pose: np.ndarray, heading_window: int = 0) -> np.ndarray:
    """(N, 2) final minus initial body origin in the start body frame; pose (N, T+1, 3).

    The start frame sits at the initial origin. Its heading is the yaw at the start
    (`heading_window` 0) or the circular mean of the yaw over the first `heading_window` steps:
    the girdle line of an undulating body swings within every gait cycle (+-8 deg on lateral and
    diagonal gaits), so one instant's yaw is the body's heading plus the swing at that phase.
    """
    start = np.array(pose[:, 0], dtype=float)
    start[:, 2] = start_heading(pose, heading_window)
    return pose_change(start, pose[:, -1])[:, :2]


def start_heading(pose: np.ndarray, window: int) -> np.ndarray:
    """(N,) the yaw at the start (window 0) or its circular mean over poses 0..window."""
    if window < 0:
        raise ValueError(f"heading window must be >= 0 steps, got {window}")
    yaw = np.asarray(pose, dtype=float)[:, : window + 1, 2]
    return np.arctan2(np.sin(yaw).mean(axis=1), np.cos(yaw).mean(axis=1))


def unwrapped_yaw(yaw: np.ndarray) -> np.ndarray:
    """Yaw along the last axis made continuous, so turns past +-pi keep adding up."""
    return np.unwrap(np.asarray(yaw, dtype=float), axis=-1)


def net_yaw_change(pose: np.ndarray) -> np.ndarray:
    """(N,) signed total yaw change [rad] over the rollout (positive: counterclockwise)."""
    yaw = unwrapped_yaw(pose[..., 2])
    return yaw[:, -1] - yaw[:, 0]


def signed_angle_deg(displacement: np.ndarray, heading: float) -> np.ndarray:
    """(N,) signed angle [deg, -180..180) from the direction psi* to each (x, y) displacement."""
    d = np.asarray(displacement, dtype=float)
    return np.degrees(wrap_angle(np.arctan2(d[:, 1], d[:, 0]) - heading))


def deviation_angle_deg(displacement: np.ndarray, heading: float) -> np.ndarray:
    """(N,) angle [deg, 0..180] between the commanded direction psi* and the net displacement."""
    return np.abs(signed_angle_deg(displacement, heading))


def deviation_distance_m(pose: np.ndarray) -> np.ndarray:
    """(N,) distance [m] between the final and the initial body origin."""
    return np.hypot(*(pose[:, -1, :2] - pose[:, 0, :2]).T)


def progress_m(pose: np.ndarray, heading: float) -> np.ndarray:
    """(N,) distance travelled along the commanded direction psi* of the body frame [m].

    Each step's displacement is taken in the body frame the robot had at that step, so a curved
    gait, whose heading turns with the body, is credited for moving along psi* as it circles;
    without yaw drift this equals the net displacement projected on psi*. Negative: backwards.
    """
    steps = body_frame_steps(pose).sum(axis=1)
    return steps[:, 0] * np.cos(heading) + steps[:, 1] * np.sin(heading)


def body_frame_steps(pose: np.ndarray) -> np.ndarray:
    """(N, T, 2) each step's displacement in the body frame the robot had at that step."""
    return pose_change(pose[:, :-1], pose[:, 1:])[..., :2]


def body_direction_error_deg(pose: np.ndarray, heading: float, settled_fraction: float = 0.5) -> np.ndarray:
    """(N,) signed angle [deg, -180..180] from psi* to the direction the gait walks in its own body
    frame, from the body-frame steps of the last `settled_fraction` of the rollout.

    The deviation angle mixes two errors: heading that drifts or wanders (the start-up transient
    included) and a gait that walks off psi* relative to the body. This separates the second: a
    steady bias here cannot average out over rollouts, while heading wander does.
    """
    if not 0.0 < settled_fraction <= 1.0:
        raise ValueError(f"settled_fraction must be in (0, 1], got {settled_fraction}")
    steps = body_frame_steps(pose)
    start = steps.shape[1] - max(1, round(settled_fraction * steps.shape[1]))
    return signed_angle_deg(steps[:, start:].sum(axis=1), heading)


def speed_mps(pose: np.ndarray, duration: float) -> np.ndarray:
    """(N,) net displacement / duration [m/s]."""
    return deviation_distance_m(pose) / duration


def yaw_rate_rps(pose: np.ndarray, duration: float) -> np.ndarray:
    """(N,) net (unwrapped) yaw change / duration [rad/s], signed."""
    return net_yaw_change(pose) / duration


def cumulative_reward(reward: np.ndarray, dt: float, window_s: float) -> np.ndarray:
    """(N,) undiscounted sum of the per-step rewards over the first `window_s` seconds."""
    steps = min(reward.shape[1], max(1, round(window_s / dt)))
    return reward[:, :steps].sum(axis=1)


def mean_std(values: np.ndarray) -> dict[str, float]:
    """{"mean", "std"} over episodes (population std, as the paper's mean +- std over rollouts)."""
    v = np.asarray(values, dtype=float)
    return {"mean": float(v.mean()), "std": float(v.std())}


def circular_span(phase: np.ndarray) -> np.ndarray:
    """Smallest arc [rad] holding every sample of each phase; phase (T, K) -> (K,).

    The paper judges coverage by the range a leg phase sweeps (Fig. "cov": about 2 pi with the
    coverage reward, under 0.5 pi without). On a circle that range is 2 pi minus the widest gap
    between neighbouring samples, so a phase that keeps rotating spans ~2 pi however it wraps.
    """
    p = np.sort(np.mod(np.asarray(phase, dtype=float), 2.0 * np.pi), axis=0)
    gaps = np.diff(p, axis=0, append=p[:1] + 2.0 * np.pi)
    return 2.0 * np.pi - gaps.max(axis=0)
