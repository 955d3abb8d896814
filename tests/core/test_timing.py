import numpy as np
import pytest

from salamander.timing import ControlSchedule, PeriodMonitor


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


def test_schedule_is_due_on_the_first_input_at_each_boundary():
    s = ControlSchedule(0.1, 0.05)
    poses = [round(0.01 * k, 2) for k in range(31)]  # 100 Hz poses, 0.00 .. 0.30 s
    due = [t for t in poses if s.on_input(t, t - 0.004)]  # the clock a little behind the stamps
    assert due == [0.0, 0.1, 0.2, 0.3]


def test_schedule_watchdog_fires_grace_late_without_inputs_and_keeps_the_grid():
    s = ControlSchedule(0.1, 0.05)
    assert s.on_input(1.0, 1.0)
    assert not s.on_timer(1.12) and s.on_timer(1.15)  # 1.1 boundary, 0.05 late
    assert not s.on_input(1.19, 1.19)
    assert s.on_input(1.2, 1.2)  # back on the grid of the inputs


def test_schedule_restarts_after_a_stall_and_after_the_clock_jumps_back():
    s = ControlSchedule(0.1, 0.05)
    assert s.on_input(1.0, 1.0)
    assert s.on_input(1.73, 1.73)  # stalled past several boundaries: one tick now, a new grid
    assert not s.on_input(1.8, 1.8) and s.on_input(1.83, 1.83)
    assert s.on_input(0.2, 0.2)  # a restarted simulation
    assert not s.on_input(0.25, 0.25) and s.on_input(0.3, 0.3)


def test_schedule_rejects_bad_settings():
    with pytest.raises(ValueError, match="period"):
        ControlSchedule(0.0, 0.05)


def test_inputs_delayed_in_transport_still_start_one_period_per_period():
    """Poses stamped 150 ms before the clock (a slow relay) with the watchdog running: one period
    per 0.1 s, never one per pose (which would fill the pose stack twice as fast as training).
    """
    s = ControlSchedule(0.1, 0.05)
    ticks = []
    for k in range(300):  # 3 s of 100 Hz poses and 50 Hz watchdog calls
        now = round(0.01 * k, 2)
        if s.on_input(now - 0.15, now):
            ticks.append(now)
        if k % 2 == 0 and s.on_timer(now):
            ticks.append(now)
    assert len(ticks) == 30
    np.testing.assert_allclose(np.diff(ticks), 0.1, atol=1e-9)
