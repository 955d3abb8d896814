"""The project's success bar, checked per gait on the summaries that `eval` computes.

Translational gaits (1-4, 11-22) must hold their direction and move; in-place rotations (5, 6)
must turn the commanded way without wandering off; curved gaits (7-10) must turn the commanded
way while making progress along the commanded direction.
"""

from salamander.gaits import GAITS
from salamander_train.rollout import Command

MAX_DEVIATION_ANGLE_DEG = 10.0
MIN_SPEED_MPS = 0.02
MAX_DEVIATION_DISTANCE_M = 0.25
MIN_YAW_RATE_RPS = 0.05

CRITERIA = {
    "translational": f"mean deviation_angle_deg <= {MAX_DEVIATION_ANGLE_DEG:g} and "
                     f"mean speed_mps >= {MIN_SPEED_MPS:g}",
    "rotational": f"mean deviation_distance_m <= {MAX_DEVIATION_DISTANCE_M:g} and mean yaw_rate_rps "
                  f"of the commanded sign with |mean| >= {MIN_YAW_RATE_RPS:g}",
    "curved": "mean yaw_rate_rps of the commanded sign and mean progress_m > 0",
}


def _mean(entry: dict, key: str) -> float:
    return entry[key]["mean"]


def gait_checks(command: Command, entry: dict) -> dict[str, bool] | None:
    """Named checks of one gait's summary; None for STOP, about which the bar says nothing."""
    yaw = _mean(entry, "yaw_rate_rps")
    if command.translates and command.turn == 0:
        return {"deviation_angle": _mean(entry, "deviation_angle_deg") <= MAX_DEVIATION_ANGLE_DEG,
                "speed": _mean(entry, "speed_mps") >= MIN_SPEED_MPS}
    if not command.translates and command.turn != 0:
        return {"deviation_distance": _mean(entry, "deviation_distance_m") <= MAX_DEVIATION_DISTANCE_M,
                "yaw_rate": yaw * command.turn >= MIN_YAW_RATE_RPS}
    if command.translates:
        return {"yaw_rate_sign": yaw * command.turn > 0, "progress": _mean(entry, "progress_m") > 0}
    return None


def success_block(results: list[tuple[Command, dict]]) -> dict:
    """Per-gait verdicts and the overall one; the bar is met only over the whole repertoire."""
    per_gait, failed = [], []
    for command, entry in results:
        checks = gait_checks(command, entry)
        if checks is None:
            continue
        ok = all(checks.values())
        per_gait.append({"gait": command.gait, "passed": ok, "checks": checks})
        if not ok:
            failed.append(command.gait)
    evaluated = {c.gait for c, _ in results}
    complete = all(g.number in evaluated for g in GAITS)
    passed = bool(per_gait) and not failed
    return {"passed": passed, "repertoire_complete": complete, "meets_bar": passed and complete,
            "failed_gaits": failed, "criteria": CRITERIA, "gaits": per_gait}
