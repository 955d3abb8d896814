#!/usr/bin/env python3
"""Benchmark: latency from a body_pose message to the joint_targets message it results in.

Runs the sim graph at real time with the policy walking (gait 1) and records, on the wall
clock of this process, when each message arrives. The chain is linked exactly, not guessed:
policy_node stamps each phase_velocity with the stamp of the body_pose it was computed from,
and tg_node publishes phase_state and joint_targets with one stamp per tick, the phase_state
carrying the omega that tick applied. So a sample is: body_pose (arrival) -> phase_velocity
with that pose's stamp -> the first phase_state applying that omega -> the joint_targets of
the same tick (arrival). It runs the graph three times: with timers (the pose waits for the
policy's 10 Hz tick, up to a pose interval of 10 ms, and the new velocity for the next 0.02 s TG
tick) as configured, event-driven (the boundary pose starts the period; the velocity leaves as
targets on arrival), event-driven with `executor: events` in policy_node and tg_node, and
event-driven with those two nodes at SCHED_FIFO priority 50. All are timed on the same machine
in the same call. The arrival times are this process's: with `--realtime-priority P` it runs
its own threads at SCHED_FIFO P (above the chain's 50 for P > 50) in every mode, so that the
instrument is not what waits for a core.

With `--awake-cores`, one SCHED_IDLE busy loop per core runs during the whole call: it takes
only time no other thread wants, so a core never idles and a woken node starts at once, as with
C-states disabled (`idle=poll`, `cpupower idle-set -D 0`), the usual setting of a robot computer
that runs a control loop. On a virtual machine, where that setting is the host's, this is how
to see the chain's own latency apart from the cost of waking an idle virtual CPU.

The p99 of one run moves by a millisecond or more between identical runs on a shared machine.
With `--repeat K` the modes run K times, interleaved (A B C A B C ...) so that a slow spell of the
machine touches every mode alike; the summary gives each run's figures and, per mode, the median
of the runs' medians and the largest and median of their p99s.

    scripts/bench/graph_latency.py [--duration 60] [--repeat 1] [--policy DIR] [--awake-cores]
"""

import argparse
import json
import os
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "salamander_bringup"))  # the graph and its launcher, from this checkout
from salamander_bringup import graph  # noqa: E402
from salamander_bringup.processes import Workspace, reexec_with_environment, stop  # noqa: E402

WORKSPACE = Workspace(ROOT)
NAMESPACE = "/salamander_bench"


SPIN_IDLE = ("import os\n"
             "os.sched_setscheduler(0, os.SCHED_IDLE, os.sched_param(0))\n"
             "while True:\n    pass\n")


def keep_cores_awake(count: int) -> list[subprocess.Popen]:
    """`count` busy loops at SCHED_IDLE (below every nice level), to be killed by the caller."""
    return [subprocess.Popen([sys.executable, "-c", SPIN_IDLE]) for _ in range(count)]


def stamp_key(stamp) -> int:
    return stamp.sec * 1_000_000_000 + stamp.nanosec


_SINGLE_THREADED = {"policy_node": {"executor": "single_threaded"},
                    "tg_node": {"executor": "single_threaded"}}
MODES = {
    "timers": graph.chain("timers"),
    "events": _SINGLE_THREADED,
    "events_executor": graph.chain("events"),
    "events_onnx": {"policy_node": {"executor": "single_threaded", "backend": "onnx"},
                    "tg_node": {"executor": "single_threaded"}},
    "events_realtime": {node: {**params, "realtime_priority": 50}
                        for node, params in _SINGLE_THREADED.items()},
}
"""Timer-driven (`--chain timers`: a 0.1 s policy timer, new velocities wait for the next TG
tick), event-driven (the boundary pose starts the period, a new velocity leaves as targets at
once) on rclpy's SingleThreadedExecutor, and event-driven with its EventsExecutor in the two
chain nodes (the setups' default): all run in one benchmark call, one after the other;
event-driven with the policy on ONNX Runtime (`backend: onnx`, about half the torch policy's
0.3 ms per tick); last, event-driven with the two chain nodes at SCHED_FIFO priority 50
(`realtime_priority`), as a robot computer would run its control loop."""


