"""The phase-based controller state shared by the training env and the policy node.

Holds, per robot, the command, the five phases and the pose and phase stacks; builds the 20-D
observation; turns a raw policy output into phase velocities, new phases and joint targets.
The policy node runs exactly this class with num = 1.
"""

import numpy as np

from salamander.constants import ACTION_DIM, CTRL_DT, NUM_LEGS, NUM_PHASES, OBS_DIM, STACK_LENGTH
from salamander.coverage import phase_coverage
from salamander.observation import observation
from salamander.phase import action_to_phase_velocity, integrate_phase
from salamander.stacks import PhaseStack, PoseStack
from salamander.tg import joint_targets


class PhaseController:
    """Batched phases, stacks and command of `num` robots."""

    obs_dim = OBS_DIM
    action_dim = ACTION_DIM

    def __init__(self, num: int, dt: float = CTRL_DT, stack_length: int = STACK_LENGTH):
        self.num = num
        self.dt = dt
        self.command = np.zeros((num, 3))
        self.phase = np.zeros((num, NUM_PHASES))
        self.omega = np.zeros((num, NUM_PHASES))
        self.poses = PoseStack(num, stack_length)
        self.phases = PhaseStack(num, stack_length)
        self._coverage = np.zeros((num, NUM_LEGS))

    def reset(self, ids: np.ndarray, phase: np.ndarray, pose: np.ndarray,
              command: np.ndarray) -> None:
        """Start episodes: phases, the pose the robot stands at, and the command."""
        self.phase[ids] = phase
        self.omega[ids] = 0.0
        self.command[ids] = command
        self.poses.reset(ids, pose)
        self.phases.reset(ids, phase)
        self._coverage[ids] = 0.0  # a stack filled with one phase covers nothing

    def coverage(self) -> np.ndarray:
        """Per-leg coverage (num, 4) of the phase stack (computed once per `record`)."""
        return self._coverage

    def observe(self) -> np.ndarray:
        return observation(self.command, self.poses.change(), self.phase, self.coverage())

    def act(self, action: np.ndarray) -> np.ndarray:
        """Raw policy output -> phase velocities -> integrated phases -> joint targets (num, 15).

        Under a STOP command (no translation, no turn) the phases hold still, whatever the policy says.
        """
        stop = np.all(self.command == 0.0, axis=1, keepdims=True)
        self.omega = np.where(stop, 0.0, action_to_phase_velocity(action))
        self.phase = integrate_phase(self.phase, self.omega, self.dt)
        return joint_targets(self.phase)

    def record(self, pose: np.ndarray) -> None:
        """Push the pose reached after the control period, and the phases that produced it."""
        self.poses.push(pose)
        self.phases.push(self.phase)
        self._coverage = phase_coverage(self.phases.values()[:, :, :NUM_LEGS].transpose(0, 2, 1))

    def rest_targets(self) -> np.ndarray:
        """Joint targets of the current phases (the posture an episode starts in)."""
        return joint_targets(self.phase)
