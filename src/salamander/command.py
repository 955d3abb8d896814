"""Validation of a gait command as it arrives from outside (the `gait_command` topic).

Anything a user can type into `ros2 topic pub` reaches the policy node, so every field is
checked here, and a bad command yields a reason instead of an exception: the node logs the
reason and keeps the last valid command in force (docs/INTERFACES.md).
"""

import math

import numpy as np

from salamander.gaits import CUSTOM_GAIT, GAITS, command_vector, gait


def parse_gait_command(number: int, translate: bool, heading: float,
                       turn: int) -> tuple[np.ndarray | None, str | None]:
    """Return (command vector [v*_x, v*_y, omega*], None) or (None, reason it was rejected).

    Gait 1..22 takes (psi*, omega*) from the repertoire; gait 0 takes them from the fields
    (heading only when `translate`). A non-finite heading or a turn outside -1..1 is rejected
    for every gait, even where the field is unused: such a message was not meant as it reads.
    """
    if not math.isfinite(heading):
        return None, f"heading {heading} is not finite"
    if turn not in (-1, 0, 1):
        return None, f"turn {turn} is not -1, 0 or 1"
    if number == CUSTOM_GAIT:
        return command_vector(heading if translate else None, turn), None
    if not 1 <= number <= len(GAITS):
        return None, f"gait {number} is not 0 (custom) or in the repertoire 1..{len(GAITS)}"
    g = gait(number)
    return command_vector(g.heading, g.turn), None
