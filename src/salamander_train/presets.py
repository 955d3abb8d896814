"""Training presets: YAML under config/train/, validated into dataclasses on load."""

from dataclasses import dataclass, field, replace
from pathlib import Path

from salamander import config
from salamander.env import EnvConfig
from salamander.reward import SHAPE_PARAMS, RewardConfig, weights_length_problem

PRESET_DIR = Path(__file__).resolve().parents[2] / "config" / "train"


@dataclass(frozen=True)
class NetConfig:
    hidden_dims: list[int] = field(default_factory=lambda: [1024, 512, 256])
    activation: str = "elu"
    init_std: float = 1.0

    def validate(self):
        if not self.hidden_dims or min(self.hidden_dims) < 1:
            yield "hidden_dims", "needs at least one positive width"
        if self.init_std <= 0:
            yield "init_std", f"must be > 0, got {self.init_std}"


@dataclass(frozen=True)
class PPOConfig:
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

    def validate(self):
        if self.schedule not in ("fixed", "adaptive"):
            yield "schedule", f"must be 'fixed' or 'adaptive', got {self.schedule!r}"
        if not 0 < self.gamma <= 1:
            yield "gamma", f"must be in (0, 1], got {self.gamma}"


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
class TrainStage:
    """From `from_iteration` on, train with these settings (a curriculum; unset: as before).

    A preset can first learn the repertoire with the paper's settings, then sharpen it: weigh a
    reward term more once slow drift is all that is left, or cap the exploration noise that the
    entropy bonus has grown, so the noisy training rollouts behave like the deterministic policy.
    With a small std the mirrored samples of data augmentation are off-policy for PPO (their
    log-probability ratios explode), so a low-noise stage keeps the symmetry prior as rsl-rl's
    mirror loss instead (`mirror_loss_coeff`; augmented runs only). `reward_shape` changes the
    paper's per-command factors (alpha, beta, zeta, epsilon, delta) where one gait family needs
    a different trade-off than another, which the global weights cannot give.
    """

    from_iteration: int
    weights: list[float] | None = None  # w_1..w_6, replacing env.reward.weights
    action_std_max: float | None = None  # cap on the Gaussian action std
    mirror_loss_coeff: float | None = None  # symmetry by mirror loss instead of augmentation
    reward_shape: dict[str, float] | None = None  # alpha..delta replacing env.reward's
    reason: str = ""

    def validate(self):
        if self.from_iteration < 0:
            yield "from_iteration", f"must be >= 0, got {self.from_iteration}"
        if self.weights is not None and (problem := weights_length_problem(self.weights)) is not None:
            yield "weights", problem
        if self.weights is not None and any(w < 0 for w in self.weights):
            yield "weights", f"must be >= 0, got {self.weights}"
        if self.action_std_max is not None and self.action_std_max <= 0:
            yield "action_std_max", f"must be > 0, got {self.action_std_max}"
        if self.mirror_loss_coeff is not None and self.mirror_loss_coeff <= 0:
            yield "mirror_loss_coeff", f"must be > 0, got {self.mirror_loss_coeff}"
        for name, value in (self.reward_shape or {}).items():
            if name not in SHAPE_PARAMS:
                yield f"reward_shape.{name}", f"unknown, expected one of {', '.join(SHAPE_PARAMS)}"
            elif value < 0:
                yield f"reward_shape.{name}", f"must be >= 0, got {value}"


@dataclass(frozen=True)
class TrainConfig:
    """One preset file: environment, networks, PPO and runner settings."""

    env: EnvConfig = field(default_factory=EnvConfig)
    network: NetConfig = field(default_factory=NetConfig)
    ppo: PPOConfig = field(default_factory=PPOConfig)
    runner: RunnerConfig = field(default_factory=RunnerConfig)
    augmentation: bool = True
    stages: list[TrainStage] = field(default_factory=list)
    notes: dict[str, str] = field(default_factory=dict)

    def validate(self):
        starts = [stage.from_iteration for stage in self.stages]
        if starts != sorted(set(starts)):
            yield "stages", f"from_iteration must strictly increase, got {starts}"

    def _latest(self, iteration: int, setting: str):
        """`setting` of the last stage begun by `iteration` that sets it (None: no stage does)."""
        values = [getattr(stage, setting) for stage in self.stages
                  if iteration >= stage.from_iteration and getattr(stage, setting) is not None]
        return values[-1] if values else None

    def reward_weights(self, iteration: int) -> list[float]:
        """The w_1..w_6 that iteration `iteration` trains on: the last stage's, else the env's."""
        return list(self._latest(iteration, "weights") or self.env.reward.weights)

    def reward_config(self, iteration: int) -> RewardConfig:
        """The reward factors and weights that iteration `iteration` trains on."""
        shape = self._latest(iteration, "reward_shape") or {}
        return replace(self.env.reward, weights=self.reward_weights(iteration), **shape)

    def action_std_max(self, iteration: int) -> float | None:
        """The action-std cap in force at `iteration` (None: uncapped)."""
        return self._latest(iteration, "action_std_max")

    def mirror_loss_coeff(self, iteration: int) -> float | None:
        """The mirror-loss weight replacing augmentation at `iteration` (None: augmentation)."""
        return self._latest(iteration, "mirror_loss_coeff")


def load_preset(name_or_path: str) -> TrainConfig:
    """`paper`, `cpu`, or a path to a preset YAML."""
    path = Path(name_or_path)
    if not path.suffix:
        path = PRESET_DIR / f"{name_or_path}.yaml"
    return config.load(TrainConfig, path)
