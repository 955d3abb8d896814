"""The episode sampler: `paper` draws exactly as it always has; `continuous` keeps the categories'
shares and the rotational and curved commands, and gives translational episodes any heading.
"""

import math

import numpy as np
import pytest

from salamander.config import ConfigError, from_dict
from salamander.env import EnvConfig
from salamander.gaits import CATEGORIES, COMMAND_TABLE, CUSTOM_GAIT, GAITS
from salamander.sampler import TRANSLATIONAL_CATEGORIES, EpisodeSampler

PAPER_GAITS_SEED7 = [[2, 20, 14], [18, 6, 6], [20, 2, 1], [6, 8, 10], [13, 12, 22], [4, 4, 4],
                     [7, 15, 15], [11, 21, 21], [5, 14, 18]]
"""Gaits of three robots over nine resets with default_rng(7), recorded from the sampler before
the continuous mode existed (the eighth reset reshuffles every robot's category order)."""

PAPER_PHASE_SUMS_SEED7 = [44.097217488002734, 37.69954478494648, 46.793010721784235, 45.94462324846992,
                          47.17839866884846, 44.280064198015644, 52.60989815454357, 54.38226278423311,
                          45.93195545551012]


def test_the_paper_sampler_draws_what_it_drew_before_the_continuous_mode():
    rng = np.random.default_rng(7)
    sampler = EpisodeSampler(3, rng)
    assert sampler.order.tolist() == [[0, 5, 6, 2, 4, 1, 3], [6, 2, 0, 3, 4, 1, 5], [4, 2, 0, 3, 6, 1, 5]]
    for gaits, phase_sum in zip(PAPER_GAITS_SEED7, PAPER_PHASE_SUMS_SEED7, strict=True):
        phase, gait, command = sampler.sample(np.arange(3))
        assert gait.tolist() == gaits and float(phase.sum()) == phase_sum
        np.testing.assert_array_equal(command, COMMAND_TABLE[gait - 1])
    phase, gait, command = sampler.sample(np.array([1]))
    assert gait.tolist() == [1] and float(phase[0, 0]) == 3.9464740627141204
    assert command.tolist() == [[1.0, 0.0, 0.0]]
    assert sampler.order.tolist() == [[4, 2, 5, 3, 0, 1, 6], [6, 4, 0, 1, 2, 3, 5], [6, 5, 4, 1, 0, 2, 3]]
    assert sampler.cursor.tolist() == [2, 3, 2]
    assert rng.integers(1 << 62) == 3523466876509526870  # the generator is where it was


def _continuous(robots: int, cycles: int, seed: int = 3) -> tuple[np.ndarray, np.ndarray]:
    """Gaits and commands of `cycles` full category cycles of every robot."""
    sampler = EpisodeSampler(robots, np.random.default_rng(seed), "continuous")
    draws = [sampler.sample(np.arange(robots)) for _ in range(cycles * len(CATEGORIES))]
    return np.concatenate([g for _, g, _ in draws]), np.concatenate([c for _, _, c in draws])


def test_continuous_keeps_every_categorys_share_exactly():
    gait, _ = _continuous(robots=16, cycles=20)
    episodes_per_category = 16 * 20  # every robot walks each category once per cycle
    assert np.sum(gait == CUSTOM_GAIT) == len(TRANSLATIONAL_CATEGORIES) * episodes_per_category
    for category in set(CATEGORIES) - set(TRANSLATIONAL_CATEGORIES):
        members = [g.number for g in GAITS if g.category == category]
        assert np.isin(gait, members).sum() == episodes_per_category
    assert TRANSLATIONAL_CATEGORIES == ("linear", "lateral", "diagonal", "oblique_1", "oblique_2")


def test_continuous_translational_headings_are_uniform_on_the_circle_with_turn_0():
    gait, command = _continuous(robots=64, cycles=40)
    custom = command[gait == CUSTOM_GAIT]
    np.testing.assert_array_equal(custom[:, 2], 0.0)
    np.testing.assert_allclose(np.hypot(custom[:, 0], custom[:, 1]), 1.0, atol=1e-12)
    heading = np.sort(np.mod(np.arctan2(custom[:, 1], custom[:, 0]), 2 * math.pi))
    n = len(heading)  # 12,800
    cdf = heading / (2 * math.pi)
    ks = max(np.max(np.arange(1, n + 1) / n - cdf), np.max(cdf - np.arange(n) / n))
    assert ks < 1.36 / math.sqrt(n)  # Kolmogorov-Smirnov at the 5 % level
    counts = np.histogram(heading, bins=16, range=(0, 2 * math.pi))[0]
    assert np.all(np.abs(counts - n / 16) < 5 * math.sqrt(n / 16))  # no octant of the circle left out


def test_continuous_keeps_the_rotational_and_curved_commands():
    gait, command = _continuous(robots=8, cycles=30)
    repertoire = gait != CUSTOM_GAIT
    assert set(gait[repertoire].tolist()) == {5, 6, 7, 8, 9, 10}
    np.testing.assert_array_equal(command[repertoire], COMMAND_TABLE[gait[repertoire] - 1])


def test_the_command_mode_is_validated_by_name():
    assert EnvConfig().commands == "paper"
    with pytest.raises(ConfigError, match=r"commands: must be one of paper, continuous, got 'grid'"):
        from_dict(EnvConfig, {"commands": "grid"})
    with pytest.raises(ValueError, match="commands must be one of"):
        EpisodeSampler(2, np.random.default_rng(0), "grid")
