import pytest

from salamander.timing import PeriodMonitor


def test_on_time_ticks_report_nothing():
    m = PeriodMonitor(0.1, 0.01, window=4)
    assert all(m.tick(0.1 * k) is None for k in range(20))


def test_slow_ticks_report_the_mean_once_per_window():
    m = PeriodMonitor(0.1, 0.01, window=4)
    reports = [m.tick(0.12 * k) for k in range(9)]
    assert [r is not None for r in reports] == [False] * 4 + [True] + [False] * 3 + [True]
    assert reports[4] == pytest.approx(0.12)


def test_clock_jump_back_restarts_the_window():
    m = PeriodMonitor(0.1, 0.01, window=2)
    m.tick(5.0)
    m.tick(5.2)
    assert m.tick(0.0) is None  # would otherwise be a negative period
    assert m.tick(0.1) is None
    assert m.tick(0.2) is None
