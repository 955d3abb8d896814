"""The mode/concentration Beta (`network.distribution: mode_beta`): hand-computed parameters, no
uniform and a live mode gradient where rsl-rl's Beta has neither, a correct density, the mirror
maps, and an exported policy that acts as the training actor does (the bound:
test_action_distribution.py).
"""

import math

import numpy as np
import pytest
import torch
from rsl_rl.modules import MLP
from rsl_rl.modules.distribution import BetaDistribution

from salamander.beta_mode import ModeBetaDistribution, mode_beta_parameters
from salamander.constants import ACTION_DIM
from salamander.policy_io import load_checkpoint, load_policy
from salamander.policy_metadata import MODE_BETA
from salamander_train.presets import NetConfig


def _raw(u: float | torch.Tensor, v: float | torch.Tensor, n: int = 1) -> torch.Tensor:
    u = torch.as_tensor(u, dtype=torch.float32).expand(n, ACTION_DIM)
    v = torch.as_tensor(v, dtype=torch.float32).expand(n, ACTION_DIM)
    return torch.stack([u, v], dim=-2)


def test_the_preset_name_builds_this_distribution():
    cfg = NetConfig(distribution="mode_beta").distribution_cfg()
    assert cfg == {**MODE_BETA, "action_range": (-1.0, 1.0)}


def test_parameters_at_hand_computed_points():
    # u = 0, v = 0: mode 1/2, concentration 2 + log 2; alpha = beta = 1 + (2 + log 2) / 2
    alpha, beta = mode_beta_parameters(_raw(0.0, 0.0), 2.0)
    assert alpha[0, 0].item() == pytest.approx(1.0 + (2.0 + math.log(2.0)) / 2.0)
    assert beta[0, 0].item() == pytest.approx(alpha[0, 0].item())
    # u = log 3 (mode 3/4), v far below 0: concentration 2, so alpha = 2.5, beta = 1.5
    alpha, beta = mode_beta_parameters(_raw(math.log(3.0), -60.0), 2.0)
    assert (alpha[0, 0].item(), beta[0, 0].item()) == pytest.approx((2.5, 1.5))
    assert ((alpha - 1) / (alpha + beta - 2))[0, 0].item() == pytest.approx(0.75)  # the mode


def test_the_bonus_cannot_make_it_uniform_and_the_mode_keeps_its_gradient():
    """Where rsl-rl's Beta is uniform with no gradient (both raw outputs -60: mean 0, d mean /
    d raw = 0), this one is Beta(2, 2) and d mean / d u = 2 k m (1 - m) / (2 + k) = 0.25 on [-1, 1].
    """
    u = torch.zeros(1, ACTION_DIM, requires_grad=True)
    dist = ModeBetaDistribution(ACTION_DIM)
    raw = torch.stack([u, torch.full((1, ACTION_DIM), -60.0)], dim=-2)
    dist.update(raw)
    a, b = dist.params
    assert torch.allclose(a, torch.tensor(2.0)) and torch.allclose(b, torch.tensor(2.0))
    dist.deterministic_output(raw).sum().backward()
    torch.testing.assert_close(u.grad, torch.full((1, ACTION_DIM), 0.25))

    flat = torch.full((1, ACTION_DIM), -60.0, requires_grad=True)
    rsl = BetaDistribution(ACTION_DIM)
    rsl.deterministic_output(torch.stack([flat, flat.detach()], dim=-2)).sum().backward()
    assert flat.grad.abs().max().item() < 1e-20


def test_the_concentration_never_falls_under_its_floor():
    torch.manual_seed(0)
    dist = ModeBetaDistribution(ACTION_DIM)
    dist.update(torch.stack([torch.randn(4000, ACTION_DIM) * 8, torch.randn(4000, ACTION_DIM) * 8], dim=-2))
    a, b = dist.params
    assert (a + b).min().item() >= 4.0 - 1e-6  # alpha + beta - 2 >= 2
    assert min(a.min().item(), b.min().item()) >= 1.0  # unimodal (1 where sigmoid rounds to 0 or 1)


def test_log_probability_is_the_rescaled_beta_density():
    u, v = 0.4, -0.3
    m, k = 1 / (1 + math.exp(-u)), 2.0 + math.log1p(math.exp(v))
    alpha, beta = 1 + m * k, 1 + (1 - m) * k
    dist = ModeBetaDistribution(ACTION_DIM)
    dist.update(_raw(u, v))
    y = -0.2
    x = (y + 1) / 2
    density = x ** (alpha - 1) * (1 - x) ** (beta - 1) / math.exp(
        math.lgamma(alpha) + math.lgamma(beta) - math.lgamma(alpha + beta)) / 2.0
    assert dist.log_prob(torch.full((1, ACTION_DIM), y)).item() == pytest.approx(
        ACTION_DIM * math.log(density), rel=1e-5)


def test_a_sign_flip_of_the_action_is_a_sign_flip_of_the_mode_logit():
    torch.manual_seed(2)
    u, v = torch.randn(64, ACTION_DIM), torch.randn(64, ACTION_DIM)
    dist = ModeBetaDistribution(ACTION_DIM)
    dist.update(torch.stack([u, v], dim=-2))
    actions = dist.sample()
    logp, mean = dist.log_prob(actions), dist.mean
    dist.update(torch.stack([-u, v], dim=-2))
    torch.testing.assert_close(dist.mean, -mean)
    torch.testing.assert_close(dist.log_prob(-actions), logp, rtol=1e-5, atol=1e-5)


def test_a_floor_that_is_not_positive_is_refused():
    with pytest.raises(ValueError, match="min_concentration must be > 0, got 0.0"):
        ModeBetaDistribution(ACTION_DIM, min_concentration=0.0)


def test_the_exported_policy_acts_as_the_training_actor(smoke_policy, smoke_checkpoint):
    """The run's config.yaml says mode_beta (the cpu preset's), so export reads the Beta heads
    the same way: the deployed action equals the training actor's mean, and differs from rsl-rl's
    Beta reading.
    """
    policy = load_policy(smoke_policy)
    assert policy.metadata["distribution"] == MODE_BETA
    ckpt = load_checkpoint(smoke_checkpoint)
    state = {k[len("mlp."):]: v for k, v in ckpt["actor_state_dict"].items() if k.startswith("mlp.")}
    meta = policy.metadata["network"]
    mlp = MLP(meta["obs_dim"], [2, ACTION_DIM], meta["hidden_dims"], meta["activation"])
    mlp.load_state_dict(state)
    obs = np.random.default_rng(0).normal(size=(32, meta["obs_dim"])).astype(np.float32)
    with torch.no_grad():
        raw = mlp(torch.as_tensor(obs))
        expected = ModeBetaDistribution(ACTION_DIM).deterministic_output(raw).numpy()
        other = BetaDistribution(ACTION_DIM).deterministic_output(raw).numpy()
    np.testing.assert_allclose(policy(obs), expected, atol=1e-6)
    assert np.abs(other - expected).max() > 1e-3