def record(duration: float, policy: str | None, mode: dict[str, dict]) -> dict[str, list]:
    import rclpy
    from geometry_msgs.msg import PoseStamped
    from sensor_msgs.msg import JointState

    from salamander_msgs.msg import GaitCommand, PhaseState, PhaseVelocity
    from salamander_ros.qos import COMMAND, keep_last

    overrides = {"sim_node": {"real_time_factor": 1.0}, **{k: dict(v) for k, v in mode.items()}}
    if policy:
        overrides["policy_node"]["policy"] = str(Path(policy).resolve())
    procs = WORKSPACE.start_graph("sim", NAMESPACE, overrides, stdout=subprocess.DEVNULL,
                                  stderr=subprocess.DEVNULL)
    rclpy.init()
    node = rclpy.create_node("bench_graph_latency", namespace=NAMESPACE)
    qos = keep_last(100)  # every sample of the streams, not only the newest
    rec: dict[str, list] = {"pose": [], "velocity": [], "state": [], "targets": []}
    now = time.monotonic
    node.create_subscription(PoseStamped, "body_pose", lambda m: rec["pose"].append(
        (now(), stamp_key(m.header.stamp))), qos)
    node.create_subscription(PhaseVelocity, "phase_velocity", lambda m: rec["velocity"].append(
        (now(), stamp_key(m.header.stamp), tuple(m.omega))), qos)
    node.create_subscription(PhaseState, "phase_state", lambda m: rec["state"].append(
        (now(), stamp_key(m.header.stamp), tuple(m.omega))), qos)
    node.create_subscription(JointState, "joint_targets", lambda m: rec["targets"].append(
        (now(), stamp_key(m.header.stamp))), qos)
    pub = node.create_publisher(GaitCommand, "gait_command", COMMAND)
    try:
        deadline = now() + 120.0
        while pub.get_subscription_count() == 0 or not rec["pose"]:
            rclpy.spin_once(node, timeout_sec=0.1)
            if now() > deadline:
                raise TimeoutError("graph did not come up")
        end = now() + duration + 3.0
        while now() < end:
            pub.publish(GaitCommand(gait=1))  # idempotent; keeps walking if one was lost
            t = now() + 0.5
            while now() < t:
                rclpy.spin_once(node, timeout_sec=0.05)
    finally:
        node.destroy_node()
        rclpy.try_shutdown()
        stop(procs)
    return rec


def link(rec: dict[str, list]) -> np.ndarray:
    """Rows (pose -> velocity, velocity -> targets, total) in ms, one per linked policy tick."""
    pose_at = {key: t for t, key in rec["pose"]}
    targets_at = {key: t for t, key in rec["targets"]}
    states = rec["state"]
    rows, previous = [], None
    for t_vel, key, omega in rec["velocity"][5:]:  # skip the start (STAND -> WALK)
        ambiguous = omega == previous or not any(omega)
        previous = omega
        if ambiguous or key not in pose_at:
            continue
        applied = next((s for s in states if s[0] >= t_vel - 0.05 and s[2] == omega), None)
        if applied is None or applied[1] not in targets_at:
            continue
        t_pose, t_targets = pose_at[key], targets_at[applied[1]]
        rows.append((t_vel - t_pose, t_targets - t_vel, t_targets - t_pose))
    return 1000.0 * np.array(rows)


def summarize(rows: np.ndarray) -> dict:
    """Median, p99 and max of each column of `link`'s rows [ms]."""
    summary: dict = {"samples": len(rows)}
    for k, name in enumerate(("pose_to_phase_velocity_ms", "phase_velocity_to_joint_targets_ms", "total_ms")):
        summary[name] = {"median": round(float(np.median(rows[:, k])), 2),
                         "p99": round(float(np.percentile(rows[:, k], 99)), 2),
                         "max": round(float(rows[:, k].max()), 2)}
    return summary


