"""Training presets: YAML under config/train/, validated into dataclasses on load."""

from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import ClassVar

from rsl_rl.utils import resolve_nn_activation

from salamander import config
from salamander.env import EnvConfig
from salamander.policy_metadata import BETAS, DISTRIBUTIONS
from salamander.resources import data_path
from salamander_train.lr_steps import LearningRateStep, steps_problem
from salamander_train.shared_backbone import ALGORITHM as SHARED_BACKBONE_PPO

PRESET_DIR = data_path("config", "train")



VALUE_NETWORKS: tuple[str, ...] = ("separate", "shared")
ADVANTAGE_NORMALIZATIONS: tuple[str, ...] = ("batch", "category")
ALGORITHMS: dict[tuple[str, str], str] = {
    ("separate", "batch"): "PPO",
    ("shared", "batch"): SHARED_BACKBONE_PPO,
    ("separate", "category"): "salamander_train.advantage_groups:CategoryPPO",
    ("shared", "category"): "salamander_train.advantage_groups:CategorySharedBackbonePPO",
}
"""The algorithm class (rsl-rl-lib's `algorithm.class_name`) for each critic layout and
advantage standardisation."""


@dataclass(frozen=True)
class NetConfig:
    """Actor and critic MLPs, and the actor's action distribution.

    `beta` is rsl-rl's Beta distribution on [-1, 1], the action range that the controller maps to
    omega in [-omega_max, omega_max]: its samples, mean and entropy respect the bound, so the
    entropy bonus cannot buy spread beyond it. `mode_beta` is the same Beta read from a mode and a
    concentration with a floor (salamander.beta_mode), so that the bonus cannot make it uniform,
    whose mean stands still. `gaussian` is the unbounded Gaussian with a
    state-independent std (`init_std`, optionally bounded by `std_max`) whose samples the
    controller clips.

    `value_network: shared` is the paper's critic: the actor's hidden layers with an output layer
    of its own (salamander_train.shared_backbone); `separate` is rsl-rl's default, a critic MLP
    of the same widths with its own hidden layers.
    """

    hidden_dims: list[int] = field(default_factory=lambda: [1024, 512, 256])
    activation: str = "elu"
    distribution: str = "gaussian"
    init_std: float = 1.0  # gaussian only
    std_max: float | None = None  # gaussian only: upper bound of the std (None: unbounded)
    value_network: str = "separate"

    def validate(self):
        if not self.hidden_dims or min(self.hidden_dims) < 1:
            yield "hidden_dims", "needs at least one positive width"
        if (problem := activation_problem(self.activation)) is not None:
            yield "activation", problem
        if self.distribution not in DISTRIBUTIONS:
            yield "distribution", f"must be one of {', '.join(DISTRIBUTIONS)}, got {self.distribution!r}"
        if self.value_network not in VALUE_NETWORKS:
            yield "value_network", (f"must be one of {', '.join(VALUE_NETWORKS)}, "
                                    f"got {self.value_network!r}")
        if self.init_std <= 0:
            yield "init_std", f"must be > 0, got {self.init_std}"
        if self.std_max is not None and self.std_max < self.init_std:
            yield "std_max", f"must be >= init_std ({self.init_std}), got {self.std_max}"

    def distribution_cfg(self) -> dict:
        """rsl-rl-lib's `distribution_cfg` of the actor."""
        chosen = DISTRIBUTIONS[self.distribution]
        if chosen in BETAS:
            return {**chosen, "action_range": tuple(chosen["action_range"])}
        upper = 1e6 if self.std_max is None else self.std_max
        return {**chosen, "init_std": self.init_std, "std_range": (1e-6, upper)}


