"""A piecewise-constant learning rate for rsl-rl's PPO with `schedule: fixed`.

rsl-rl-lib's PPO knows two schedules: `fixed` (the optimizer keeps the rate it was built with)
and `adaptive` (KL-targeted). A preset's `ppo.learning_rate_steps` adds rate changes at given
updates to the fixed one: the rate is `ppo.learning_rate` before the first step's update and the
step's `learning_rate` from that update on. It is applied by wrapping the algorithm's `update`,
so rsl-rl's runner, logger and checkpoints are used as they are; the rate is set from the update
index before every update, so a resumed run (whose optimizer state holds the rate it was saved
with) follows the same schedule as an uninterrupted one.
"""

from collections.abc import Callable, Sequence
from dataclasses import dataclass


@dataclass(frozen=True)
class LearningRateStep:
    """From update `update` on (0-based, as the checkpoints count), the learning rate is
    `learning_rate`.
    """

    update: int
    learning_rate: float

    def validate(self):
        if self.update < 1:
            yield "update", f"must be >= 1 (update 0 uses ppo.learning_rate), got {self.update}"
        if self.learning_rate <= 0:
            yield "learning_rate", f"must be > 0, got {self.learning_rate}"


def steps_problem(steps: Sequence[LearningRateStep]) -> str | None:
    """What is wrong with a list of steps (None: usable): their updates must increase."""
    updates = [s.update for s in steps]
    if any(b <= a for a, b in zip(updates, updates[1:], strict=False)):
        return f"updates must increase, got {updates}"
    return None


def rate_at(update: int, base: float, steps: Sequence[LearningRateStep]) -> float:
    """The learning rate of update `update`."""
    rate = base
    for step in steps:
        if update >= step.update:
            rate = step.learning_rate
    return rate


class LearningRateSteps:
    """Sets the algorithm's learning rate before each of its updates.

    `first_update` is the index of the next update the runner performs (0 for a new run, the
    checkpoint's iteration + 1 for a resumed one); each call of the wrapped `update` is the next.
    """

    def __init__(self, alg, base: float, steps: Sequence[LearningRateStep], first_update: int):
        self.alg, self.base, self.steps = alg, base, tuple(steps)
        self.next_update = first_update
        self._update: Callable[[], dict] = alg.update
        alg.update = self.update

    def update(self) -> dict:
        rate = rate_at(self.next_update, self.base, self.steps)
        self.alg.learning_rate = rate
        for group in self.alg.optimizer.param_groups:
            group["lr"] = rate
        self.next_update += 1
        return self._update()
