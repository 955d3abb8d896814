"""The actor's Beta action distribution: bounded, a correct density, and commuting with the
mirror maps that the symmetry augmentation applies to actions.
"""

import math

import numpy as np
import pytest
import torch
from rsl_rl.utils import resolve_class

from salamander import symmetry
from salamander.beta_mode import ModeBetaDistribution
from salamander.constants import ACTION_DIM
from salamander_train.presets import NetConfig, load_preset

ACTION_MATRICES = [torch.tensor(symmetry.action_matrix(g), dtype=torch.float32) for g in symmetry.GROUP]


def _distribution(distribution: str = "beta"):
    """rsl-rl's Beta (`beta`), the one whose raw heads these tests write, or another by name."""
    dist_class, kwargs = resolve_class(NetConfig(distribution=distribution).distribution_cfg())
    return dist_class(ACTION_DIM, **kwargs)


def _raw(alpha_raw: torch.Tensor, beta_raw: torch.Tensor) -> torch.Tensor:
    """An MLP output [..., 2, 5] from the raw alpha and beta heads."""
    return torch.stack([alpha_raw, beta_raw], dim=-2)


def test_presets_use_the_mode_beta_distribution_on_the_action_bound():
    for name in ("cpu", "paper"):
        dist_class, kwargs = resolve_class(load_preset(name).network.distribution_cfg())
        dist = dist_class(ACTION_DIM, **kwargs)
        assert isinstance(dist, ModeBetaDistribution)
        assert tuple(dist.action_range) == (-1.0, 1.0)


@pytest.mark.parametrize("distribution", ["beta", "mode_beta"])
def test_samples_and_the_deterministic_action_stay_within_the_bound(distribution):
    dist = _distribution(distribution)
    torch.manual_seed(0)
    raw = _raw(torch.randn(4000, ACTION_DIM) * 6.0, torch.randn(4000, ACTION_DIM) * 6.0)
    dist.update(raw)
    samples = dist.sample()
    assert samples.min() >= -1.0 and samples.max() <= 1.0
    mean = dist.deterministic_output(raw)
    assert mean.min() > -1.0 and mean.max() < 1.0
    torch.testing.assert_close(mean, dist.mean)
    torch.testing.assert_close(dist.as_deterministic_output_module()(raw), mean)  # what export runs


def test_log_probability_is_the_rescaled_beta_density():
    # alpha = softplus(a) + 1, beta = softplus(b) + 1; on [-1, 1]: p(y) = Beta((y + 1) / 2) / 2
    dist = _distribution()
    a_raw, b_raw = 0.7, -0.4
    alpha, beta = math.log1p(math.exp(a_raw)) + 1.0, math.log1p(math.exp(b_raw)) + 1.0
    dist.update(_raw(torch.full((1, ACTION_DIM), a_raw), torch.full((1, ACTION_DIM), b_raw)))
    y = 0.3
    x = (y + 1.0) / 2.0
    density = x ** (alpha - 1) * (1 - x) ** (beta - 1) / math.exp(
        math.lgamma(alpha) + math.lgamma(beta) - math.lgamma(alpha + beta)) / 2.0
    got = dist.log_prob(torch.full((1, ACTION_DIM), y)).item()
    assert got == pytest.approx(ACTION_DIM * math.log(density), rel=1e-5)
    # and the density integrates to one over the action range (one dimension, midpoint rule)
    step = 1e-4
    grid = torch.arange(-1.0 + step / 2, 1.0, step)
    dist.update(_raw(torch.full((len(grid), ACTION_DIM), a_raw), torch.full((len(grid), ACTION_DIM), b_raw)))
    per_dim = dist.log_prob(grid[:, None].expand(-1, ACTION_DIM)) / ACTION_DIM
    assert torch.exp(per_dim).sum().item() * step == pytest.approx(1.0, abs=1e-3)


@pytest.mark.parametrize("g", range(len(symmetry.GROUP)), ids=[g.name for g in symmetry.GROUP])
def test_the_distribution_commutes_with_the_mirror_maps(g):
    """Mirroring the parameters as a symmetric policy would (permute the parts; swap alpha and
    beta where the action changes sign) mirrors the mean and keeps every log-probability, so the
    augmented samples keep the probability of the samples they came from.
    """
    dist = _distribution()
    m = ACTION_MATRICES[g]
    torch.manual_seed(1)
    a_raw, b_raw = torch.randn(64, ACTION_DIM), torch.randn(64, ACTION_DIM)
    dist.update(_raw(a_raw, b_raw))
    actions = dist.sample()
    logp, mean = dist.log_prob(actions), dist.mean
    source = m.abs().argmax(dim=1)  # target part i takes source part source[i]
    flipped = m[torch.arange(ACTION_DIM), source] < 0
    a_g = torch.where(flipped, b_raw[:, source], a_raw[:, source])
    b_g = torch.where(flipped, a_raw[:, source], b_raw[:, source])
    dist.update(_raw(a_g, b_g))
    torch.testing.assert_close(dist.mean, mean @ m.T)
    torch.testing.assert_close(dist.log_prob(actions @ m.T), logp, rtol=1e-5, atol=1e-5)
    assert np.any(flipped.numpy()) or g == 0
