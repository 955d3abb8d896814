"""Watching a timer's measured period against the period the policy was trained with.

A policy trained at 0.1 s sees a different system when its loop runs slower (CPU load, a slow
/clock): the phase increments and pose changes per step grow. Nodes feed every tick here and
warn when the mean period over a window drifts beyond a tolerance.
"""

from collections import deque


class PeriodMonitor:
    """Mean of the last `window` periods; `tick` reports it when it is off by > `tolerance`."""

    def __init__(self, nominal: float, tolerance: float, window: int = 20):
        if nominal <= 0 or tolerance <= 0 or window < 1:
            raise ValueError("nominal and tolerance must be > 0, window >= 1")
        self.nominal, self.tolerance = nominal, tolerance
        self._periods: deque[float] = deque(maxlen=window)
        self._last: float | None = None

    def tick(self, now: float) -> float | None:
        """Record a tick at `now` [s]; the drifting mean period once per full window, else None.

        A clock that jumps back restarts the measurement instead of counting a negative period.
        """
        last, self._last = self._last, now
        if last is None or now < last:
            self._periods.clear()
            return None
        self._periods.append(now - last)
        if len(self._periods) < self._periods.maxlen:
            return None
        mean = sum(self._periods) / len(self._periods)
        self._periods.clear()
        return mean if abs(mean - self.nominal) > self.tolerance else None


class ControlSchedule:
    """When the next control period is due, driven by the arrival of its input.

    The policy acts once per period on the pose at the period boundary, as in training. A timer
    with its own phase makes that pose wait for the timer (up to a whole pose interval, plus the
    executor's delay); here the first input at or past the boundary makes the period due at
    once (`on_input`), and a watchdog (`on_timer`, called often) makes it due `grace` seconds
    late when no input comes, so the stale-input path still runs once per period.
    """

    def __init__(self, period: float, grace: float):
        if period <= 0 or grace < 0:
            raise ValueError(f"period must be > 0 and grace >= 0, got {period}, {grace}")
        self.period, self.grace = period, grace
        self._next: float | None = None
        self._eps = 1e-6 * period  # stamps that are multiples of the pose period, in floating point

    def on_input(self, stamp: float, now: float) -> bool:
        """An input measured at `stamp` arrived at clock time `now`: True if it starts a period.

        The later of the two counts. Under sim time the clock may reach a node after the input
        of the same instant (its stamp says the boundary is reached); an input delayed in
        transport must not put the schedule behind the clock its watchdog runs on, which would
        look like a clock jumping back and start a period on every input.
        """
        return self._due(max(stamp, now), 0.0)

    def on_timer(self, now: float) -> bool:
        """Watchdog at `now`: True if a period is `grace` overdue without an input."""
        return self._due(now, self.grace)

    def _due(self, now: float, late: float) -> bool:
        if self._next is not None and now < self._next - self.period - self._eps:
            self._next = None  # the clock jumped back (a restarted simulation): start again
        if self._next is not None and now < self._next + late - self._eps:
            return False
        if self._next is None or now - self._next >= self.period - self._eps:
            self._next = now + self.period  # first period, or a stall: restart the grid here
        else:
            self._next += self.period
        return True
