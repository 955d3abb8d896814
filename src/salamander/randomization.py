"""Domain randomisation: physics and sensing drawn per robot at every episode's reset.

The physics of config/robot.yaml is a guess made without the robot, so a policy meant for a real
floor trains (and can be evaluated) over ranges around it: the floor's friction, each body's mass,
the servos' kp and the joints' damping as scales of the robot YAML's values, a control latency
(the previous joint targets held for the first physics steps of a control period) and noise on
the girdle positions the controller measures. Each robot then needs its own MjModel; the values
are drawn from the env's own generator, in a fixed order, and kept with the env's state so that a
resumed run draws on bit for bit. With randomisation off (`env.randomization: null`) none of this
exists: no model copies and no extra draws.
"""

from collections.abc import Sequence
from dataclasses import dataclass

import mujoco
import numpy as np

from salamander.robot import Robot
from salamander.state import copy_arrays, restore_arrays

MAX_LATENCY_STEPS = 4
"""Ceiling on the control latency in physics steps: one TG tick (0.02 s) at the 5 ms timestep."""

MAX_POSE_NOISE_M = 0.01
"""Ceiling on the pose noise's std: 1 cm, ten times the worst motion-capture noise expected."""

_SCALES = ("friction_scale", "mass_scale", "kp_scale", "damping_scale")


@dataclass(frozen=True)
class RandomizationConfig:
    """`env.randomization` of a train preset: [low, high] ranges drawn uniformly per episode.

    The four scales multiply the robot YAML's ground friction, every body's mass and inertia
    (each body its own draw), the servos' kp (one draw for the 15) and the joints' damping (one
    draw for the 15). `latency_steps` is an integer range of physics steps; `pose_noise_m` the
    range of the std [m] of the Gaussian noise on each girdle coordinate, drawn anew every step.
    The defaults are the robot YAML's physics, exactly.
    """

    friction_scale: tuple[float, float] = (1.0, 1.0)
    mass_scale: tuple[float, float] = (1.0, 1.0)
    kp_scale: tuple[float, float] = (1.0, 1.0)
    damping_scale: tuple[float, float] = (1.0, 1.0)
    latency_steps: tuple[int, int] = (0, 0)
    pose_noise_m: tuple[float, float] = (0.0, 0.0)

    def validate(self):
        for key in (*_SCALES, "latency_steps", "pose_noise_m"):
            value = getattr(self, key)
            if len(value) != 2:
                yield key, f"must be a range [low, high], got {list(value)}"
            elif value[1] < value[0]:
                yield key, f"high must be >= low, got {list(value)}"
        for key in _SCALES:
            if min(getattr(self, key), default=1.0) <= 0:
                yield key, f"must be > 0, got {list(getattr(self, key))}"
        if not all(0 <= v <= MAX_LATENCY_STEPS for v in self.latency_steps):
            yield "latency_steps", (f"must lie in 0..{MAX_LATENCY_STEPS} (one TG tick of 5 ms physics "
                                    f"steps), got {list(self.latency_steps)}")
        if not all(0 <= v <= MAX_POSE_NOISE_M for v in self.pose_noise_m):
            yield "pose_noise_m", f"must lie in [0, {MAX_POSE_NOISE_M:g}] m, got {list(self.pose_noise_m)}"


class Randomizer:
    """The drawn values of every robot, set into that robot's own model (`models[i]`)."""

    _ARRAYS = ("friction", "mass", "kp", "damping", "latency", "noise_std")

    def __init__(self, cfg: RandomizationConfig, robot: Robot, models: Sequence[mujoco.MjModel],
                 rng: np.random.Generator, n_substeps: int):
        if cfg.latency_steps[1] >= n_substeps:
            raise ValueError(f"latency_steps {list(cfg.latency_steps)} must stay below the control "
                             f"period's {n_substeps} physics steps")
        self.cfg, self.robot, self.models, self.rng = cfg, robot, list(models), rng
        base = robot.model
        self._friction0 = float(base.geom_friction[robot.floor_geom, 0])
        self._mass0, self._inertia0 = base.body_mass.copy(), base.body_inertia.copy()
        self._kp0 = base.actuator_gainprm[:, 0].copy()
        self._damping0 = base.dof_damping[robot.qvel_adr].copy()
        self._scratch = mujoco.MjData(base)  # mj_setConst's work space
        num = len(self.models)
        self.friction = np.ones(num)
        self.mass = np.ones((num, base.nbody))  # body 0, the world, keeps scale 1
        self.kp = np.ones(num)
        self.damping = np.ones(num)
        self.latency = np.zeros(num, dtype=np.int64)
        self.noise_std = np.zeros(num)

    def draw(self, ids: np.ndarray) -> None:
        """New values for robots `ids`, in this fixed order, set into their models."""
        ids, c, rng = np.asarray(ids), self.cfg, self.rng
        k = len(ids)
        self.friction[ids] = rng.uniform(*c.friction_scale, size=k)
        self.mass[ids, 1:] = rng.uniform(*c.mass_scale, size=(k, self.mass.shape[1] - 1))
        self.kp[ids] = rng.uniform(*c.kp_scale, size=k)
        self.damping[ids] = rng.uniform(*c.damping_scale, size=k)
        self.latency[ids] = rng.integers(c.latency_steps[0], c.latency_steps[1] + 1, size=k)
        self.noise_std[ids] = rng.uniform(*c.pose_noise_m, size=k)
        for i in ids:
            self._apply(int(i))

    def _apply(self, i: int) -> None:
        """Robot `i`'s drawn values into its model, and the constants MuJoCo derives from masses
        (subtree masses, the solver's inverse weights) recomputed.
        """
        m = self.models[i]
        m.geom_friction[self.robot.floor_geom, 0] = self._friction0 * self.friction[i]
        m.body_mass[:] = self._mass0 * self.mass[i]
        m.body_inertia[:] = self._inertia0 * self.mass[i][:, None]
        m.actuator_gainprm[:, 0] = self._kp0 * self.kp[i]
        m.actuator_biasprm[:, 1] = -self._kp0 * self.kp[i]
        m.dof_damping[self.robot.qvel_adr] = self._damping0 * self.damping[i]
        mujoco.mj_setConst(m, self._scratch)

    def measured(self, front: np.ndarray, hind: np.ndarray, ids: np.ndarray | None = None
                 ) -> tuple[np.ndarray, np.ndarray]:
        """The girdle positions the controller measures: `front`, `hind` (k, 3) of robots `ids`
        (all where None) with each robot's noise; no draw where the range is [0, 0].
        """
        if self.cfg.pose_noise_m[1] == 0:
            return front, hind
        std = self.noise_std if ids is None else self.noise_std[np.asarray(ids)]
        noise = self.rng.standard_normal((len(std), 2, 3)) * std[:, None, None]
        return front + noise[:, 0], hind + noise[:, 1]

    def state_dict(self) -> dict:
        """Every robot's drawn values; the random generator's state is its owner's to save."""
        return copy_arrays(self, self._ARRAYS)

    def load_state_dict(self, state: dict, where: str = "randomization") -> None:
        """Restore the drawn values and set them into every model again."""
        restore_arrays(self, state, self._ARRAYS, where)
        for i in range(len(self.models)):
            self._apply(i)
