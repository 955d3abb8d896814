"""Bad body poses mid-walk in the sim graph: rejected where they enter, counted, phases held.

mocap_node publishes on `mocap/body_pose`; a relay in this test process passes its poses on to
`body_pose` (what policy_node reads) and, in two windows of sim time, replaces them: first with
NaN positions, then with positions 10 m away (a jump no robot makes: 2 m/s for 3 s is 6 m). The
policy node must drop every one of them, say so in its log with a count, let its last good pose
go stale (zero phase velocities, the TG holds the phases), and walk on once good poses are back.
Every duration is sim time; the graph runs at real_time_factor 2 with joint states and girdles at
50 Hz (plenty for a 10 Hz policy, and half the relay traffic on two cores).
"""

from __future__ import annotations

import math
import re
import time
from collections.abc import Iterator
from dataclasses import dataclass

import numpy as np
import pytest
from graph_client import (
    HOLD,
    NAMESPACE,
    NODES,
    WALK,
    GraphClient,
    from_first_in_mode,
    require_policy,
    start_node,
    walking,
)
from ros_graph import BackgroundNode, RosGraph, requires_ros

pytestmark = [pytest.mark.ros, pytest.mark.slow, requires_ros]

RTF = 2.0
POSE_TIMEOUT = 0.5  # config/sim.yaml
LAG = 1.0  # [s] DDS, a policy period and a TG period: 0.5 s of wall time at RTF 2
HOLD_AFTER = POSE_TIMEOUT + LAG  # the last good pose goes stale, then the hold reaches the TG
RESUME_AFTER = LAG + 0.5  # fresh stacks take one more policy period, on a loaded machine more
BAD, GOOD = 3.0, 5.0  # [s] of bad poses, then of good ones
JUMP = 10.0  # [m]


class Relay(BackgroundNode):
    """mocap/body_pose -> body_pose, replacing the poses while `mode` is 'nan' or 'jump'."""

    def __init__(self, context) -> None:
        import rclpy
        from geometry_msgs.msg import PoseStamped
        from rclpy.qos import QoSProfile

        self.mode = "good"
        self.sent = {"good": 0, "nan": 0, "jump": 0}
        self.node = rclpy.create_node("pose_relay", namespace=NAMESPACE, context=context)
        self.pub = self.node.create_publisher(PoseStamped, "body_pose", QoSProfile(depth=1))
        self.node.create_subscription(PoseStamped, "mocap/body_pose", self.on_pose, QoSProfile(depth=1))
        self._spin_in_background(context)

    def on_pose(self, msg) -> None:
        mode = self.mode
        if mode == "nan":
            msg.pose.position.x = math.nan
        elif mode == "jump":
            msg.pose.position.x += JUMP
        self.pub.publish(msg)
        self.sent[mode] += 1


@dataclass
class Run:
    t: dict  # window name -> (t_start, t_end) [sim s]
    wall: dict  # window name -> its duration [wall s]
    states: np.ndarray  # (t, mode, phase x5, omega x5)
    sent: dict
    log: str = ""  # policy_node


def in_window(run: Run, name: str) -> np.ndarray:
    t0, t1 = run.t[name]
    s = run.states
    return s[(s[:, 0] >= t0) & (s[:, 0] <= t1)]


def start_graph(graph: RosGraph) -> None:
    for package, executable in NODES:
        if executable == "mocap_node":
            start_node(graph, package, executable, RTF, remaps={"body_pose": "mocap/body_pose"})
        else:
            extra = {"state_rate": 50.0} if executable == "sim_node" else {}
            proc = start_node(graph, package, executable, RTF, **extra)
            assert proc.wait_for("ready", timeout=90), graph.report()


def run_scenario(graph: RosGraph, client: GraphClient, relay: Relay) -> Run:
    start_graph(graph)
    client.wait_ready()
    t, wall = {}, {}
    deadline = time.monotonic() + 30.0
    while not (client.rec.states and client.rec.states[-1][1] == WALK):  # gait_command is VOLATILE
        assert time.monotonic() < deadline, f"no walking after gait 1\n{graph.report()}"
        client.send(1)
        time.sleep(0.5)
    t["walk"] = (client.now(), client.wait_sim(GOOD))
    for bad in ("nan", "jump"):
        relay.mode = bad
        t0, w0 = client.now(), time.monotonic()
        t[bad] = (t0, client.wait_sim(BAD))
        wall[bad] = time.monotonic() - w0
        relay.mode = "good"
        t[f"after {bad}"] = (client.now(), client.wait_sim(GOOD))
    return Run(t, wall, client.rec.array("states"), dict(relay.sent))


@pytest.fixture(scope="module")
def run(tmp_path_factory) -> Iterator[Run]:
    require_policy()
    import rclpy
    from rclpy.context import Context

    context = Context()
    rclpy.init(context=context)
    try:
        with RosGraph(tmp_path_factory.mktemp("bad_poses")) as graph:
            client = GraphClient(context)
            relay = Relay(context)
            try:
                result = run_scenario(graph, client, relay)
            finally:
                relay.close()
                client.close()
        result.log = next(p for p in graph.processes if p.name == "policy_node").output()
    finally:
        rclpy.try_shutdown(context=context)
    yield result


def rejected_counts(log: str, cause: str) -> list[int]:
    return [int(n) for n in re.findall(rf"body_pose rejected: {cause}.*?\((\d+) rejected so far\)", log)]


def test_bad_poses_were_sent_in_both_windows(run):
    assert run.sent["nan"] > 10 and run.sent["jump"] > 10, run.sent


@pytest.mark.parametrize("bad", ["nan", "jump"])
def test_the_phases_hold_while_only_bad_poses_come(bad, run):
    s = from_first_in_mode(in_window(run, bad), HOLD, run.t[bad], HOLD_AFTER)
    assert np.all(s[:, 1] == HOLD) and np.all(s[:, 7:12] == 0.0)
    assert np.all(s[:, 2:7] == s[0, 2:7])  # held, not creeping


@pytest.mark.parametrize("bad", ["nan", "jump"])
def test_walking_resumes_on_good_poses(bad, run):
    window = f"after {bad}"
    s = from_first_in_mode(in_window(run, window), WALK, run.t[window], RESUME_AFTER)
    assert walking(s)


def test_walking_before_the_bad_poses(run):
    assert walking(in_window(run, "walk"))


def test_each_rejection_is_counted_and_logged_with_its_cause(run):
    nan = rejected_counts(run.log, "not finite")
    jump = rejected_counts(run.log, r"jumped \d+\.\d+ m in \d+\.\d+ s \(at most 2\.0 m/s")
    print(f"poses sent {run.sent}; rejection counts logged: NaN {nan}, jump {jump}; windows [wall s] {run.wall}")
    print("\n".join(line for line in run.log.splitlines() if "rejected" in line))
    assert nan and jump, run.log
    assert nan == sorted(nan) and jump == sorted(jump)  # one counter, growing
    assert max(nan) < min(jump)  # the NaN window came first
    # Throttled: a line a second at most (window and the HOLD_AFTER-ish lag around it), far
    # fewer lines than poses rejected.
    assert len(nan) <= run.wall["nan"] + 2 and len(jump) <= run.wall["jump"] + 2
    assert len(nan) < max(nan) and len(jump) < max(jump) - max(nan)
    assert "stale inputs (body_pose" in run.log and "rejected since, last: not finite" in run.log
    assert "rejected since, last: jumped" in run.log
    assert run.log.count("stale inputs") == run.log.count("fresh again: stacks reset, resuming")
