import math

import numpy as np
import pytest

from salamander.command import parse_gait_command


@pytest.mark.parametrize(("gait", "expected"), [
    (1, [1.0, 0.0, 0.0]),
    (2, [-1.0, 0.0, 0.0]),
    (4, [0.0, -1.0, 0.0]),
    (5, [0.0, 0.0, -1.0]),
    (6, [0.0, 0.0, 1.0]),
    (11, [math.sqrt(0.5), math.sqrt(0.5), 0.0]),
])
def test_repertoire_gaits_ignore_the_custom_fields(gait, expected):
    vector, reason = parse_gait_command(gait, True, 2.0, 0)
    assert reason is None
    np.testing.assert_allclose(vector, expected, atol=1e-12)


def test_custom_translation_and_turn():
    vector, reason = parse_gait_command(0, True, math.pi / 2, 1)
    assert reason is None
    np.testing.assert_allclose(vector, [0.0, 1.0, 1.0], atol=1e-12)


def test_custom_without_translation_or_turn_is_stop():
    vector, reason = parse_gait_command(0, False, 1.0, 0)
    assert reason is None
    assert np.array_equal(vector, [0.0, 0.0, 0.0])


@pytest.mark.parametrize(("fields", "words"), [
    ((99, False, 0.0, 0), "gait 99"),
    ((23, False, 0.0, 0), "gait 23"),
    ((1, False, math.nan, 0), "not finite"),
    ((0, True, math.inf, 0), "not finite"),
    ((0, False, math.nan, 0), "not finite"),
    ((1, False, 0.0, 5), "turn 5"),
    ((0, False, 0.0, -2), "turn -2"),
])
def test_invalid_commands_give_a_reason(fields, words):
    vector, reason = parse_gait_command(*fields)
    assert vector is None
    assert words in reason
