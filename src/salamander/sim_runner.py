"""The sim node's physics: one training robot (BatchSim, num = 1) advanced in fixed slices.

The node only decides when to step; the model, its config/robot.yaml parameters, the substep
count and the girdle read-out are the training env's, so a policy meets the same physics here.
`RealTimePacer` turns wall-clock time into a count of due slices, so sim time tracks
real_time_factor x wall time even when timer callbacks come late.
"""

import math
from collections.abc import Sequence

import numpy as np

from salamander.constants import JOINT_NAMES, RESET_HEIGHT, SETTLE_TIME
from salamander.robot import Robot, RobotConfig
from salamander.sim import BatchSim
from salamander.tg import rest_posture

_INDEX = {name: i for i, name in enumerate(JOINT_NAMES)}


class SimRunner:
    """One robot standing settled in the rest posture at the origin, then stepped by slices."""

    def __init__(self, config: RobotConfig, slice_dt: float):
        self.robot = Robot(config)
        self.slice_dt = slice_dt
        self.sim = BatchSim(self.robot, 1, self.robot.n_substeps(slice_dt))
        self.targets = rest_posture()
        settle = round(SETTLE_TIME / self.robot.model.opt.timestep)
        self.sim.reset(np.array([0]), self.targets[None], RESET_HEIGHT, settle)
        self.slices = 0

    @property
    def time(self) -> float:
        """Sim time [s] since the settled start (a count of slices: no float drift)."""
        return self.slices * self.slice_dt

    def set_targets(self, names: Sequence[str], positions: Sequence[float]) -> str | None:
        """Take targets for the named joints (a subset is fine); the reason if refused."""
        if len(names) != len(positions):
            return f"{len(names)} names but {len(positions)} positions"
        unknown = [n for n in names if n not in _INDEX]
        if unknown:
            return f"unknown joint names {unknown} (known: {list(JOINT_NAMES)})"
        if not all(math.isfinite(p) for p in positions):
            return "positions not finite"
        for name, p in zip(names, positions, strict=True):
            self.targets[_INDEX[name]] = p
        return None

    def step(self) -> None:
        """Hold the current targets for one slice."""
        self.sim.step(self.targets[None])
        self.slices += 1

    def girdles(self) -> tuple[np.ndarray, np.ndarray]:
        """World positions (3,) of the front and hind girdle origins (the mocap markers)."""
        return self.sim.front[0].copy(), self.sim.hind[0].copy()

    def joint_state(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Joint positions [rad], velocities [rad/s] and actuator torques [N m], JOINT_NAMES order."""
        d = self.sim.data[0]
        return (d.qpos[self.robot.qpos_adr].copy(), d.qvel[self.robot.qvel_adr].copy(),
                d.actuator_force[self.robot.actuator_ids].copy())

    def close(self) -> None:
        self.sim.close()


class RealTimePacer:
    """Slices due at wall time t so that sim time = real_time_factor x (t - start)."""

    def __init__(self, real_time_factor: float, slice_dt: float, max_burst: int = 10):
        if real_time_factor <= 0 or slice_dt <= 0 or max_burst < 1:
            raise ValueError("real_time_factor and slice_dt must be > 0, max_burst >= 1")
        self.rtf, self.slice_dt, self.max_burst = real_time_factor, slice_dt, max_burst
        self._start: float | None = None
        self.issued = 0
        self.dropped = 0

    def due(self, wall_now: float) -> int:
        """Slices to step now; beyond `max_burst` the backlog is dropped (counted in `dropped`).

        Dropping bounds the burst after a stall (a long pause would otherwise replay seconds
        of physics without any joint target update); the sim then runs behind real time.
        """
        if self._start is None:
            self._start = wall_now
        owed = math.floor((wall_now - self._start) * self.rtf / self.slice_dt + 1e-9) - self.issued
        if owed > self.max_burst:
            self.dropped += owed - self.max_burst
            self.issued += owed - self.max_burst
            owed = self.max_burst
        owed = max(owed, 0)
        self.issued += owed
        return owed
