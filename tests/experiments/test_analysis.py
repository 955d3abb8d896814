"""Numbers the report derives: category statistics against the paper's own table, pooling, the
phase range on a circle, curve smoothing on an x window, resumed TensorBoard logs, curve columns."""

import numpy as np
import pytest

from salamander_train.experiments.analysis import category_stats, pooled
from salamander_train.experiments.paper_values import PAPER_REWARD, PAPER_REWARD_CATEGORY
from salamander_train.experiments.record import curve_columns
from salamander_train.metrics import circular_span
from salamander_train.tb_scalars import Series, read_all_scalars, smooth_over


@pytest.mark.parametrize("method", ["wo_aug", "wo_cov", "ours"])
def test_category_stats_reproduce_the_papers_printed_values(method):
    stats = category_stats(PAPER_REWARD[method])
    for category, (mu, var) in PAPER_REWARD_CATEGORY[method].items():
        # inputs are printed to 0.01, so the recomputed values carry that rounding
        assert stats[category][0] == pytest.approx(mu, abs=0.0051)
        assert stats[category][1] == pytest.approx(var, abs=0.02)


def test_category_variance_is_ddof_1():
    # linear, Ours: 13.76 and 13.94 -> mean 13.85, (0.09^2 + 0.09^2) / (2 - 1) = 0.0162
    assert category_stats({1: 13.76, 2: 13.94})["linear"] == pytest.approx((13.85, 0.0162))


def test_pooled_is_the_statistic_of_all_rollouts():
    # seeds with rollouts {1, 1} and {3, 3}: all four -> mean 2, population std 1
    assert pooled([{"mean": 1.0, "std": 0.0}, {"mean": 3.0, "std": 0.0}]) == {"mean": 2.0, "std": 1.0}
    assert pooled([{"mean": 5.0, "std": 2.0}]) == {"mean": 5.0, "std": 2.0}


def test_circular_span():
    assert circular_span(np.array([[0.1], [0.2], [6.2]]))[0] == pytest.approx(0.2 + 2 * np.pi - 6.2)
    assert circular_span(np.array([[1.0], [2.0]]))[0] == pytest.approx(1.0)
    full = np.linspace(0, 2 * np.pi, 40, endpoint=False)[:, None]
    assert circular_span(full)[0] == pytest.approx(2 * np.pi - 2 * np.pi / 40)


def test_smooth_over_an_x_window():
    x, v = np.array([0.0, 1.0, 2.0, 10.0]), np.array([1.0, 3.0, 5.0, 7.0])
    mean, std = smooth_over(x, v, 2.0)  # windows (x - 2, x]: {1}, {1,3}, {3,5}, {7}
    assert mean.tolist() == [1.0, 2.0, 4.0, 7.0] and std.tolist() == [0.0, 1.0, 1.0, 0.0]


def test_resumed_logs_keep_the_latest_value_per_step(tmp_path):
    from torch.utils.tensorboard import SummaryWriter

    first = SummaryWriter(str(tmp_path))
    for i in range(5):
        first.add_scalar("Train/mean_reward", float(i), i)
    first.close()
    second = SummaryWriter(str(tmp_path))  # resumed from the checkpoint of iteration 1
    for i in range(2, 4):
        second.add_scalar("Train/mean_reward", 10.0 + i, i)
    second.close()
    s = read_all_scalars(tmp_path)["Train/mean_reward"]
    assert s.steps.tolist() == [0, 1, 2, 3, 4] and s.values.tolist() == [0.0, 1.0, 12.0, 13.0, 4.0]


def test_curve_columns_stop_at_the_recorded_checkpoint():
    scalars = {"Train/mean_reward": Series(np.array([0, 1, 2, 3]), np.array([10.0, 11.0, 12.0, 13.0]),
                                           np.array([0.5, 1.5, 2.5, 3.5])),
               "Episode/total": Series(np.array([1, 3]), np.array([11.5, 13.5]), np.array([7.0, 9.0]))}
    cols = curve_columns(scalars, last_iteration=2, steps_per_iteration=100)
    assert cols["iteration"].tolist() == [0, 1, 2] and cols["env_steps"].tolist() == [100, 200, 300]
    assert cols["Train/mean_reward"].tolist() == [0.5, 1.5, 2.5]
    assert np.isnan(cols["Episode/total"][0]) and cols["Episode/total"][1] == 7.0
    assert cols["wall_time"].tolist() == [10.0, 11.5, 12.0]
    assert list(cols)[:4] == ["iteration", "env_steps", "wall_time", "Train/mean_reward"]


def test_wins_and_compare():
    from salamander_train.experiments.text import compare, wins

    values = {"ours": {1: 3.0, 2: 1.0, 3: 5.0}, "a": {1: 2.0, 2: 2.0, 3: 5.0}, "b": {1: 0.0, 2: 0.0, 3: 1.0}}
    assert wins(values, "ours") == (1, 3)  # gait 3 ties with a: not a win
    assert wins(values, "ours", lower_is_better=True) == (0, 3)
    assert compare(1.0, 2.0) == "lower than" and compare(2.0, 1.0, "wider", "narrower") == "wider"
