"""The robot's body for hardware-graph tests: MuJoCo joints driven by the emulated servo shafts.

On the robot the servo shafts move the body and the cameras see the girdle markers. Here the
emulated servos' present positions (dynamixel_bus.py) become the joint targets of the training
model (salamander.sim_runner.SimRunner: position actuators, config/robot.yaml physics), stepped
at wall-clock rate, and its girdle origins in millimetres are the markers that the emulated QTM
server (qtm_server.py) streams. With the real nodes in between, the loop closes:
QTM -> mocap_node -> policy_node -> tg_node -> dynamixel_node -> servos -> body -> QTM.

Ticks become joint angles here with the servo's own numbers (2048 = mid-position, 4096 per turn)
and the mounting (servo ID, direction, zero offset), not with the driver's conversion, so a sign
or offset bug in the driver moves this body wrongly instead of cancelling out. Not modelled:
torque off (the joints keep their last targets) and load on the servos (they move as commanded).

Test-only: the nodes never import this.
"""

from __future__ import annotations

import math
import threading
import time
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from emulators.dynamixel_bus import GOAL_POSITION, EmulatedBus
from salamander.constants import JOINT_NAMES
from salamander.pose import body_pose_from_girdles
from salamander.robot import load_robot_config
from salamander.sim_runner import RealTimePacer, SimRunner

RAD_PER_TICK = 2.0 * math.pi / 4096
MID_TICK = 2048


@dataclass(frozen=True)
class Mount:
    """How one joint's servo is built in: its ID, turning sense and where the joint's zero is."""

    servo_id: int
    direction: int = 1
    zero_offset_ticks: int = 0

    def angle(self, ticks: float) -> float:
        """Joint angle [rad] when the shaft is at `ticks`."""
        return self.direction * (ticks - MID_TICK - self.zero_offset_ticks) * RAD_PER_TICK

    def ticks(self, angle: float) -> int:
        """Shaft position for a joint angle (to place the servos before power-on)."""
        return int(round(MID_TICK + self.zero_offset_ticks + self.direction * angle / RAD_PER_TICK))


@dataclass(frozen=True)
class Sample:
    """One step of the world: wall and sim time, body pose, goal and present joint angles [rad]."""

    wall: float
    sim: float
    pose: np.ndarray  # x [m], y [m], yaw [rad]
    goal: np.ndarray
    present: np.ndarray
    torque: bool


class SimWorld:
    """One robot settled in the rest posture at the origin, following the servos in a thread."""

    def __init__(self, bus: EmulatedBus, mounts: Sequence[Mount], slice_dt: float = 0.01,
                 period: float = 0.005) -> None:  # fmt: skip
        """Build the model; `start` begins stepping. `period`: how often the servos are read."""
        if len(mounts) != len(JOINT_NAMES):
            raise ValueError(f"need {len(JOINT_NAMES)} mounts, got {len(mounts)}")
        self.bus = bus
        self.mounts = list(mounts)
        self.period = period
        self.runner = SimRunner(load_robot_config(), slice_dt)
        self.pacer = RealTimePacer(1.0, slice_dt)
        self.samples: list[Sample] = []
        self._lock = threading.Lock()
        self._girdles_mm = self._read_girdles()
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._run, name="sim-world", daemon=True)

    def __enter__(self) -> SimWorld:
        """Start stepping."""
        self._thread.start()
        return self

    def __exit__(self, *exc: object) -> None:
        """Stop stepping and free the model."""
        self._stop.set()
        self._thread.join(timeout=2.0)
        self.runner.close()

    def markers(self, _frame: int = 0) -> dict[str, tuple[float, float, float]]:
        """QTM frame script: the girdle origins [mm] under the model's body names."""
        with self._lock:
            front, hind = self._girdles_mm
        return {"front_girdle": tuple(front), "hind_girdle": tuple(hind)}

    def pose(self) -> np.ndarray:
        """Planar body pose (x, y, yaw) now, as the mocap would compute it."""
        with self._lock:
            front, hind = self._girdles_mm
        return body_pose_from_girdles(front * 1e-3, hind * 1e-3)

    def _read_girdles(self) -> tuple[np.ndarray, np.ndarray]:
        front, hind = self.runner.girdles()
        return front * 1e3, hind * 1e3

    def _run(self) -> None:
        names = list(JOINT_NAMES)
        while not self._stop.wait(self.period):
            with self.bus.lock:
                servos = [self.bus.servos[m.servo_id] for m in self.mounts]
                now = time.monotonic()
                for servo in servos:  # the shaft moves between packets too, not only on a read
                    servo.advance(now)
                present = np.array([m.angle(s.position) for m, s in zip(self.mounts, servos, strict=True)])
                goal = np.array([m.angle(s.get(GOAL_POSITION, 4, signed=True))
                                 for m, s in zip(self.mounts, servos, strict=True)])  # fmt: skip
                torque = all(s.torque for s in servos)
            self.runner.set_targets(names, present.tolist())
            for _ in range(self.pacer.due(time.monotonic())):
                self.runner.step()
            girdles = self._read_girdles()
            with self._lock:
                self._girdles_mm = girdles
            pose = body_pose_from_girdles(girdles[0] * 1e-3, girdles[1] * 1e-3)
            self.samples.append(Sample(time.monotonic(), self.runner.time, pose, goal, present, torque))
