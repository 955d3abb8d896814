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
