"""The episode sampler: uniform phases, categories shuffled and traversed, one command per episode.

`paper` is the paper's sampler: one of the category's repertoire commands, drawn uniformly.
`continuous` keeps the categories' shares and the rotational and curved commands, and gives a
translational category's episode a heading drawn uniformly on the circle (turn 0, the custom gait
number 0), so that the policy also learns the headings between the 22; the 22 stay the
evaluation set.
"""

import numpy as np

from salamander.constants import NUM_PHASES
from salamander.gaits import CATEGORIES, COMMAND_TABLE, CUSTOM_GAIT, GAITS, command_vector
from salamander.state import copy_arrays, restore_arrays

_GAITS_BY_CATEGORY = [np.array([g.number for g in GAITS if g.category == c]) for c in CATEGORIES]

COMMAND_MODES = ("paper", "continuous")
"""`env.commands`: the paper's 22 commands, or any heading for the translational categories."""

TRANSLATIONAL_CATEGORIES = tuple(c for c in CATEGORIES
                                 if all(g.heading is not None and g.turn == 0 for g in GAITS
                                        if g.category == c))
"""Categories whose commands translate without turning (linear, lateral, diagonal, oblique_1/2)."""

_TRANSLATIONAL = np.array([c in TRANSLATIONAL_CATEGORIES for c in CATEGORIES])


class EpisodeSampler:
    """Per robot, a shuffled order of the seven categories that each reset walks through."""

    def __init__(self, num: int, rng: np.random.Generator, commands: str = "paper"):
        if commands not in COMMAND_MODES:
            raise ValueError(f"commands must be one of {', '.join(COMMAND_MODES)}, got {commands!r}")
        self.rng = rng
        self.continuous = commands == "continuous"
        self.order = np.stack([rng.permutation(len(CATEGORIES)) for _ in range(num)])
        self.cursor = np.zeros(num, dtype=np.int64)

    def sample(self, ids: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Initial phases (k, 5), gait numbers (k,) and command vectors (k, 3) for robots `ids`."""
        ids = np.asarray(ids)
        phase = self.rng.uniform(0.0, 2.0 * np.pi, size=(len(ids), NUM_PHASES))
        gait = np.empty(len(ids), dtype=np.int64)
        command = np.empty((len(ids), 3))
        for k, i in enumerate(ids):
            if self.cursor[i] == len(CATEGORIES):
                self.order[i] = self.rng.permutation(len(CATEGORIES))
                self.cursor[i] = 0
            category = self.order[i, self.cursor[i]]
            if self.continuous and _TRANSLATIONAL[category]:
                gait[k] = CUSTOM_GAIT
                command[k] = command_vector(float(self.rng.uniform(0.0, 2.0 * np.pi)), 0)
            else:
                gait[k] = self.rng.choice(_GAITS_BY_CATEGORY[category])
                command[k] = COMMAND_TABLE[gait[k] - 1]
            self.cursor[i] += 1
        return phase, gait, command

    def state_dict(self) -> dict:
        """The category orders and cursors; the random generator's state is its owner's to save."""
        return copy_arrays(self, ("order", "cursor"))

    def load_state_dict(self, state: dict, where: str = "sampler") -> None:
        restore_arrays(self, state, ("order", "cursor"), where)
