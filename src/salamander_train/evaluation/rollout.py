"""Batched deterministic rollouts of a policy, recorded every control step.

Evaluation and the figures need the same thing: robots with given commands, reset exactly as in
training (uniform random phases, settled rest posture), driven by the deterministic policy, with
body pose, phases, phase velocities and reward recorded. They run inside SalamanderEnv itself,
one env slot per (command, episode), so the reset, the controller, the TG, the pose stack and the
reward are the training code and not a copy of it. The episode length is one step longer than
the rollout, so the env's automatic reset never fires. An optional `observe(env)` sees the env
after the reset and after every step (what `render` draws frames from).
"""

import sys
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np
import torch
from tqdm import tqdm

from salamander.constants import CTRL_DT
from salamander.controllers import CONTROLLERS
from salamander.env import EnvConfig, SalamanderEnv
from salamander.gaits import CUSTOM_GAIT, command_vector, gait
from salamander.policy_io import Policy
from salamander.pose import body_pose_from_girdles
from salamander.randomization import RandomizationConfig
from salamander.reward import TERMS
from salamander.robot import RobotConfig

THREADS = 2

MEMORY_BUDGET_BYTES = 8 * 2**30
"""What one command's rollouts may hold in memory (8 GiB): a flag combination that needs more
(e.g. 1000 episodes x 22 gaits x 3600 s) is refused with the estimate before it starts."""

ROBOT_PHYSICS_BYTES = 2**20
"""Memory of one robot's MuJoCo data, rounded up (about 0.5 MB measured)."""


def rollout_bytes(robots: int, steps: int) -> int:
    """About the memory that `robots` rollouts of `steps` control steps hold: each robot's MuJoCo
    data and the arrays of `Rollouts` (float64 pose, phase, omega, reward, command and reward
    terms with the smoothness term, float32 observations of the widest policy input).
    """
    obs_width = max(c.obs_dim for c in CONTROLLERS.values())
    float64s = 3 + 5 + 5 + 1 + 3 + len(TERMS) + 1  # pose, phase, omega, reward, command, terms
    return robots * (ROBOT_PHYSICS_BYTES + (steps + 1) * (8 * float64s + 4 * obs_width))


def memory_problem(needed: int, what: str) -> str | None:
    """Why `needed` bytes for `what` exceed the budget (None where they fit), with the estimate."""
    if needed <= MEMORY_BUDGET_BYTES:
        return None
    return (f"{what} would hold about {needed / 2**30:.1f} GiB, over the "
            f"{MEMORY_BUDGET_BYTES / 2**30:g} GiB budget; ask for fewer rollouts or seconds")


@dataclass(frozen=True)
class Command:
    """A repertoire gait (1..22) or a custom command (gait 0): heading psi* (None = none), turn."""

    gait: int
    heading: float | None
    turn: int

    @classmethod
    def from_gait(cls, number: int) -> "Command":
        g = gait(number)
        return cls(number, g.heading, g.turn)

    @classmethod
    def custom(cls, heading: float | None, turn: int) -> "Command":
        command_vector(heading, turn)  # validates turn and heading
        return cls(CUSTOM_GAIT, heading, turn)

    @property
    def name(self) -> str:
        return gait(self.gait).name if self.gait != CUSTOM_GAIT else "custom"

    @property
    def category(self) -> str:
        return gait(self.gait).category if self.gait != CUSTOM_GAIT else "custom"

    @property
    def vector(self) -> np.ndarray:
        return command_vector(self.heading, self.turn)

    @property
    def translates(self) -> bool:
        return self.heading is not None


CommandLike = Command | int | tuple[float | None, int]
"""A Command, a repertoire gait number, or a custom (heading or None, turn) pair."""

Observer = Callable[[SalamanderEnv], None]
"""Called with the env after the reset and after each control step; must not change it."""


def as_command(c: CommandLike) -> Command:
    """Normalise a command given as a Command, a gait number or a (heading, turn) pair."""
    if isinstance(c, Command):
        return c
    if isinstance(c, tuple):
        return Command.custom(*c)
    return Command.from_gait(int(c))


@dataclass
class Rollouts:
    """Recorded rollouts of N robots over T control steps (robot i ran commands[i])."""

    commands: list[Command]  # per robot, at the start
    episodes: int  # consecutive robots per distinct command
    dt: float
    pose: np.ndarray  # (N, T+1, 3) body x, y, yaw (yaw wrapped, as measured); index 0 = start
    phase: np.ndarray | None  # (N, T+1, 5) phases; None for a joint-space policy
    omega: np.ndarray | None  # (N, T, 5) applied phase velocities [rad/s]
    reward: np.ndarray  # (N, T) the env's reward of each step
    command: np.ndarray  # (N, T, 3) command vector in force during each step
    obs: np.ndarray | None = None  # (N, T, obs_dim) float32 policy input at each step
    reward_terms: dict[str, np.ndarray] | None = None  # per term (N, T), weighted: they sum to reward

    @property
    def steps(self) -> int:
        return self.reward.shape[1]

    @property
    def duration(self) -> float:
        return self.steps * self.dt

    def groups(self) -> list[tuple[Command, slice]]:
        """(command, robot slice) for each distinct command, in the order given."""
        n = len(self.commands) // self.episodes
        return [(self.commands[k * self.episodes], slice(k * self.episodes, (k + 1) * self.episodes))
                for k in range(n)]


