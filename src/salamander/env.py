"""Batched training environment implementing rsl-rl-lib's VecEnv.

Physics (BatchSim), controller state (PhaseController, or JointController for the end-to-end
baseline) and task (sampler, reward) are separate pieces; this class is the loop that joins them
and converts to torch. Episodes last 300 control steps and end only by time-out.
"""

from dataclasses import dataclass, field, replace

import numpy as np
import torch
from rsl_rl.env import VecEnv
from tensordict import TensorDict

from salamander import symmetry
from salamander.constants import CTRL_DT, EPISODE_STEPS, RESET_HEIGHT, SETTLE_TIME
from salamander.controllers import CONTROLLERS, controller_class
from salamander.pose import body_pose_from_girdles
from salamander.randomization import RandomizationConfig, Randomizer
from salamander.reward import TERMS, RewardConfig, reward_terms, total_reward, weights_length_problem
from salamander.robot import Robot, RobotConfig
from salamander.sampler import COMMAND_MODES, EpisodeSampler
from salamander.sim import BatchSim
from salamander.state import StateError, checked, restore_arrays

MAX_NUM_ENVS = 4096
"""Ceiling on the robots of one env (all ranks of a data-parallel run together): about 2 GB of
MuJoCo data at 0.5 MB a robot; the paper trains 140."""

MAX_THREADS = 256
"""Ceiling on torch's and the physics' thread counts: more than any one machine has cores."""


@dataclass(frozen=True)
class EnvConfig:
    """Environment settings; `train` presets under config/train/ fill these."""

    num_envs: int = 64
    # A training run's torch CPU threads, which fix the order of the learner's float sums (a
    # seed's run repeats bit for bit at one count), and the physics' worker threads unless
    # physics_threads names another count: each robot steps its own MjData, so the physics gives
    # the same numbers on any thread count and a run may change it when it resumes.
    threads: int = 2
    physics_threads: int | None = None
    episode_steps: int = EPISODE_STEPS
    action_space: str = "phase"  # "phase" (ours) or "joint" (end-to-end baseline)
    coverage_reward: bool = True  # False: w_6 = 0 (ablation "w/o Cov.")
    smoothness_weight: float = 0.05  # end-to-end baseline only
    reset_height: float = RESET_HEIGHT
    settle_time: float = SETTLE_TIME
    reward: RewardConfig = field(default_factory=RewardConfig)
    # Episode commands: "paper" (the 22) or "continuous" (any heading for the translational
    # categories, salamander.sampler); evaluation stays on the 22.
    commands: str = "paper"
    # Domain randomisation per episode (salamander.randomization); null: the robot YAML's physics.
    randomization: RandomizationConfig | None = None

    def validate(self):
        if self.num_envs < 1:
            yield "num_envs", f"must be >= 1, got {self.num_envs}"
        if self.threads < 1:
            yield "threads", f"must be >= 1, got {self.threads}"
        if self.physics_threads is not None and self.physics_threads < 1:
            yield "physics_threads", f"must be null or >= 1, got {self.physics_threads}"
        ceilings = {"num_envs": MAX_NUM_ENVS, "threads": MAX_THREADS, "physics_threads": MAX_THREADS}
        for key, ceiling in ceilings.items():
            if (getattr(self, key) or 0) > ceiling:
                yield key, f"must be <= {ceiling} (the ceiling), got {getattr(self, key)}"
        if self.episode_steps < 1:
            yield "episode_steps", f"must be >= 1, got {self.episode_steps}"
        if self.action_space not in CONTROLLERS:
            yield "action_space", f"must be one of {', '.join(CONTROLLERS)}, got {self.action_space!r}"
        if not self.smoothness_weight >= 0:  # also rejects NaN
            yield "smoothness_weight", f"must be >= 0, got {self.smoothness_weight}"
        if self.settle_time < 0 or self.reset_height <= 0:
            yield "settle_time", "settle_time must be >= 0 and reset_height > 0"
        if self.commands not in COMMAND_MODES:
            yield "commands", f"must be one of {', '.join(COMMAND_MODES)}, got {self.commands!r}"

    @property
    def physics_thread_count(self) -> int:
        """The physics' worker threads: `physics_threads`, or `threads` when it is null."""
        return self.threads if self.physics_threads is None else self.physics_threads