def across_runs(runs: list[dict]) -> dict:
    """The spread of `summarize` results of repeated runs of one mode: total latency only [ms]."""
    medians = [run["total_ms"]["median"] for run in runs]
    p99s = [run["total_ms"]["p99"] for run in runs]
    return {"runs": len(runs), "median_of_medians": round(float(np.median(medians)), 2),
            "median_of_p99": round(float(np.median(p99s)), 2), "max_p99": round(max(p99s), 2),
            "min_p99": round(min(p99s), 2)}


def run_modes(modes: list[str], repeat: int, duration: float,
              policy: str | None) -> dict[str, list[dict]] | None:
    """`summarize` of each run, per mode, the modes interleaved `repeat` times; None when a run
    linked no sample (said on stderr).
    """
    runs: dict[str, list[dict]] = {name: [] for name in modes}
    for k in range(repeat):
        for name in modes:
            rows = link(record(duration, policy, MODES[name]))
            if len(rows) == 0:
                print(f"graph_latency: no linked samples ({name})", file=sys.stderr)
                return None
            run = summarize(rows)
            run["load_avg_1min"] = round(os.getloadavg()[0], 2)
            runs[name].append(run)
            print(f"{name}: {len(rows)} samples" if repeat == 1 else
                  f"{name} (run {k + 1} of {repeat}): {len(rows)} samples")
            for key, figures in run.items():
                if isinstance(figures, dict):
                    print(f"  {key:38s} median {figures['median']:7.2f}  p99 {figures['p99']:7.2f}  "
                          f"max {figures['max']:7.2f}")
    return runs


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--duration", type=float, default=60.0, help="wall seconds of walking")
    parser.add_argument("--policy", default=None, help="policy directory (default: policies/default)")
    parser.add_argument("--domain-id", type=int, default=143, help="ROS_DOMAIN_ID of the benchmark")
    parser.add_argument("--realtime-priority", type=int, default=0,
                        help="SCHED_FIFO priority of this process in every mode (0: none)")
    parser.add_argument("--awake-cores", action="store_true",
                        help="one SCHED_IDLE busy loop per core during the call (no idle-core wake-ups)")
    parser.add_argument("--modes", default=",".join(MODES), help=f"comma-separated, of {','.join(MODES)}")
    parser.add_argument("--repeat", type=int, default=1, help="run the modes this many times, interleaved")
    args = parser.parse_args()
    if args.repeat < 1:
        parser.error(f"--repeat must be >= 1, got {args.repeat}")
    modes = args.modes.split(",")
    if unknown := sorted(set(modes) - set(MODES)):
        parser.error(f"unknown modes {unknown}; known: {', '.join(MODES)}")
    os.environ["ROS_DOMAIN_ID"] = str(args.domain_id)  # away from a lab graph on the default domain
    reexec_with_environment(WORKSPACE)
    if args.realtime_priority:
        from salamander_ros.dispatch import set_fifo_priority

        set_fifo_priority(args.realtime_priority)  # before rclpy starts its threads: they inherit it
    summary = {"nproc": os.cpu_count(), "bench_realtime_priority": args.realtime_priority,
               "awake_cores": args.awake_cores}
    spinners = keep_cores_awake(os.cpu_count() or 1) if args.awake_cores else []
    try:
        runs = run_modes(modes, args.repeat, args.duration, args.policy)
        if runs is None:
            return 1
        for name in modes:
            summary[name] = runs[name][0] if args.repeat == 1 else {
                "runs": runs[name], "total_ms_across_runs": across_runs(runs[name])}
        if args.repeat > 1:
            print("total latency across runs [ms]:")
            for name in modes:
                spread = summary[name]["total_ms_across_runs"]
                print(f"  {name:18s} median of medians {spread['median_of_medians']:6.2f}  p99: median "
                      f"{spread['median_of_p99']:6.2f}, range {spread['min_p99']:.2f}-"
                      f"{spread['max_p99']:.2f}")
    finally:
        for spinner in spinners:
            spinner.kill()
            spinner.wait()
    print(json.dumps(summary))
    return 0


if __name__ == "__main__":
    sys.exit(main())
