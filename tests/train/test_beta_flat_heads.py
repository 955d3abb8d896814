"""scripts/beta_flat_heads.py: which Beta heads it counts as flat, which rollouts as standing
still, and its report on a trained checkpoint."""

import numpy as np
import pytest

from salamander.constants import OMEGA_MAX


@pytest.fixture(scope="module")
def script(import_script):
    return import_script("beta_flat_heads")


def test_flat_heads_counts_one_flat_parameter_and_two_per_leg_and_leaves_the_spine_out(script):
    # softplus(-10) = 4.5e-5 (flat), softplus(3) = 3.05; legs LF, LH, RF, RH, then the spine
    alpha = [-10.0, -10.0, 3.0, -10.0, -10.0]
    beta = [-10.0, 3.0, -10.0, 3.0, -10.0]
    one, both = script.flat_heads(np.array([[alpha, beta]]))
    assert (one, both) == (0.75, 0.25)  # LH, RF, RH at a bound; LF uniform; the spine not counted


def test_a_head_just_above_the_flat_line_is_not_flat(script):
    # softplus(x) = FLAT at x = log(exp(FLAT) - 1) = -4.600; -4.5 lies above it
    raw = np.array([[[-4.5] * 5, [-4.7] * 5]])
    assert script.flat_heads(raw) == (1.0, 0.0)


def test_a_rollout_stands_still_when_its_legs_stop_over_the_last_window(script):
    omega = np.zeros((3, 10, 5))
    omega[0, :, 4] = OMEGA_MAX  # only the spine moves
    omega[1, :, :4] = 0.1 * OMEGA_MAX  # slow legs, above the 0.05 line
    omega[2, :6, :4] = OMEGA_MAX  # walked, then stopped for the last 4 steps
    assert script.stopped_rollouts(omega, window=4) == 2
    assert script.stopped_rollouts(omega, window=5) == 1  # robot 2's window reaches a moving step


def test_it_reports_a_trained_beta_checkpoint(script, beta_policy, capsys):
    checkpoint = beta_policy.parent / "run" / "model_1.pt"
    assert script.main([str(checkpoint), "--episodes", "1", "--duration", "0.5"]) == 0
    line = capsys.readouterr().out
    assert "one head flat" in line and "of 22 rollouts stand still" in line


def test_a_checkpoint_read_with_another_distribution_is_refused(script, smoke_checkpoint, capsys):
    assert script.main([str(smoke_checkpoint), "--episodes", "1", "--duration", "0.5"]) == 2
    assert "not read with rsl-rl's Beta" in capsys.readouterr().err