def steps_for(duration: float, dt: float = CTRL_DT) -> int:
    """Control steps in `duration` seconds (at least one)."""
    if not np.isfinite(duration) or duration <= 0:
        raise ValueError(f"duration must be a positive number of seconds, got {duration}")
    return max(1, round(duration / dt))


def _set_commands(env: SalamanderEnv, commands: Sequence[Command]) -> None:
    """Switch commands in place: phases, stacks and physics carry on (no reset)."""
    env.controller.set_command(np.stack([c.vector for c in commands]))
    env.gait[:] = [c.gait for c in commands]


def _simulate(policy: Policy, commands: list[Command], episodes: int, steps: int, seed: int,
              switches: dict[int, list[Command]], progress: bool = False,
              observe: Observer | None = None, robot_cfg: RobotConfig | None = None,
              randomization: RandomizationConfig | None = None) -> Rollouts:
    n = len(commands)
    cfg = EnvConfig(num_envs=n, threads=THREADS, episode_steps=steps + 1, action_space=policy.action_space,
                    randomization=randomization)
    # The reset draws phases, then commands that _set_commands replaces before the first step, then
    # the randomised physics where there is any.
    env = SalamanderEnv(cfg, robot_cfg, seed=seed)
    phased = env.controller.has_phases
    pose = np.empty((n, steps + 1, 3))
    phase = np.empty((n, steps + 1, env.num_actions)) if phased else None
    omega = np.empty((n, steps, env.num_actions)) if phased else None
    reward = np.empty((n, steps))
    command = np.empty((n, steps, 3))
    observed = np.empty((n, steps, env.controller.obs_dim), dtype=np.float32)
    terms: dict[str, np.ndarray] = {}
    try:
        _set_commands(env, commands)
        pose[:, 0] = body_pose_from_girdles(env.sim.front, env.sim.hind)
        if phased:
            phase[:, 0] = env.controller.phase
        if observe is not None:
            observe(env)
        # disable=None: a bar only on a terminal, so logs of scripted runs stay clean.
        for t in tqdm(range(steps), desc="rollout", unit="step", file=sys.stderr,
                      disable=None if progress else True, leave=False):
            if t in switches:
                _set_commands(env, switches[t])
            obs = env.get_observations()["policy"].numpy()
            observed[:, t] = obs
            command[:, t] = env.controller.command
            _, rew, _, _ = env.step(torch.as_tensor(policy(obs), dtype=torch.float32))
            pose[:, t + 1] = body_pose_from_girdles(env.sim.front, env.sim.hind)
            reward[:, t] = rew.numpy()
            for name, value in env.weighted_terms.items():
                terms.setdefault(name, np.empty((n, steps)))[:, t] = value
            if phased:
                phase[:, t + 1] = env.controller.phase
                omega[:, t] = env.controller.omega
            if observe is not None:
                observe(env)
    finally:
        env.close()
    return Rollouts(list(commands), episodes, env.controller.dt, pose, phase, omega, reward, command,
                    observed, terms)


def rollout(policy: Policy, commands: Sequence[CommandLike], episodes: int, duration: float,
            seed: int = 0, progress: bool = False, observe: Observer | None = None,
            robot_cfg: RobotConfig | None = None, randomization: RandomizationConfig | None = None
            ) -> Rollouts:
    """`episodes` rollouts of `duration` s for every command, all robots in one batch, in the
    physics of `robot_cfg` (default: config/robot.yaml, what training used), each robot's drawn
    within the `randomization` ranges where they are given.
    """
    if episodes < 1:
        raise ValueError(f"episodes must be >= 1, got {episodes}")
    if not commands:
        raise ValueError("no commands to roll out")
    robots = [as_command(c) for c in commands for _ in range(episodes)]
    return _simulate(policy, robots, episodes, steps_for(duration), seed, {}, progress, observe,
                     robot_cfg, randomization)


def rollout_sequence(policy: Policy, sequence: Sequence[CommandLike], segment: float,
                     seed: int = 0) -> Rollouts:
    """One robot through `sequence`, switching command every `segment` s without any reset."""
    if not sequence:
        raise ValueError("empty command sequence")
    sequence = [as_command(c) for c in sequence]
    per = steps_for(segment)
    switches = {k * per: [c] for k, c in enumerate(sequence) if k}
    return _simulate(policy, [sequence[0]], 1, per * len(sequence), seed, switches)
