"""The `eval` document as text: the per-gait Markdown table and the success-bar summary."""

import math

from salamander.gaits import CUSTOM_GAIT, command_vector, is_stop


def _number(value: float | None, digits: int) -> str:
    """A rounded JSON number; null is a value that was not finite (rollouts that diverged)."""
    return "nan" if value is None else f"{value:.{digits}f}"


def _cell(metric: dict | None, digits: int) -> str:
    if metric is None:
        return "-"
    return f"{_number(metric['mean'], digits)} ± {_number(metric['std'], digits)}"


def _extreme(per_leg: dict | None, pick) -> str:
    """The smallest or largest per-leg mean, with its leg (e.g. `0.91 RH`)."""
    if per_leg is None:
        return "-"
    finite = {k: v for k, v in per_leg.items() if v["mean"] is not None}
    if not finite:
        return "nan"
    leg = pick(finite, key=lambda k: finite[k]["mean"])
    return f"{finite[leg]['mean']:.2f} {leg}"


def _verdicts(doc: dict) -> list[str]:
    """Each row's verdict: the success block judges every command but STOP, in the rows' order
    (custom commands all have gait number 0, so the order and not the number pairs them).
    """
    judged = iter(doc["success"]["gaits"])
    return ["-" if is_stop(command_vector(g["heading_rad"], g["turn"]))
            else ("pass" if next(judged)["passed"] else "FAIL") for g in doc["gaits"]]


def _name(g: dict) -> str:
    """A repertoire gait's name; a custom command's heading in degrees and turn."""
    if g["gait"] != CUSTOM_GAIT:
        return g["name"]
    heading = "none" if g["heading_rad"] is None else f"{math.degrees(g['heading_rad']):.1f}°"
    return f"custom {heading} {g['turn']:+d}"


def markdown(doc: dict) -> str:
    """The JSON's per-gait metrics and verdicts as a Markdown table."""
    window = doc["cumulative_reward_window_s"]
    head = ["gait", "name", "category", "dev. angle [deg]", "at start instant [deg]", "body dir. error [deg]",
            "dev. dist. [m]", f"cum. reward ({window:g} s)", "speed [m/s]", "yaw rate [rad/s]",
            "progress [m]", "min leg cov.", "max rev. [1/s]", "bar"]
    rows = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for g, verdict in zip(doc["gaits"], _verdicts(doc), strict=True):
        cells = [str(g["gait"]), _name(g), g["category"], _cell(g["deviation_angle_deg"], 2),
                 _cell(g["deviation_angle_instant_deg"], 2), _cell(g["body_direction_error_deg"], 2),
                 _cell(g["deviation_distance_m"], 3), _cell(g["cumulative_reward"], 2),
                 _cell(g["speed_mps"], 4), _cell(g["yaw_rate_rps"], 4), _cell(g["progress_m"], 3),
                 _extreme(g["leg_coverage"], min), _extreme(g["leg_reversals_per_s"], max),
                 verdict]
        rows.append("| " + " | ".join(cells) + " |")
    return "\n".join(rows)


def success_lines(block: dict) -> str:
    """Human summary of the success block."""
    failed = ", ".join(map(str, block["failed_gaits"])) or "none"
    verdict = "MET" if block["meets_bar"] else "NOT MET"
    scope = "" if block["repertoire_complete"] else " (only part of the repertoire was evaluated)"
    quality = block["gait_quality"]
    q_failed = ", ".join(map(str, quality["failed_gaits"])) or "none"
    return (f"success bar: {verdict}{scope}; failed gaits: {failed}\n"
            + "\n".join(f"  {k}: {v}" for k, v in block["criteria"].items())
            + f"\ngait quality: {'MET' if quality['passed'] else 'NOT MET'}; failed gaits: {q_failed}\n"
            + "\n".join(f"  {k}: {v}" for k, v in quality["criteria"].items()))
