"""The phase-based controller state shared by the training env and the policy node.

Holds, per robot, the command, the five phases and the pose and phase stacks; builds the 20-D
observation; turns a raw policy output into phase velocities, new phases and joint targets.
The policy node runs exactly this class with num = 1.

A controller class owns everything that depends on its action space: the observation layout,
the action map, the symmetry representations, whether the coverage reward applies and what a
policy file must declare. `salamander.controllers.controller_class` picks one by name.
"""

import numpy as np

from salamander import symmetry
from salamander.constants import (
    ACTION_DIM,
    CTRL_DT,
    NUM_LEGS,
    NUM_PHASES,
    OBS_DIM,
    OBS_LAYOUT,
    OMEGA_MAX,
    STACK_LENGTH,
)
from salamander.coverage import phase_coverage
from salamander.observation import observation
from salamander.phase import action_to_phase_velocity, integrate_phase
from salamander.stacks import PhaseStack, PoseStack
from salamander.state import copy_arrays, restore_arrays
from salamander.tg import joint_targets


class PhaseController:
    """Batched phases, stacks and command of `num` robots."""

    action_space = "phase"
    obs_dim = OBS_DIM
    action_dim = ACTION_DIM
    observation_layout = OBS_LAYOUT
    action_scale = OMEGA_MAX  # omega = clip(scale * a, -clip, clip)
    action_clip = OMEGA_MAX
    has_phases = True
    rewards_coverage = True
    observation_matrix = staticmethod(symmetry.observation_matrix)
    action_matrix = staticmethod(symmetry.action_matrix)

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

    def set_command(self, command: np.ndarray, ids: np.ndarray | None = None) -> None:
        """Switch the command of robots `ids` (all: None) in place: phases and stacks carry on."""
        self.command[slice(None) if ids is None else ids] = command

    def set_phase(self, phase: np.ndarray, ids: np.ndarray | None = None) -> None:
        """Phases measured elsewhere (the TG node's), replacing the integrated ones."""
        self.phase[slice(None) if ids is None else ids] = phase

    def coverage(self) -> np.ndarray:
        """Per-leg coverage (num, 4) of the phase stack (computed once per `record`)."""
        return self._coverage

    def extra_reward_terms(self) -> dict[str, np.ndarray]:
        """Terms beyond the paper's six that this action space adds (none)."""
        return {}

    def observe(self) -> np.ndarray:
        return observation(self.command, self.poses.change(), self.phase, self.coverage())

    def phase_velocity(self, action: np.ndarray) -> np.ndarray:
        """Raw policy output -> the phase velocities (num, 5) to apply, kept in `omega`.

        Under a STOP command (no translation, no turn) the phases hold still, whatever the policy
        says. The policy node stops here: its TG node integrates them.
        """
        stop = np.all(self.command == 0.0, axis=1, keepdims=True)
        self.omega = np.where(stop, 0.0, action_to_phase_velocity(action, self.action_scale,
                                                                   self.action_clip))
        return self.omega

    def act(self, action: np.ndarray) -> np.ndarray:
        """Raw policy output -> phase velocities -> integrated phases -> joint targets (num, 15)."""
        self.phase = integrate_phase(self.phase, self.phase_velocity(action), self.dt)
        return joint_targets(self.phase)

    def record(self, pose: np.ndarray) -> None:
        """Push the pose reached after the control period, and the phases that produced it."""
        self.poses.push(pose)
        self.phases.push(self.phase)
        self._coverage = phase_coverage(self.phases.values()[:, :, :NUM_LEGS].transpose(0, 2, 1))

    def start_targets(self) -> np.ndarray:
        """Joint targets of the current phases (the posture an episode starts in)."""
        return joint_targets(self.phase)

    _ARRAYS = ("command", "phase", "omega", "_coverage")

    def state_dict(self) -> dict:
        """Everything `act`, `record` and `observe` read: a restored controller goes on alike."""
        return {**copy_arrays(self, self._ARRAYS), "poses": self.poses.state_dict(),
                "phases": self.phases.state_dict()}

    def load_state_dict(self, state: dict, where: str = "controller") -> None:
        restore_arrays(self, state, self._ARRAYS, where)
        self.poses.load_state_dict(state["poses"], f"{where}.poses")
        self.phases.load_state_dict(state["phases"], f"{where}.phases")
