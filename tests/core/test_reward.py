import math

import numpy as np
import pytest

from salamander.gaits import COMMAND_TABLE
from salamander.reward import RewardConfig, reward_terms, total_reward

CFG = RewardConfig()


def terms(cmd, change, cov=(0.5, 0.5, 0.5, 0.5)):
    t = reward_terms(np.array([cmd], float), np.array([change], float), np.array([cov], float), CFG)
    return {k: float(v[0]) for k, v in t.items()}


def test_paper_parameters():
    assert (CFG.alpha, CFG.beta, CFG.zeta, CFG.epsilon, CFG.delta) == (1, 1.5, 0.5, 2.2, 0.75)
    assert CFG.weights == [0.1, 0.1, 0.1, 0.1, 0.1, 0.01]


def test_forward_command():
    t = terms([1, 0, 0], [0.3, 0.1, 0.2])
    assert t["toward"] == pytest.approx(0.3 * 1.0)  # (dx*1 + dy*0) * (1 + 1.5*0)
    assert t["perp"] == pytest.approx(-0.1 * (0.5 + 2.2))  # |dy| * (zeta + eps*1)
    assert t["turn"] == pytest.approx(0.0)
    assert t["u_turn"] == pytest.approx(-0.1)  # -(1-0)*0.2/2
    assert t["u_move"] == pytest.approx(0.0)  # |v*| = 1
    assert t["coverage"] == pytest.approx(1.0)


def test_lateral_diagonal_command():
    s = math.sqrt(0.5)
    t = terms([s, s, 0], [0.2, 0.4, 0.0], cov=(0.2, 0.4, 0.6, 0.8))
    assert t["toward"] == pytest.approx((0.2 * s + 0.4 * s) * (1 + 1.5 * s))
    assert t["perp"] == pytest.approx(-abs(-0.2 * s + 0.4 * s) * (0.5 + 2.2 * s))
    assert t["coverage"] == pytest.approx(0.5 + 0.2)


def test_rotation_command():
    t = terms([0, 0, -1], [0.05, -0.02, -0.6])
    assert t["turn"] == pytest.approx(0.75 * -1 * -0.6)
    assert t["u_turn"] == pytest.approx(0.0)
    assert t["u_move"] == pytest.approx(-(0.05 + 0.02) / 2)
    assert t["toward"] == 0.0 and t["perp"] == 0.0


def test_weighted_total():
    t = reward_terms(np.array([[1.0, 0, 0]]), np.array([[0.3, 0.1, 0.2]]), np.full((1, 4), 0.5), CFG)
    expected = 0.1 * (0.3 - 0.27 + 0 - 0.1 + 0) + 0.01 * 1.0
    assert total_reward(t, CFG.weights)[0] == pytest.approx(expected)


def test_table_commands_are_unit_or_zero():
    norms = np.hypot(COMMAND_TABLE[:, 0], COMMAND_TABLE[:, 1])
    np.testing.assert_allclose(norms[[4, 5]], 0.0)
    np.testing.assert_allclose(np.delete(norms, [4, 5]), 1.0)
