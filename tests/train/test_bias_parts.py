"""scripts/bias_parts.py: a policy with a constant bias on one part's action."""

import argparse
from pathlib import Path

import numpy as np
import pytest


@pytest.fixture(scope="module")
def script(import_script):
    return import_script("bias_parts")


SHIPPED = Path(__file__).resolve().parents[2] / "policies" / "default"


def test_pairs_name_the_part_and_the_bias(script):
    assert script.parse_biases("RF:-0.1, S:0.05") == [(2, -0.1), (4, 0.05)]


@pytest.mark.parametrize("text", ["XX:0.1", "RF", "RF:abc", "RF:nan", "RF:3", ","])
def test_bad_pairs_are_refused(script, text):
    with pytest.raises(argparse.ArgumentTypeError):
        script.parse_biases(text)


def test_only_the_named_part_moves_and_the_bound_holds(script):
    def policy(obs):
        return np.array([[0.25, -0.5, 0.9, 0.0, -0.95]] * len(obs), dtype=np.float32)

    policy.action_space = "phase"
    obs = np.zeros((2, 20), dtype=np.float32)
    raised = script.with_bias(policy, 2, 0.3)(obs)
    np.testing.assert_allclose(raised[:, [0, 1, 3, 4]], [[0.25, -0.5, 0.0, -0.95]] * 2)
    np.testing.assert_allclose(raised[:, 2], 1.0)  # 0.9 + 0.3 clipped to the bound
    lowered = script.with_bias(policy, 4, -0.2)(obs)
    np.testing.assert_allclose(lowered[:, 4], -1.0)
    assert script.with_bias(policy, 4, -0.2).action_space == "phase"


def test_a_zero_bias_repeats_the_policy_alone(script, capsys):
    """Each row rolls out from the same starts, so a bias of 0 gives the policy's own row."""
    assert script.main(["--checkpoint", str(SHIPPED), "--gait", "11", "--bias", "RF:0",
                        "--episodes", "2", "--duration", "6"]) == 0
    rows = [line for line in capsys.readouterr().out.splitlines() if line.startswith("| ")][2:]
    assert len(rows) == 2
    assert rows[0].split("|")[2:] == rows[1].split("|")[2:]
