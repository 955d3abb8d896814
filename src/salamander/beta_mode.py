"""A Beta action distribution parametrized by its mode and a concentration with a floor.

rsl-rl-lib's `BetaDistribution` makes alpha = softplus(a) + 1 and beta = softplus(b) + 1 from the
actor's raw outputs. The entropy bonus is largest for the uniform, alpha = beta = 1, which that
map reaches only as a, b -> -inf, where softplus is flat: a policy driven there by the bonus can
no longer leave (the gradient is sigmoid(a) ~ 0), and the uniform's mean, the deterministic
action, is a phase velocity of 0, so a deployed leg stands still (docs/TRAINING.md, "The action
distribution").

This subclass keeps rsl-rl's sampling, log-probability, entropy and KL (all functions of alpha
and beta) and changes only the map from the raw outputs (u, v):

    m = sigmoid(u)                       the mode on [0, 1]
    k = min_concentration + softplus(v)  alpha + beta - 2
    alpha = 1 + m k,  beta = 1 + (1 - m) k

Both parameters stay above 1 (unimodal), the mode is m for every k, and alpha + beta >= 2 +
min_concentration: the uniform is out of reach, and the least concentrated distribution the
bonus can ask for, Beta(1 + min_concentration / 2, ...) at m = 1/2, still lets u move the mode
(d alpha / d u = k m (1 - m)). A sign flip of the action, which the mirror maps apply, is u -> -u
at the same v: the distribution commutes with them as rsl-rl's does.
"""

import torch
from rsl_rl.modules.distribution import BetaDistribution
from torch import nn

MIN_CONCENTRATION = 2.0
"""Default floor of alpha + beta - 2: the widest distribution is Beta(2, 2) (std 0.45 on [-1, 1])."""


def mode_beta_parameters(mlp_output: torch.Tensor,
                         min_concentration: float) -> tuple[torch.Tensor, torch.Tensor]:
    """(alpha, beta) from raw outputs [..., 2, n]: the mode's logits first, the concentration's second."""
    u, v = torch.unbind(mlp_output, dim=-2)
    mode = torch.sigmoid(u)
    concentration = min_concentration + nn.functional.softplus(v)
    return 1.0 + mode * concentration, 1.0 + (1.0 - mode) * concentration


class ModeBetaDistribution(BetaDistribution):
    """rsl-rl's Beta distribution with alpha and beta from a mode and a floored concentration."""

    def __init__(self, output_dim: int, action_range: tuple[float, float] = (-1.0, 1.0),
                 min_concentration: float = MIN_CONCENTRATION) -> None:
        if not min_concentration > 0:
            raise ValueError(f"min_concentration must be > 0, got {min_concentration}")
        super().__init__(output_dim, action_range)
        self.min_concentration = float(min_concentration)

    def update(self, mlp_output: torch.Tensor) -> None:
        self._alpha, self._beta = mode_beta_parameters(mlp_output, self.min_concentration)
        self._distribution = torch.distributions.Beta(self._alpha, self._beta)

    def deterministic_output(self, mlp_output: torch.Tensor) -> torch.Tensor:
        """The mean, alpha / (alpha + beta), rescaled to the action range (as rsl-rl's Beta)."""
        alpha, beta = mode_beta_parameters(mlp_output, self.min_concentration)
        return (alpha / (alpha + beta)) * self._range_scale + self._range_offset

    def as_deterministic_output_module(self) -> nn.Module:
        return ModeBetaMean(self.min_concentration, self._range_scale, self._range_offset)


class ModeBetaMean(nn.Module):
    """Exportable module: the distribution's mean from the MLP output, for deployment and ONNX."""

    def __init__(self, min_concentration: float, range_scale: float, range_offset: float) -> None:
        super().__init__()
        self.min_concentration = min_concentration
        self.range_scale = range_scale
        self.range_offset = range_offset

    def forward(self, mlp_output: torch.Tensor) -> torch.Tensor:
        alpha, beta = mode_beta_parameters(mlp_output, self.min_concentration)
        return (alpha / (alpha + beta)) * self.range_scale + self.range_offset
