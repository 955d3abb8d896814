"""The deployed trajectory generator's mode machine: STAND -> WALK <-> HOLD.

Training integrates phases once per 0.1 s control period; on the robot the TG node runs this on
its own faster timer, so each policy output is spread over several small steps and the phase
after every full control period is the one training would have produced. Each step integrates
the time that really elapsed on the node clock (at most one control period): a late or skipped
timer tick under CPU load then delays the targets a little instead of slowing the whole gait
down against the physics, which the policy never saw in training.

Safety: stale phase velocities ramp to zero (the robot slows and holds instead of stopping
mid-stride at full speed or walking on with an old command), and every target goes through
`limit_targets`.
"""

from dataclasses import dataclass
from enum import IntEnum

import numpy as np

from salamander.constants import CTRL_DT, NUM_PHASES, OMEGA_MAX
from salamander.phase import integrate_phase
from salamander.target_limits import limit_targets
from salamander.tg import joint_targets, rest_posture


class Mode(IntEnum):
    """Same numbers as salamander_msgs/msg/PhaseState MODE_*."""

    STAND = 0  # rest posture, phases frozen: before the first phase velocity
    WALK = 1  # phases integrate fresh, non-zero phase velocities
    HOLD = 2  # velocities stale (ramping to zero) or commanded zero: phases hold


@dataclass(frozen=True)
class TgSettings:
    """Everything the generator needs; the node fills it from parameters and robot.yaml."""

    period: float
    velocity_timeout: float
    ramp_time: float
    initial_phase: tuple[float, ...]
    lower: np.ndarray
    upper: np.ndarray
    max_rate: float

    def __post_init__(self) -> None:
        """Refuse settings that would disable the watchdog or the limits."""
        if self.period <= 0 or self.velocity_timeout <= 0 or self.ramp_time <= 0:
            raise ValueError("period, velocity_timeout and ramp_time must be > 0")
        if self.max_rate <= 0:
            raise ValueError("max_rate must be > 0")
        if len(self.initial_phase) != NUM_PHASES or not np.all(np.isfinite(self.initial_phase)):
            raise ValueError(f"initial_phase needs {NUM_PHASES} finite values")


class PhaseGenerator:
    """Phases, velocities and limited joint targets of one robot, advanced by `step(now)`."""

    def __init__(self, settings: TgSettings):
        self.s = settings
        self.mode = Mode.STAND
        self.phase = integrate_phase(np.asarray(settings.initial_phase, dtype=float), 0.0, 0.0)  # wrap
        self.omega = np.zeros(NUM_PHASES)
        self.targets = rest_posture()
        self._commanded: np.ndarray | None = None
        self._received = -np.inf
        self._last_step: float | None = None

    def command(self, omega: np.ndarray, now: float) -> str | None:
        """Take new phase velocities received at `now`; the reason if they are unusable."""
        omega = np.asarray(omega, dtype=float)
        if omega.shape != (NUM_PHASES,):
            return f"expected {NUM_PHASES} phase velocities, got shape {omega.shape}"
        if not np.all(np.isfinite(omega)):
            return f"phase velocities not finite: {omega.tolist()}"
        self._commanded = np.clip(omega, -OMEGA_MAX, OMEGA_MAX)
        self._received = now
        return None

    def step(self, now: float) -> Mode:
        """Advance to time `now` (one timer tick); returns the new mode.

        The step integrates the elapsed time, clipped to [0, max(period, CTRL_DT)]: the first
        tick counts one period, a clock that jumped back counts zero, a stall at most one
        control period (no phase jump after a pause).
        """
        s = self.s
        dt = s.period if self._last_step is None else now - self._last_step
        dt = min(max(dt, 0.0), max(s.period, CTRL_DT))
        self._last_step = now
        if now < self._received:  # clock jumped back (sim restarted): restart the timeout
            self._received = now
        if self._commanded is None:
            goal = rest_posture()
        else:
            if now - self._received <= s.velocity_timeout:
                self.omega = self._commanded.copy()
                self.mode = Mode.WALK if np.any(self.omega != 0.0) else Mode.HOLD
            else:
                decay = OMEGA_MAX * dt / s.ramp_time
                self.omega = np.sign(self.omega) * np.maximum(np.abs(self.omega) - decay, 0.0)
                self.mode = Mode.HOLD
            self.phase = integrate_phase(self.phase, self.omega, dt)
            goal = joint_targets(self.phase)
        self.targets = limit_targets(goal, self.targets, s.lower, s.upper, s.max_rate * dt)
        return self.mode
