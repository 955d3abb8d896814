"""The policy node's loop without ROS: latest inputs in, phase velocities out, once per period.

It holds the one PhaseController (num = 1) that training uses, and feeds it what the robot
measured instead of what it predicted: before each observation the phases come from the TG's
`phase_state` and the pose from `body_pose`, pushed with `record` exactly as the training env
pushes them after each physics period. What training never had to handle is decided here:
no command yet, stale inputs, a clock that jumps back, a command switch.
"""

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from salamander.constants import NUM_PHASES
from salamander.controller import PhaseController
from salamander.gaits import is_stop
from salamander.pose_guard import PoseGuard
from salamander.resources import data_path

ZERO = np.zeros(NUM_PHASES)
DEFAULT_POLICY = data_path("policies", "default")
"""The repository's shipped policy (docs/INTERFACES.md), used unless a node is told otherwise."""


@dataclass(frozen=True)
class Tick:
    """One control period's outcome; `omega` None means publish nothing (no command yet)."""

    omega: np.ndarray | None
    status: str  # "standby", "walk", "stop" or "stale"
    note: str | None = None  # a transition worth one log line


class PolicyRunner:
    """Command, latest pose and phases, and the controller stacks of one robot."""

    def __init__(self, policy: Callable[[np.ndarray], np.ndarray], pose_timeout: float,
                 reset_on_command: bool = True):
        if pose_timeout <= 0:
            raise ValueError(f"pose_timeout must be > 0, got {pose_timeout}")
        self.policy = policy
        self.pose_timeout = pose_timeout
        self.reset_on_command = reset_on_command
        self.controller = PhaseController(1)
        self.pose_guard = PoseGuard()
        self.command: np.ndarray | None = None
        self._pose: tuple[np.ndarray, float] | None = None
        self._phase: tuple[np.ndarray, float] | None = None
        self._needs_reset = True
        self._stale = False
        self._last_tick: float | None = None

    def set_command(self, command: np.ndarray) -> None:
        """A validated command vector; a different one starts fresh stacks (see `tick`)."""
        command = np.asarray(command, dtype=float)
        if self.command is None or not np.array_equal(command, self.command):
            self._needs_reset = self._needs_reset or self.reset_on_command
        self.command = command
        self.controller.set_command(command[None])

    def on_pose(self, pose: np.ndarray, now: float, measured_at: float | None = None) -> str | None:
        """Planar body pose (x, y, yaw) received at `now`; returns why it was rejected, or None.

        A non-finite pose or one farther from the last accepted pose than the robot can move
        (salamander.pose_guard) is dropped: the last good pose ages, and once it is older than
        the timeout `tick` treats the inputs as stale, exactly as when no pose comes at all.
        `measured_at` (the message stamp) times the motion bound when given: receive times
        carry the transport's jitter, and two poses delivered in one burst after a stall would
        look like a walk in no time at all. Freshness is always judged by `now`.
        """
        pose = np.asarray(pose, dtype=float)
        reason = self.pose_guard.check(pose, now if measured_at is None else measured_at)
        if reason is None:
            self._pose = (pose, now)
        return reason

    def on_phase(self, phase: np.ndarray, now: float) -> None:
        """The TG's current phases received at `now`."""
        self._phase = (np.asarray(phase, dtype=float), now)

    def _fresh(self, sample: tuple[np.ndarray, float] | None, now: float) -> bool:
        return sample is not None and now - sample[1] <= self.pose_timeout

    @staticmethod
    def _age(sample: tuple[np.ndarray, float] | None, now: float) -> str:
        return "never received" if sample is None else f"{now - sample[1]:.2f} s old"

    def _pose_age(self, now: float) -> str:
        """The pose's age, and what the guard rejected since the last good pose."""
        age = self._age(self._pose, now)
        guard = self.pose_guard
        if guard.streak:
            age += f", {guard.streak} rejected since, last: {guard.last_reason}"
        return age

    def tick(self, now: float) -> Tick:
        """One control period at time `now`.

        Fresh stacks (filled with the current pose and phases, zero pose change and coverage,
        as at the start of a training episode) after: the first command, a command switch,
        inputs that were stale, and a clock that jumped back (a restarted simulation: the
        stored poses belong to another run and are dropped).
        """
        notes: list[str] = []
        if self._last_tick is not None and now < self._last_tick:
            self._pose = self._phase = None
            self.pose_guard.reset()
            self._needs_reset = True
            notes.append(f"clock jumped back from {self._last_tick:.3f} s to {now:.3f} s: stacks reset")
        self._last_tick = now
        if self.command is None:
            return Tick(None, "standby", _join(notes))
        if not (self._fresh(self._pose, now) and self._fresh(self._phase, now)):
            if not self._stale:
                notes.append(f"stale inputs (body_pose {self._pose_age(now)}, phase_state "
                             f"{self._age(self._phase, now)}; timeout {self.pose_timeout} s): "
                             "publishing zero phase velocities")
            self._stale = True
            self._needs_reset = True
            return Tick(ZERO.copy(), "stale", _join(notes))
        if self._stale:
            self._stale = False
            notes.append("body_pose and phase_state fresh again: stacks reset, resuming")
        pose, phase = self._pose[0], self._phase[0]
        c = self.controller
        if self._needs_reset:
            c.reset(np.array([0]), phase[None], pose[None], self.command[None])
            self._needs_reset = False
        else:
            c.set_phase(phase[None])
            c.record(pose[None])
        omega = c.phase_velocity(self.policy(c.observe()))  # the TG node integrates them
        return Tick(omega[0].copy(), "stop" if is_stop(self.command) else "walk", _join(notes))


def _join(notes: list[str]) -> str | None:
    return "; ".join(notes) if notes else None