class SalamanderEnv(VecEnv):
    """N salamander robots following gait commands."""

    def __init__(self, cfg: EnvConfig, robot_cfg: RobotConfig | None = None, seed: int = 0,
                 device: str = "cpu"):
        self.cfg = cfg
        self.device = device
        self.num_envs = cfg.num_envs
        self.max_episode_length = cfg.episode_steps
        self.robot = Robot(robot_cfg)
        n_substeps = self.robot.n_substeps(CTRL_DT)
        self.sim = BatchSim(self.robot, cfg.num_envs, n_substeps, cfg.physics_thread_count)
        self.settle_steps = round(cfg.settle_time / self.robot.model.opt.timestep)
        controller = controller_class(cfg.action_space)
        self.controller = controller(cfg.num_envs)
        self.num_actions = self.controller.action_dim
        self.rng = np.random.default_rng(seed)
        self.sampler = EpisodeSampler(cfg.num_envs, self.rng, cfg.commands)
        self.randomizer = (None if cfg.randomization is None else
                           Randomizer(cfg.randomization, self.robot, self.sim.own_models(), self.rng,
                                      n_substeps))
        self.gait = np.zeros(cfg.num_envs, dtype=np.int64)
        self.reward = self._training_reward(cfg)
        self.extra_weights = {"smoothness": cfg.smoothness_weight}  # a controller's extra terms
        self.episode_length_buf = torch.zeros(cfg.num_envs, dtype=torch.long)
        self._episode_sums = {k: np.zeros(cfg.num_envs) for k in (*TERMS, "total", "no_coverage")}
        self.weighted_terms: dict[str, np.ndarray] = {}  # the last step's reward, term by term
        self.symmetry_obs = torch.tensor(
            np.stack([controller.observation_matrix(g) for g in symmetry.GROUP]), dtype=torch.float32)
        self.symmetry_actions = torch.tensor(
            np.stack([controller.action_matrix(g) for g in symmetry.GROUP]), dtype=torch.float32)
        self.reset_envs(np.arange(cfg.num_envs))

    @staticmethod
    def _training_reward(cfg: EnvConfig) -> RewardConfig:
        """The paper's reward with the configured weights; the coverage ablation and the
        joint-space baseline train with w_6 = 0.
        """
        if (problem := weights_length_problem(cfg.reward.weights)) is not None:
            raise ValueError(f"reward weights: {problem}")
        weights = [float(w) for w in cfg.reward.weights]
        if not cfg.coverage_reward or not controller_class(cfg.action_space).rewards_coverage:
            weights[TERMS.index("coverage")] = 0.0
        return replace(cfg.reward, weights=weights)

    def reset_envs(self, ids: np.ndarray) -> None:
        """New episodes for robots `ids`: sampled phases and command, their physics where it is
        randomised, settled rest posture.
        """
        phase, gait, command = self.sampler.sample(ids)
        if self.randomizer is not None:
            self.randomizer.draw(ids)
        self.gait[ids] = gait
        self.controller.reset(ids, phase, np.zeros((len(ids), 3)), command)
        start = self.controller.start_targets()[ids]
        self.sim.reset(ids, start, self.cfg.reset_height, self.settle_steps)
        self.controller.reset(ids, phase, self._measured_pose(ids), command)

    def _measured_pose(self, ids: np.ndarray | None = None) -> np.ndarray:
        """Body pose (k, 3) from the girdle positions of robots `ids` (all where None), as the
        controller measures them: with the episode's pose noise where it is randomised. The
        reward reads the same pose stack, as on the robot, whose only pose is the measured one.
        """
        front, hind = (self.sim.front, self.sim.hind) if ids is None else (self.sim.front[ids],
                                                                           self.sim.hind[ids])
        if self.randomizer is not None:
            front, hind = self.randomizer.measured(front, hind, ids)
        return body_pose_from_girdles(front, hind)

    def _weighted(self, terms: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
        """Each term of a step's reward times the weight it trains with: they sum to the reward,
        so a rollout can say which term its return comes from.
        """
        weights = dict(zip(TERMS, self.reward.weights, strict=True)) | self.extra_weights
        return {name: weights[name] * value for name, value in terms.items()}

    def _obs(self) -> TensorDict:
        obs = torch.as_tensor(self.controller.observe(), dtype=torch.float32)
        return TensorDict({"policy": obs}, batch_size=[self.num_envs])

    def get_observations(self) -> TensorDict:
        return self._obs()

    def step(self, actions: torch.Tensor) -> tuple[TensorDict, torch.Tensor, torch.Tensor, dict]:
        targets = self.controller.act(actions.detach().cpu().numpy())
        self.sim.step(targets, None if self.randomizer is None else self.randomizer.latency)
        self.controller.record(self._measured_pose())
        terms = reward_terms(self.controller.command, self.controller.poses.change(),
                             self.controller.coverage(), self.reward)
        reward = total_reward(terms, self.reward.weights)
        for name, value in self.controller.extra_reward_terms().items():
            terms[name] = value
            reward = reward + self.extra_weights[name] * value
        self.weighted_terms = self._weighted(terms)
        full = total_reward(terms, self.cfg.reward.weights)
        no_cov = full - self.cfg.reward.weights[TERMS.index("coverage")] * terms["coverage"]
        for k in TERMS:
            self._episode_sums[k] += terms[k]
        self._episode_sums["total"] += reward
        self._episode_sums["no_coverage"] += no_cov

        self.episode_length_buf += 1
        done = (self.episode_length_buf >= self.max_episode_length).numpy()
        extras = {"time_outs": torch.as_tensor(done), "log": {}}
        ids = np.flatnonzero(done)
        if len(ids):
            log = extras["log"]
            for k, v in self._episode_sums.items():
                log[f"Episode/{k}"] = float(v[ids].mean())
                v[ids] = 0.0
            self.reset_envs(ids)
            self.episode_length_buf[torch.as_tensor(ids)] = 0
        return (self._obs(), torch.as_tensor(reward, dtype=torch.float32),
                torch.as_tensor(done, dtype=torch.long), extras)

    def state_dict(self) -> dict:
        """The whole state the next `step` reads, as numpy arrays and plain data: physics,
        controller, episode sampler and its random generator, gaits, episode clocks and sums,
        and where randomised every robot's drawn physics, latency and noise.
        An env restored from it (`load_state_dict`) steps bit for bit as this one would.
        """
        state = {"sim": self.sim.state(), "controller": self.controller.state_dict(),
                 "sampler": self.sampler.state_dict(), "rng": self.rng.bit_generator.state,
                 "gait": self.gait.copy(), "episode_length": self.episode_length_buf.numpy().copy(),
                 "episode_sums": {k: v.copy() for k, v in self._episode_sums.items()}}
        if self.randomizer is not None:
            state["randomization"] = self.randomizer.state_dict()
        return state

    def load_state_dict(self, state: dict) -> None:
        """Restore `state_dict()`'s output into an env of the same settings. A state of another
        number of robots, action space or stack length raises StateError naming the entry, and
        leaves this env as it was.
        """
        before = self.state_dict()
        try:
            self._set_state(state)
        except KeyError as err:
            self._set_state(before)
            raise StateError(f"env: {err.args[0]!r} missing from the saved state") from None
        except (ValueError, TypeError):  # StateError, or a random generator state it refuses
            self._set_state(before)
            raise

    def _set_state(self, state: dict) -> None:
        sums = {k: checked(v, state["episode_sums"].get(k), f"env.episode_sums.{k}")
                for k, v in self._episode_sums.items()}
        length = checked(self.episode_length_buf.numpy(), state["episode_length"], "env.episode_length")
        if self.randomizer is not None:  # the models first: the girdles are read in them
            self.randomizer.load_state_dict(state["randomization"], "env.randomization")
        self.sim.set_state(state["sim"])
        self.controller.load_state_dict(state["controller"])
        self.sampler.load_state_dict(state["sampler"])
        restore_arrays(self, state, ("gait",), "env")
        self.rng.bit_generator.state = state["rng"]
        self._episode_sums = sums
        self.episode_length_buf = torch.from_numpy(length)

    def close(self) -> None:
        self.sim.close()
