"""Which measured body poses the policy may use: finite, and no faster than the robot can move.

The one owner of the plausibility bound. The mocap node (sim and Qualisys sources) and
PolicyRunner both check every pose with a `PoseGuard`; a rejected pose is dropped and counted,
so the consumer keeps its last good pose and, if only bad ones come, its stale-input handling
takes over (the policy publishes zero phase velocities and the TG holds the phases).

The bound is physical, not statistical. The robot walks at about 0.1 m/s and turns at about
0.2 rad/s (gait 1: ~1.9 m in 20 s, gait 5: ~3 rad in 20 s, tests/ros/test_walking.py); its
servos' no-load speed is 4.19 rad/s (constants.SERVO_NO_LOAD_SPEED), which swings a foot some
0.15 m from its hip joint at ~0.6 m/s. MAX_BODY_SPEED and MAX_BODY_YAW_RATE sit an order of
magnitude above all of that, and far below what bad data looks like: front and hind markers
swapped within one 100 Hz frame is a yaw step of pi in 0.01 s (314 rad/s), a marker mislabelled
across the capture volume is metres in one frame. The slack covers measurement noise and two
samples that arrive with (almost) the same time: then the rate bound alone would allow no motion
at all.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from salamander.pose import wrap_angle

MAX_BODY_SPEED = 2.0
"""[m/s] fastest plausible planar speed of the body origin."""

MAX_BODY_YAW_RATE = 4.0
"""[rad/s] fastest plausible body yaw rate."""

POSITION_SLACK = 0.03
"""[m] change allowed between two samples on top of MAX_BODY_SPEED * dt (noise, equal times)."""

YAW_SLACK = 0.1
"""[rad] change allowed between two samples on top of MAX_BODY_YAW_RATE * dt."""


@dataclass(frozen=True)
class PoseBound:
    """How far a pose may be from the last accepted one, `dt` seconds later."""

    max_speed: float = MAX_BODY_SPEED
    max_yaw_rate: float = MAX_BODY_YAW_RATE
    position_slack: float = POSITION_SLACK
    yaw_slack: float = YAW_SLACK


def implausibility(
    pose: np.ndarray, t: float, last: tuple[np.ndarray, float] | None, bound: PoseBound = PoseBound()
) -> str | None:
    """Why the planar pose (x, y, yaw) at time `t` is implausible after `last`; None if it is fine.

    `last` is the last accepted (pose, time), None when there is none yet. A time before `last`'s
    (a restarted simulation, a reset clock) is no basis for a rate: such a pose is judged alone.
    """
    pose = np.asarray(pose, dtype=float)
    if pose.shape != (3,):
        return f"expected (x, y, yaw), got shape {pose.shape}"
    if not np.all(np.isfinite(pose)):
        return f"not finite: {_fmt(pose)}"
    if last is None or t < last[1]:
        return None
    previous, t_previous = last
    dt = t - t_previous
    moved = math.hypot(pose[0] - previous[0], pose[1] - previous[1])
    allowed = bound.max_speed * dt + bound.position_slack
    if moved > allowed:
        return (f"jumped {moved:.3f} m in {dt:.3f} s (at most {bound.max_speed} m/s + "
                f"{bound.position_slack} m): {_fmt(previous)} -> {_fmt(pose)}")
    turned = abs(float(wrap_angle(pose[2] - previous[2])))
    allowed = bound.max_yaw_rate * dt + bound.yaw_slack
    if turned > allowed:
        return (f"turned {turned:.3f} rad in {dt:.3f} s (at most {bound.max_yaw_rate} rad/s + "
                f"{bound.yaw_slack} rad): {_fmt(previous)} -> {_fmt(pose)}")
    return None


def _fmt(pose: np.ndarray) -> str:
    return "(" + ", ".join(f"{v:.3f}" for v in pose) + ")"


class PoseGuard:
    """Checks a stream of poses against the last accepted one and counts what it rejects.

    A real relocation (the robot carried elsewhere, a simulation reset without a clock jump)
    is accepted as soon as the time since the last accepted pose could explain it, so the guard
    never locks out a consistent stream for longer than distance / MAX_BODY_SPEED.
    """

    def __init__(self, bound: PoseBound = PoseBound()) -> None:
        """Start with no reference: the first finite pose is accepted."""
        self.bound = bound
        self.rejected = 0  # all rejections since construction
        self.streak = 0  # rejections since the last accepted pose
        self.last_reason: str | None = None
        self._last: tuple[np.ndarray, float] | None = None

    def check(self, pose: np.ndarray, t: float) -> str | None:
        """Accept (None) or reject (the reason) the pose measured at `t` [s]."""
        pose = np.asarray(pose, dtype=float)
        reason = implausibility(pose, t, self._last, self.bound)
        if reason is None:
            self._last = (pose.copy(), float(t))
            self.streak = 0
            return None
        self.rejected += 1
        self.streak += 1
        self.last_reason = reason
        return reason

    def reset(self) -> None:
        """Forget the reference pose (the stored poses belong to another run)."""
        self._last = None
        self.streak = 0
