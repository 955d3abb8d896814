"""Training presets: YAML under config/train/, validated into dataclasses on load."""

from dataclasses import dataclass, field
from pathlib import Path

from salamander import config
from salamander.env import EnvConfig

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
class TrainConfig:
    """One preset file: environment, networks, PPO and runner settings."""

    env: EnvConfig = field(default_factory=EnvConfig)
    network: NetConfig = field(default_factory=NetConfig)
    ppo: PPOConfig = field(default_factory=PPOConfig)
    runner: RunnerConfig = field(default_factory=RunnerConfig)
    augmentation: bool = True
    notes: dict[str, str] = field(default_factory=dict)


def load_preset(name_or_path: str) -> TrainConfig:
    """`paper`, `cpu`, or a path to a preset YAML."""
    path = Path(name_or_path)
    if not path.suffix:
        path = PRESET_DIR / f"{name_or_path}.yaml"
    return config.load(TrainConfig, path)
