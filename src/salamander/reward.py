"""The paper's six reward terms (Sec. "Reward Function") and their weighted sum.

All terms read the command [v*_x, v*_y, omega*], the pose change (dx, dy, dpsi) over the pose
stack and the leg coverages; they are batched over robots.
"""

from dataclasses import dataclass, field

import numpy as np

TERMS: tuple[str, ...] = ("toward", "perp", "turn", "u_turn", "u_move", "coverage")


@dataclass(frozen=True)
class RewardConfig:
    """alpha, beta, zeta, epsilon, delta and the weights w_1..w_6 (paper, Table of hyperparameters)."""

    alpha: float = 1.0
    beta: float = 1.5
    zeta: float = 0.5
    epsilon: float = 2.2
    delta: float = 0.75
    weights: list[float] = field(default_factory=lambda: [0.1, 0.1, 0.1, 0.1, 0.1, 0.01])

    def validate(self):
        if (problem := weights_length_problem(self.weights)) is not None:
            yield "weights", problem


def weights_length_problem(weights: list[float]) -> str | None:
    """What is wrong with a w_1..w_6 list's length (None: nothing); one rule for every place
    that takes reward weights (the env config and the env at run time).
    """
    if len(weights) != len(TERMS):
        return f"needs {len(TERMS)} entries ({', '.join(TERMS)}), got {len(weights)}"
    return None


def reward_terms(command: np.ndarray, change: np.ndarray, coverage: np.ndarray,
                 cfg: RewardConfig) -> dict[str, np.ndarray]:
    """Unweighted terms r_toward, r_perp, r_turn, r_u_turn, r_u_move, r_coverage, each (N,)."""
    vx, vy, w = command[:, 0], command[:, 1], command[:, 2]
    dx, dy, dpsi = change[:, 0], change[:, 1], change[:, 2]
    return {
        "toward": (dx * vx + dy * vy) * (cfg.alpha + cfg.beta * np.abs(vy)),
        "perp": -np.abs(-dx * vy + dy * vx) * (cfg.zeta + cfg.epsilon * np.abs(vx)),
        "turn": cfg.delta * w * dpsi,
        "u_turn": -(1.0 - np.abs(w)) * np.abs(dpsi) / 2.0,
        "u_move": -(1.0 - np.hypot(vx, vy)) * (np.abs(dx) + np.abs(dy)) / 2.0,
        "coverage": coverage.mean(axis=1) + coverage.min(axis=1),
    }


def total_reward(terms: dict[str, np.ndarray], weights: list[float]) -> np.ndarray:
    """sum_i w_i r_i."""
    return sum(w * terms[name] for name, w in zip(TERMS, weights, strict=True))