@dataclass(frozen=True)
class PPOConfig:
    """rsl-rl-lib's PPO arguments, and two of ours that are not passed to rsl-rl:
    `learning_rate_steps`, rate changes at given updates of a `fixed` schedule
    (salamander_train.lr_steps), and `advantage_normalization`, whether the advantages are
    standardised over the whole batch (`batch`, rsl-rl's) or within each gait category
    (`category`, salamander_train.advantage_groups), the latter from update
    `category_advantages_from` on (the updates before it standardise over the batch).
    """

    num_learning_epochs: int = 20
    num_mini_batches: int = 4
    clip_param: float = 0.2
    gamma: float = 0.99
    lam: float = 0.95
    value_loss_coef: float = 1.0
    entropy_coef: float = 0.01
    learning_rate: float = 1.0e-3
    max_grad_norm: float = 1.0
    schedule: str = "fixed"
    desired_kl: float = 0.01
    learning_rate_steps: tuple[LearningRateStep, ...] = ()
    advantage_normalization: str = "batch"
    category_advantages_from: int = 0
    OWN_KEYS: ClassVar[tuple[str, ...]] = ("learning_rate_steps", "advantage_normalization",
                                           "category_advantages_from")
    """The settings that are ours, not rsl-rl's PPO arguments."""

    def rsl_rl_args(self) -> dict:
        """The keyword arguments of rsl-rl's PPO (the `algorithm` section of its config)."""
        return {k: v for k, v in asdict(self).items() if k not in self.OWN_KEYS}

    def validate(self):
        if self.advantage_normalization not in ADVANTAGE_NORMALIZATIONS:
            yield "advantage_normalization", (f"must be one of {', '.join(ADVANTAGE_NORMALIZATIONS)}, "
                                              f"got {self.advantage_normalization!r}")
        if self.category_advantages_from < 0:
            yield "category_advantages_from", f"must be >= 0, got {self.category_advantages_from}"
        if self.category_advantages_from > 0 and self.advantage_normalization != "category":
            yield "category_advantages_from", ("applies to advantage_normalization 'category' "
                                               f"only, got {self.advantage_normalization!r}")
        yield from self._schedule_problems()
        yield from self._range_problems()

    def _schedule_problems(self):
        if self.schedule not in ("fixed", "adaptive"):
            yield "schedule", f"must be 'fixed' or 'adaptive', got {self.schedule!r}"
        if self.learning_rate_steps and self.schedule != "fixed":
            yield "learning_rate_steps", ("change the rate of a 'fixed' schedule only (the "
                                          "adaptive one sets its own), got schedule "
                                          f"{self.schedule!r}")
        if (problem := steps_problem(self.learning_rate_steps)) is not None:
            yield "learning_rate_steps", problem

    def _range_problems(self):
        if not 0 < self.gamma <= 1:
            yield "gamma", f"must be in (0, 1], got {self.gamma}"
        if not 0 <= self.lam <= 1:
            yield "lam", f"must be in [0, 1], got {self.lam}"
        for key in ("num_learning_epochs", "num_mini_batches"):
            if getattr(self, key) < 1:
                yield key, f"must be >= 1, got {getattr(self, key)}"
        for key in ("clip_param", "learning_rate", "max_grad_norm", "desired_kl"):
            if getattr(self, key) <= 0:
                yield key, f"must be > 0, got {getattr(self, key)}"
        for key in ("value_loss_coef", "entropy_coef"):
            if getattr(self, key) < 0:
                yield key, f"must be >= 0, got {getattr(self, key)}"


@dataclass(frozen=True)
class RunnerConfig:
    num_steps_per_env: int = 300
    max_iterations: int = 715
    save_interval: int = 50

    def validate(self):
        for k in ("num_steps_per_env", "max_iterations", "save_interval"):
            if getattr(self, k) < 1:
                yield k, f"must be >= 1, got {getattr(self, k)}"


@dataclass(frozen=True)
class TrainConfig:
    """One preset file: environment, networks, PPO and runner settings."""

    env: EnvConfig = field(default_factory=EnvConfig)
    network: NetConfig = field(default_factory=NetConfig)
    ppo: PPOConfig = field(default_factory=PPOConfig)
    runner: RunnerConfig = field(default_factory=RunnerConfig)
    augmentation: bool = True
    notes: dict[str, str] = field(default_factory=dict)

    def validate(self):
        # rsl-rl splits each update's batch into mini-batches: fewer transitions than
        # mini-batches would leave empty ones, which fail deep inside the update.
        batch = self.env.num_envs * self.runner.num_steps_per_env
        if self.ppo.num_mini_batches > batch:
            yield "ppo.num_mini_batches", (f"must be <= env.num_envs x runner.num_steps_per_env "
                                           f"({batch}), got {self.ppo.num_mini_batches}")


def activation_problem(name: str) -> str | None:
    """What is wrong with an activation name (None: rsl-rl resolves it), checked on load so that
    a typo fails before a run directory exists, not inside rsl-rl's network constructor.
    """
    try:
        resolve_nn_activation(name)
    except ValueError as err:
        return str(err)
    return None


def preset_path(name_or_path: str) -> Path:
    """A shipped preset's file by name (`paper`, `cpu`), else the path itself."""
    path = Path(name_or_path)
    if path.suffix:
        return path
    path = PRESET_DIR / f"{name_or_path}.yaml"
    if not path.is_file():
        shipped = ", ".join(sorted(p.stem for p in PRESET_DIR.glob("*.yaml")))
        raise config.ConfigError(f"unknown preset {name_or_path!r} (shipped: {shipped}; or a path "
                                 "to a preset YAML)")
    return path


def load_preset(name_or_path: str) -> TrainConfig:
    """`paper`, `cpu`, or a path to a preset YAML."""
    return config.load(TrainConfig, preset_path(name_or_path))


def revalidate(cfg: TrainConfig, source: str) -> TrainConfig:
    """`cfg` checked by the same rules as a loaded preset: for a preset changed after loading
    (command-line overrides), whose dataclasses.replace skipped the load-time checks.
    """
    return config.from_dict(TrainConfig, config.to_dict(cfg), source)
