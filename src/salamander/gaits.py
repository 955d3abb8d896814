"""The paper's repertoire of 22 gait commands and the command vector [v*_x, v*_y, omega*]."""

import math
from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Gait:
    """One gait command: heading psi* (None = no translation) and turn omega* in {-1, 0, 1}."""

    number: int
    name: str
    category: str
    heading: float | None
    turn: int


_PI = math.pi
GAITS: tuple[Gait, ...] = (
    Gait(1, "forward", "linear", 0.0, 0),
    Gait(2, "backward", "linear", _PI, 0),
    Gait(3, "left_lateral", "lateral", _PI / 2, 0),
    Gait(4, "right_lateral", "lateral", 3 * _PI / 2, 0),
    Gait(5, "clockwise_rotational", "rotational", None, -1),
    Gait(6, "counterclockwise_rotational", "rotational", None, 1),
    Gait(7, "forward_clockwise_curved", "curved", 0.0, -1),
    Gait(8, "forward_counterclockwise_curved", "curved", 0.0, 1),
    Gait(9, "backward_clockwise_curved", "curved", _PI, -1),
    Gait(10, "backward_counterclockwise_curved", "curved", _PI, 1),
    Gait(11, "forward_left_diagonal", "diagonal", _PI / 4, 0),
    Gait(12, "backward_left_diagonal", "diagonal", 3 * _PI / 4, 0),
    Gait(13, "backward_right_diagonal", "diagonal", 5 * _PI / 4, 0),
    Gait(14, "forward_right_diagonal", "diagonal", 7 * _PI / 4, 0),
    Gait(15, "forward_left_oblique_1", "oblique_1", _PI / 8, 0),
    Gait(16, "backward_left_oblique_1", "oblique_1", 7 * _PI / 8, 0),
    Gait(17, "backward_right_oblique_1", "oblique_1", 9 * _PI / 8, 0),
    Gait(18, "forward_right_oblique_1", "oblique_1", 15 * _PI / 8, 0),
    Gait(19, "forward_left_oblique_2", "oblique_2", 3 * _PI / 8, 0),
    Gait(20, "backward_left_oblique_2", "oblique_2", 5 * _PI / 8, 0),
    Gait(21, "backward_right_oblique_2", "oblique_2", 11 * _PI / 8, 0),
    Gait(22, "forward_right_oblique_2", "oblique_2", 13 * _PI / 8, 0),
)
"""Table "Repertoire of 22 Representative Gait Commands", in gait-number order."""

CATEGORIES: tuple[str, ...] = tuple(dict.fromkeys(g.category for g in GAITS))
"""The seven categories in the paper's order."""

CUSTOM_GAIT = 0
"""Gait number of an explicit (heading, turn) command; no heading and no turn means STOP."""


def gait(number: int) -> Gait:
    """Return repertoire gait `number` (1..22), or raise ValueError naming the valid range."""
    if not 1 <= number <= len(GAITS):
        raise ValueError(f"gait {number} is not in the repertoire 1..{len(GAITS)}")
    return GAITS[number - 1]


def find_gait(text: str) -> Gait:
    """Repertoire gait by number ('3') or name ('left_lateral', any case); ValueError otherwise.

    What a person types at a command line: the names are the ones of this table, so every tool
    that accepts a gait by name accepts the same names.
    """
    key = text.strip().lower()
    if key.isdigit():
        return gait(int(key))
    for g in GAITS:
        if g.name == key:
            return g
    raise ValueError(f"unknown gait {text!r}: a number 1..{len(GAITS)} or a name of the repertoire")


def gaits_in(category: str) -> tuple[Gait, ...]:
    """Gaits of one category, in gait-number order."""
    return tuple(g for g in GAITS if g.category == category)


def command_vector(heading: float | None, turn: int) -> np.ndarray:
    """The paper's command [cos psi*, sin psi*, omega*]; [0, 0] translation when heading is None."""
    if turn not in (-1, 0, 1):
        raise ValueError(f"turn must be -1, 0 or 1, got {turn}")
    if heading is None:
        return np.array([0.0, 0.0, float(turn)])
    if not math.isfinite(heading):
        raise ValueError(f"heading must be finite, got {heading}")
    return np.array([math.cos(heading), math.sin(heading), float(turn)])


def is_stop(command: np.ndarray) -> bool:
    """A command with no translation and no turn: the phases hold still."""
    return bool(np.all(np.asarray(command) == 0.0))


COMMAND_TABLE = np.stack([command_vector(g.heading, g.turn) for g in GAITS])
"""(22, 3) command vectors, row i is gait i + 1."""
