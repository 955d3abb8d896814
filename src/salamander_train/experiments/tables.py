"""Markdown tables of the report: measured values from the records beside the paper's.

Cells are formatted here only; the values come from experiment_analysis (measured) and
paper_values (the paper's). A method without a record gets "—" cells, never a number.
"""

from collections.abc import Sequence

from salamander.gaits import CATEGORIES, GAITS
from salamander_train.equivariance import ELEMENTS
from salamander_train.experiments.analysis import category_stats, metric, rewards
from salamander_train.experiments.data import METHODS, Record
from salamander_train.experiments.paper_values import (
    DEVIATION_ANGLE_GAITS,
    DEVIATION_DISTANCE_GAITS,
    PAPER_DEVIATION,
    PAPER_REWARD,
    PAPER_REWARD_CATEGORY,
)

REWARD_METHODS: tuple[str, ...] = ("wo_aug", "wo_cov", "ours")
"""Table "efficiency" rows, in the paper's order."""

DEVIATION_METHODS: tuple[str, ...] = ("e2e", "ours")
DASH = "—"


def num(x: float | None, digits: int = 2) -> str:
    """A number as the paper prints it, or a dash for a missing value."""
    return DASH if x is None else f"{x:.{digits}f}"


def pm(stat: dict | tuple | None, digits: int = 2) -> str:
    """`mean ± std` from {mean, std} or (mean, std)."""
    if stat is None:
        return DASH
    mean, std = (stat["mean"], stat["std"]) if isinstance(stat, dict) else stat
    return f"{mean:.{digits}f} ± {std:.{digits}f}"


def table(head: Sequence[str], rows: Sequence[Sequence[str]]) -> str:
    """A Markdown table."""
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    lines += ["| " + " | ".join(row) + " |" for row in rows]
    return "\n".join(lines)


def label(method: str, groups: dict[str, list[Record]]) -> str:
    """The paper's label of `method`, marked † where any of its records is a stand-in."""
    stand_in = any(r.manifest["stand_in"] for r in groups.get(method, []))
    return METHODS[method] + (" †" if stand_in else "")


def measured_rewards(groups: dict[str, list[Record]]) -> dict[str, dict[int, float]]:
    """{method: {gait: cumulative reward}} for the methods of Table "efficiency" that have records."""
    return {m: rewards(groups[m]) for m in REWARD_METHODS if m in groups}


def reward_table(groups: dict[str, list[Record]]) -> str:
    """Table "efficiency", per gait: paper and measured, side by side per method."""
    ours = measured_rewards(groups)
    head = ["gait", "category"] + [f"{label(m, groups)} {src}" for m in REWARD_METHODS
                                   for src in ("paper", "measured")]
    rows = []
    for g in GAITS:
        cells = [str(g.number), g.category]
        for m in REWARD_METHODS:
            cells += [num(PAPER_REWARD[m][g.number]), num(ours.get(m, {}).get(g.number))]
        rows.append(cells)
    return table(head, rows)


def category_table(groups: dict[str, list[Record]]) -> str:
    """Table "efficiency", per category: mu_R and sigma_R^2, paper and measured."""
    stats = {m: category_stats(v) for m, v in measured_rewards(groups).items()}
    head = ["category", "method", "μ_R paper", "μ_R measured", "σ_R² paper", "σ_R² measured"]
    rows = []
    for c in CATEGORIES:
        for m in REWARD_METHODS:
            mu, var = stats.get(m, {}).get(c, (None, None))
            p_mu, p_var = PAPER_REWARD_CATEGORY[m][c]
            rows.append([c, label(m, groups), num(p_mu), num(mu), num(p_var), num(var)])
    return table(head, rows)


def deviation_table(groups: dict[str, list[Record]]) -> str:
    """Table "e2e": deviation angle (translations) and distance (rotations), mean ± std."""
    head = ["gait", "metric"] + [f"{label(m, groups)} {src}" for m in DEVIATION_METHODS
                                 for src in ("paper", "measured")]
    rows = []
    for gaits, key, unit in ((DEVIATION_ANGLE_GAITS, "deviation_angle_deg", "angle [°]"),
                             (DEVIATION_DISTANCE_GAITS, "deviation_distance_m", "distance [m]")):
        for g in gaits:
            cells = [str(g), unit]
            for m in DEVIATION_METHODS:
                measured = metric(groups[m], "deviation", g, key) if m in groups else None
                cells += [pm(PAPER_DEVIATION[m][g]), pm(measured)]
            rows.append(cells)
    return table(head, rows)


def equivariance_table(records: Sequence[Record]) -> str:
    """Mean ||pi(g > s) - g > pi(s)|| per element and record, relative error in brackets."""
    head = ["record", "method", "states", "E‖π(s)‖"] + [f"{g.name}: mean (relative)" for g in ELEMENTS]
    rows = []
    for r in records:
        eq = r.equivariance
        cells = [r.path.name, METHODS[r.method], str(eq["states"]), num(eq["action_norm"], 3)]
        for g in ELEMENTS:
            e = eq["elements"][g.name]
            cells.append(f"{e['mean']:.3f} ({100 * e['relative']:.1f} %)")
        rows.append(cells)
    return table(head, rows)


def _stages(begun: list[int] | None) -> str:
    """The stages a record's checkpoint had begun; "not recorded" for records older than the field."""
    if begun is None:
        return "not recorded"
    return ", ".join(map(str, begun)) or "none"


def provenance_table(records: Sequence[Record]) -> str:
    """Where every number came from: run, checkpoint, budget, preset and rollout protocol."""
    head = ["record", "method", "stand-in", "seed", "run", "checkpoint", "iterations", "env steps",
            "episodes", "train wall-clock [s]", "preset", "stages begun (from update)",
            "protocol (reward; deviation; figures)", "rollout seed", "recorded"]
    rows = []
    for r in records:
        run, tr, p = r.manifest["run"], r.manifest["training"], r.manifest["protocol"]
        overrides = ", ".join(f"{k}={v}" for k, v in tr["preset_overrides"].items())
        rows.append([
            r.path.name, METHODS[r.method], "yes" if r.manifest["stand_in"] else "no", str(tr["seed"]),
            f"`{run['dir']}`", run["checkpoint"], f"{run['iterations']:,}", f"{run['env_steps']:,}",
            f"{run['episodes']:,.0f}", f"{run['wall_clock_s']:,.0f}",
            tr["preset"] + (f" ({overrides})" if overrides else ""),
            _stages(tr.get("stages_in_effect")),
            f"{p['episodes_reward']} × {p['duration_reward']:g} s; {p['episodes_dev']} × "
            f"{p['duration_dev']:g} s; {p['duration_figures']:g} s, {p['segment']:g} s/segment",
            str(p["seed"]), r.manifest["recorded_at"]])
    return table(head, rows)
