"""The paper's end-to-end baseline: the policy outputs the 15 joint angles directly.

Actions map into the trajectory generator's bounds (a fair comparison, as in the paper); the
observation keeps the command and the pose change and replaces phases and coverage, which do not
apply, with the previous joint action, so that the policy knows where its servos are headed.
"""

import numpy as np

from salamander import symmetry
from salamander.constants import CTRL_DT, NUM_JOINTS, NUM_LEGS, STACK_LENGTH, TG_AMPLITUDE
from salamander.stacks import PoseStack
from salamander.state import copy_arrays, restore_arrays
from salamander.tg import joint_targets, rest_posture


class JointController:
    """Batched state of the end-to-end baseline (same interface as PhaseController)."""

    action_space = "joint"
    obs_dim = 6 + NUM_JOINTS
    action_dim = NUM_JOINTS
    observation_layout = (("command", 3), ("pose_change", 3), ("last_action", NUM_JOINTS))
    action_scale = TG_AMPLITUDE  # joint target = rest posture + scale * clip(a, -clip, clip)
    action_clip = 1.0
    has_phases = False
    rewards_coverage = False  # no phases, nothing to cover
    observation_matrix = staticmethod(symmetry.e2e_observation_matrix)
    action_matrix = staticmethod(symmetry.joint_matrix)

    def __init__(self, num: int, dt: float = CTRL_DT, stack_length: int = STACK_LENGTH):
        self.num = num
        self.dt = dt
        self.command = np.zeros((num, 3))
        self.action = np.zeros((num, NUM_JOINTS))
        self.prev_action = np.zeros((num, NUM_JOINTS))
        self.poses = PoseStack(num, stack_length)

    def reset(self, ids, phase, pose, command) -> None:
        """Start episodes in the TG posture of the sampled phases, as the phase methods do.

        The action that commands that posture is (TG(phase) - rest) / scale, inside [-1, 1]
        because the action bounds are the TG's: random initial joint angles within the TG
        bounds, so that no two episodes (and no two eval rollouts) start alike.
        """
        start = (joint_targets(np.asarray(phase, dtype=float)) - rest_posture()) / self.action_scale
        self.command[ids] = command
        self.action[ids] = np.clip(start, -self.action_clip, self.action_clip)
        self.prev_action[ids] = self.action[ids]
        self.poses.reset(ids, pose)

    def set_command(self, command: np.ndarray, ids: np.ndarray | None = None) -> None:
        """Switch the command of robots `ids` (all: None) in place."""
        self.command[slice(None) if ids is None else ids] = command

    def coverage(self) -> np.ndarray:
        return np.zeros((self.num, NUM_LEGS))

    def extra_reward_terms(self) -> dict[str, np.ndarray]:
        """The action-smoothing penalty -||a_t - a_{t-1}||^2 the paper adds to this baseline."""
        return {"smoothness": -self.smoothness()}

    def observe(self) -> np.ndarray:
        return np.concatenate([self.command, self.poses.change(), self.action], axis=1)

    def act(self, action: np.ndarray) -> np.ndarray:
        self.prev_action = self.action
        self.action = np.clip(np.asarray(action, dtype=float), -self.action_clip, self.action_clip)
        return rest_posture() + self.action_scale * self.action

    def record(self, pose: np.ndarray) -> None:
        self.poses.push(pose)

    def start_targets(self) -> np.ndarray:
        """Joint targets of the current actions (the posture an episode starts in)."""
        return rest_posture() + self.action_scale * self.action

    _ARRAYS = ("command", "action", "prev_action")

    def state_dict(self) -> dict:
        """Everything `act`, `record` and `observe` read: a restored controller goes on alike."""
        return {**copy_arrays(self, self._ARRAYS), "poses": self.poses.state_dict()}

    def load_state_dict(self, state: dict, where: str = "controller") -> None:
        restore_arrays(self, state, self._ARRAYS, where)
        self.poses.load_state_dict(state["poses"], f"{where}.poses")

    def smoothness(self) -> np.ndarray:
        """||a_t - a_{t-1}||^2, the action-smoothing term the paper adds to this baseline."""
        return np.sum((self.action - self.prev_action) ** 2, axis=1)
