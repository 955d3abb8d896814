"""Numbers derived from records for the report: pooled statistics, category statistics, smoothed
training curves, phase spans, gait periods.

Pure functions of the recorded JSONs and arrays, so the report's tables, figures and sentences
all quote the same values and tests can check them against hand-computed ones.
"""

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from salamander.constants import NUM_LEGS
from salamander.gaits import CATEGORIES, gaits_in
from salamander_train.experiments.data import Record
from salamander_train.experiments.paper_values import PAPER_CURVE_WINDOW_EPISODES
from salamander_train.metrics import circular_span
from salamander_train.tb_scalars import smooth_over


def by_method(records: Sequence[Record]) -> dict[str, list[Record]]:
    """Records grouped by method, in the order given (load_records sorts them)."""
    groups: dict[str, list[Record]] = {}
    for r in records:
        groups.setdefault(r.method, []).append(r)
    return groups


def pooled(stats: Sequence[dict]) -> dict[str, float]:
    """Mean and population std over the union of equally sized groups given as {mean, std}.

    With one seed this is that seed's numbers; with several it is exactly the statistic of all
    their rollouts together, since each record holds the same number of rollouts per gait.
    """
    means = np.array([s["mean"] for s in stats], dtype=float)
    second = np.array([s["std"] ** 2 + s["mean"] ** 2 for s in stats], dtype=float)
    mean = float(means.mean())
    return {"mean": mean, "std": float(np.sqrt(max(second.mean() - mean**2, 0.0)))}


def metric(records: Sequence[Record], doc: str, gait: int, key: str) -> dict[str, float] | None:
    """Pooled {mean, std} of `key` for `gait` in eval_reward ('reward') or eval_deviation ('deviation')."""
    entries = [r.gait_entry(r.eval_reward if doc == "reward" else r.eval_deviation, gait)[key]
               for r in records]
    return None if any(e is None for e in entries) else pooled(entries)


FIRST_UPDATES, LAST_UPDATES = slice(0, 50), slice(-50, None)  # what "at the start / end" averages


def curve_mean(record: Record, tag: str, window: slice) -> float:
    """A training curve's mean over `window` of its logged updates (NaN when the run did not log it)."""
    values = record.curves.get(tag)
    if values is None or not np.isfinite(values[window]).any():
        return float("nan")
    return float(np.nanmean(values[window]))


def rewards(records: Sequence[Record]) -> dict[int, float]:
    """Cumulative reward per gait (mean over repetitions and seeds) from the eval_reward records."""
    numbers = [g["gait"] for g in records[0].eval_reward["gaits"]]
    return {n: metric(records, "reward", n, "cumulative_reward")["mean"] for n in numbers}


def category_stats(values: dict[int, float]) -> dict[str, tuple[float, float]]:
    """{category: (mu_R, sigma_R^2)} over the category's gaits, sigma_R^2 with ddof 1.

    ddof 1 is what reproduces the paper's printed variances from its printed per-gait rewards
    (e.g. linear, Ours: 13.76 and 13.94 -> 0.0162, printed 0.02).
    """
    out = {}
    for category in CATEGORIES:
        v = [values[g.number] for g in gaits_in(category) if g.number in values]
        if len(v) == len(gaits_in(category)):
            out[category] = (float(np.mean(v)), float(np.var(v, ddof=1)))
    return out


@dataclass(frozen=True)
class Curve:
    """A training curve against episodes, smoothed over the paper's window."""

    label: str
    episodes: np.ndarray
    mean: np.ndarray
    std: np.ndarray

    def at(self, episodes: float) -> float:
        """The smoothed value at the last logged point at or before `episodes`."""
        i = int(np.searchsorted(self.episodes, episodes, side="right")) - 1
        return float(self.mean[max(i, 0)])


def curve(record: Record, tag: str, label: str,
          window: float = PAPER_CURVE_WINDOW_EPISODES) -> Curve | None:
    """`tag` of the record's curves.csv against episodes, trailing mean/std over `window` episodes."""
    if tag not in record.curves:
        return None
    values = record.curves[tag]
    keep = np.isfinite(values)
    if not keep.any():
        return None
    episodes = record.curves["env_steps"][keep] / record.manifest["run"]["episode_steps"]
    mean, std = smooth_over(episodes, values[keep], window)
    return Curve(label, episodes, mean, std)


def gait_phases(record: Record, gait: int, seconds: float) -> tuple[np.ndarray, np.ndarray] | None:
    """(t, phase) of the figure rollout of `gait` over its first `seconds` (None: no phases)."""
    if "phase" not in record.arrays:
        return None
    dt = float(record.arrays["dt"])
    i = int(np.flatnonzero(record.arrays["gaits"] == gait)[0])
    steps = min(round(seconds / dt), record.arrays["phase"].shape[1] - 1)
    phase = record.arrays["phase"][i, : steps + 1].astype(float)
    return np.arange(steps + 1) * dt, phase


def phase_spans(record: Record, gait: int, seconds: float) -> np.ndarray | None:
    """Arc [rad] each body part's phase sweeps in the second half of the first `seconds` of `gait`.

    The first half is left out as the transient from the random initial phases (the paper reads
    the range "after stabilization").
    """
    found = gait_phases(record, gait, seconds)
    if found is None:
        return None
    _, phase = found
    return circular_span(phase[len(phase) // 2:])


def segment_periods(record: Record) -> list[tuple[int, float]]:
    """(gait, leg rotation period [s]) per command of the transition rollout, second half of each.

    Period = 2 pi / the four legs' mean |net phase advance| per second, from the unwrapped recorded
    phases: the paper's legs rotate (Fig. "phase", ~5 s per turn); a leg that oscillates in place
    advances little net and shows a long period, inf if it does not advance at all.
    """
    if "sequence_phase" not in record.arrays:
        return []
    sequence = [int(g) for g in record.arrays["sequence"]]
    phase = np.unwrap(record.arrays["sequence_phase"].astype(float), axis=0)[:, :NUM_LEGS]
    dt = float(record.arrays["dt"])
    per = (len(phase) - 1) // len(sequence)
    out = []
    for k, g in enumerate(sequence):
        start, end = k * per + per // 2, (k + 1) * per
        rate = np.abs(phase[end] - phase[start]).mean() / max((end - start) * dt, dt)
        out.append((g, float(2 * np.pi / rate) if rate > 0 else float("inf")))
    return out
