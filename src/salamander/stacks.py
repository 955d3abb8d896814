"""Pose stack and phase stack: ring buffers of the last T*/dt control steps, batched over robots.

Both are filled with the first sample on reset, so a fresh episode starts with zero pose change
and zero coverage, as the robot has not moved yet.
"""

import numpy as np

from salamander.constants import NUM_PHASES, STACK_LENGTH
from salamander.pose import pose_change, wrap_angle
from salamander.state import copy_arrays, restore_arrays


class RingStack:
    """(num, length, width) ring buffer; index 0 of `ordered()` is the earliest entry."""

    def __init__(self, num: int, width: int, length: int = STACK_LENGTH):
        self.data = np.zeros((num, length, width))
        self.head = np.zeros(num, dtype=np.int64)  # index of the newest entry
        self.length = length

    def reset(self, ids: np.ndarray, value: np.ndarray) -> None:
        """Fill the stacks of robots `ids` with `value` (len(ids), width)."""
        self.data[ids] = np.asarray(value)[:, None, :]
        self.head[ids] = 0

    def push(self, value: np.ndarray) -> None:
        """Append one entry per robot, dropping each robot's earliest."""
        self.head = (self.head + 1) % self.length
        self.data[np.arange(len(self.head)), self.head] = value

    def newest(self) -> np.ndarray:
        return self.data[np.arange(len(self.head)), self.head]

    def earliest(self) -> np.ndarray:
        return self.data[np.arange(len(self.head)), (self.head + 1) % self.length]

    def values(self) -> np.ndarray:
        """All entries, unordered (num, length, width): enough for order-free statistics."""
        return self.data

    def state_dict(self) -> dict[str, np.ndarray]:
        return copy_arrays(self, ("data", "head"))

    def load_state_dict(self, state: dict, where: str = "stack") -> None:
        restore_arrays(self, state, ("data", "head"), where)


class PoseStack(RingStack):
    """Planar poses (x, y, yaw); yaw is stored unwrapped so turns over the window add up."""

    def __init__(self, num: int, length: int = STACK_LENGTH):
        super().__init__(num, 3, length)

    def push(self, pose: np.ndarray) -> None:
        pose = np.array(pose, dtype=float)
        prev = self.newest()[:, 2]
        pose[:, 2] = prev + wrap_angle(pose[:, 2] - prev)
        super().push(pose)

    def change(self) -> np.ndarray:
        """(dx, dy, dpsi) of the newest pose in the body frame of the earliest (num, 3)."""
        return pose_change(self.earliest(), self.newest())


class PhaseStack(RingStack):
    """Phases of the five body parts."""

    def __init__(self, num: int, length: int = STACK_LENGTH):
        super().__init__(num, NUM_PHASES, length)
