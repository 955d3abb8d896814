import itertools

import numpy as np
import pytest

from salamander import symmetry as S
from salamander.reward import RewardConfig, reward_terms, total_reward
from salamander.tg import joint_targets

MATRICES = [S.observation_matrix, S.action_matrix, S.joint_matrix, S.e2e_observation_matrix]


def test_table_row_g1_by_hand():
    obs = np.arange(1.0, 21.0)  # vx=1, vy=2, w=3, dx=4, dy=5, dpsi=6, sinLF=7, cosLF=8, ...
    got = S.observation_matrix(S.G1) @ obs
    # [-vx, vy, -w, -dx, dy, -dpsi, sinLH, -cosLH, sinLF, -cosLF, sinRH, -cosRH, sinRF, -cosRF,
    #  sinS, cosS, covLH, covLF, covRH, covRF]
    want = [-1, 2, -3, -4, 5, -6, 9, -10, 7, -8, 13, -14, 11, -12, 15, 16, 18, 17, 20, 19]
    np.testing.assert_array_equal(got, want)
    np.testing.assert_array_equal(S.action_matrix(S.G1) @ np.arange(1.0, 6.0), [-2, -1, -4, -3, 5])


def test_table_rows_g2_and_g1g2_by_hand():
    obs = np.arange(1.0, 21.0)
    want_g2 = [1, -2, -3, 4, -5, -6, 11, 12, 13, 14, 7, 8, 9, 10, 15, -16, 19, 20, 17, 18]
    np.testing.assert_array_equal(S.observation_matrix(S.G2) @ obs, want_g2)
    want_g1g2 = [-1, -2, 3, -4, -5, 6, 13, -14, 11, -12, 9, -10, 7, -8, 15, -16, 20, 19, 18, 17]
    np.testing.assert_array_equal(S.observation_matrix(S.G1G2) @ obs, want_g1g2)
    a = np.arange(1.0, 6.0)
    np.testing.assert_array_equal(S.action_matrix(S.G2) @ a, [3, 4, 1, 2, -5])
    np.testing.assert_array_equal(S.action_matrix(S.G1G2) @ a, [-4, -3, -2, -1, -5])


def test_joint_map_by_hand():
    q = np.arange(1.0, 16.0)  # lf 1-3, lh 4-6, rf 7-9, rh 10-12, s 13-15
    np.testing.assert_array_equal(S.joint_matrix(S.G1) @ q,
                                  [-4, 5, -6, -1, 2, -3, -10, 11, -12, -7, 8, -9, 15, 14, 13])
    np.testing.assert_array_equal(S.joint_matrix(S.G2) @ q,
                                  [7, 8, 9, 10, 11, 12, 1, 2, 3, 4, 5, 6, -13, -14, -15])


@pytest.mark.parametrize("rep", MATRICES)
def test_involution_commutation_homomorphism(rep):
    eye = np.eye(rep(S.E).shape[0])
    np.testing.assert_array_equal(rep(S.E), eye)
    for g in S.GROUP:
        np.testing.assert_array_equal(rep(g) @ rep(g), eye)
    np.testing.assert_array_equal(rep(S.G1) @ rep(S.G2), rep(S.G2) @ rep(S.G1))
    for a, b in itertools.product(S.GROUP, S.GROUP):
        np.testing.assert_array_equal(rep(a) @ rep(b), rep(S.compose(a, b)))


def test_group_closure():
    assert S.compose(S.G1, S.G2) is S.G1G2 and S.compose(S.G2, S.G1) is S.G1G2
    assert S.compose(S.G1G2, S.G1G2) is S.E


def test_tg_is_equivariant():
    rng = np.random.default_rng(0)
    for _ in range(20):
        phase = rng.uniform(0, 2 * np.pi, 5)
        for g in S.GROUP:
            np.testing.assert_allclose(joint_targets(S.phase_map(g, phase)),
                                       S.joint_matrix(g) @ joint_targets(phase), atol=1e-12)


def test_phase_map_matches_observation_rep():
    rng = np.random.default_rng(3)
    phase = rng.uniform(0, 2 * np.pi, 5)
    sc = np.stack([np.sin(phase), np.cos(phase)], axis=1).ravel()
    for g in S.GROUP:
        p = S.phase_map(g, phase)
        obs = np.zeros(20)
        obs[6:16] = sc
        np.testing.assert_allclose((S.observation_matrix(g) @ obs)[6:16],
                                   np.stack([np.sin(p), np.cos(p)], axis=1).ravel(), atol=1e-12)


def test_reward_invariant_under_group():
    rng = np.random.default_rng(7)
    cfg = RewardConfig()
    n = 200
    cmd = np.concatenate([np.stack([np.cos(h := rng.uniform(0, 2 * np.pi, n)), np.sin(h)], 1),
                          rng.integers(-1, 2, (n, 1)).astype(float)], axis=1)
    obs = np.zeros((n, 20))
    obs[:, 0:3] = cmd
    obs[:, 3:6] = rng.normal(0, 0.3, (n, 3))
    obs[:, 16:20] = rng.uniform(0, 1, (n, 4))
    base = total_reward(reward_terms(obs[:, 0:3], obs[:, 3:6], obs[:, 16:20], cfg), cfg.weights)
    for g in S.GROUP:
        o = obs @ S.observation_matrix(g).T
        r = total_reward(reward_terms(o[:, 0:3], o[:, 3:6], o[:, 16:20], cfg), cfg.weights)
        np.testing.assert_allclose(r, base, atol=1e-12)
