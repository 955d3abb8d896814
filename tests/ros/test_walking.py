"""The sim graph walking with the shipped policy, each node its own process over Fast DDS.

One scenario runs once per module (starting the graph costs ~10 s of CPU on two cores) and
the tests check its recording: (a) gaits 1, 4 and 5 move the body as commanded; (b) the
phases stay continuous across command switches; (c) invalid commands are rejected and the
gait goes on; (d) a killed policy node makes the TG ramp to HOLD while the rest keeps
running, and a restarted one walks again; and the behaviours around them: STAND before the
first command, STOP, a stale body_pose (mocap_node stopped with SIGSTOP for 4 s, then continued:
a stalled mocap stream). The graph runs at real_time_factor 3; every duration below is sim time.

Thresholds come from what the trained policies do in this graph, with a margin of about 2x:
they check direction and that the gait is a gait, not the policy's exact speed. Measured in
20 s (iteration 250, the interim shipped policy / iteration 450): gait 1 1.73-1.90 / 2.04 m
forward with 0.22-0.28 m sideways; gait 4 0.53 / 0.58 m toward -y with <= 0.1 m forward;
gait 5 -2.0 to -3.0 / -3.3 rad. Gait 4 after 10 s of gait 1, another run: 0.34 m toward -y
with 0.22 m forward.
"""

import os
import signal
import time
from dataclasses import dataclass

import numpy as np
import pytest
from graph_client import (
    HOLD,
    STAND,
    WALK,
    GraphClient,
    displacement_in_start_frame,
    from_first_in_mode,
    require_policy,
    start_node,
    start_sim_graph,
    walking,
)
from ros_graph import RosGraph, requires_ros

from salamander.constants import OMEGA_MAX

pytestmark = [pytest.mark.ros, pytest.mark.slow, requires_ros]

RTF = 3.0
SEGMENT = 20.0  # [s] per gait
TG_PERIOD = 0.02  # config/sim.yaml
VELOCITY_TIMEOUT, RAMP_TIME, POSE_TIMEOUT = 0.3, 0.5, 0.5  # config/sim.yaml
MIN_FORWARD = 0.8  # [m] in 20 s, gait 1
# Gait 4 of the shipped policy is a trot with the spine bent that walks 40-46 deg off -y in its
# body frame, toward its front or its back as the state at the switch decides (docs/TRAINING.md,
# "What limits the lateral and diagonal gaits"): from gait 1, 20 s of it measure 0.22-0.27 m
# toward -y with a forward part of 0.17-0.27 m. The bounds ask for that gait, not a straight one.
MIN_LATERAL = 0.15  # [m] in 20 s toward -y, gait 4
MAX_DRIFT_RATIO = 0.5  # gait 1: sideways / forward
MAX_LATERAL_DRIFT_RATIO = 1.5  # gait 4: |forward| / sideways, within 56 deg of -y
MIN_TURN = 1.0  # [rad] clockwise in 20 s, gait 5
STOP_S = 3.0  # [s] under the STOP command
STOP_LAG = 1.5  # [s] DDS, a policy period and a TG period: 0.5 s of wall time at RTF 3
RESTART_SKIP = 1.0  # [s] left out after a node process is restarted or continued (late first messages)
NO_POSE = 4.0  # [s] of sim time with mocap_node stopped (SIGSTOP)
NO_POSE_SKIP = POSE_TIMEOUT + 1.5  # the timeout, then a policy period, a TG period and DDS: at RTF 3
# a CPU stall of a node costs 3x its length in sim time, so the hold is checked with margin


@dataclass
class Scenario:
    """What the client recorded, the sim times of each phase, and the node logs."""

    t: dict  # phase name -> (t_start, t_end)
    poses: np.ndarray  # (t, x, y, yaw)
    states: np.ndarray  # (t, mode, phase x5, omega x5)
    velocities: np.ndarray  # (t, omega x5)
    logs: dict  # node name -> output; "policy_node_2" is the restarted one
    alive_after_kill: dict
    wall: dict

    def _in(self, rows: np.ndarray, name: str, skip: float) -> np.ndarray:
        """The rows (time first) of phase `name`, leaving out its first `skip` seconds."""
        t0, t1 = self.t[name]
        return rows[(rows[:, 0] >= t0 + skip) & (rows[:, 0] <= t1)]

    def poses_in(self, name: str) -> np.ndarray:
        return self._in(self.poses, name, 0.0)

    def states_in(self, name: str, skip: float = 0.0) -> np.ndarray:
        return self._in(self.states, name, skip)

    def not_walking_report(self, name: str, skip: float = 0.0) -> str:
        """Why a window was not all WALK: where the TG left WALK, and what the policy sent then.

        A zero phase velocity is the policy's stale-input reply; a gap in the velocities longer
        than the TG's timeout is a policy node (or DDS) that fell silent.
        """
        t0 = self.t[name][0]
        s, v = self.states_in(name, skip), self._in(self.velocities, name, skip)
        off = np.flatnonzero(np.diff(np.r_[1, (s[:, 1] == WALK).astype(int), 1]))
        stretches = [(round(float(s[a, 0] - t0), 2), round(float(s[min(b, len(s) - 1), 0] - s[a, 0]), 2))
                     for a, b in zip(off[::2], off[1::2], strict=True)]
        zeros = int(np.sum(np.all(v[:, 1:] == 0.0, axis=1)))
        gap = float(np.max(np.diff(v[:, 0]))) if len(v) > 1 else float("nan")
        return (f"{name}: WALK in {np.mean(s[:, 1] == WALK):.3f} of {len(s)} states; not walking "
                f"(start after window start, length) [sim s]: {stretches}; {zeros} of {len(v)} "
                f"phase velocities zero; longest gap between them {gap:.2f} s")


def resend_until_walking(client: GraphClient, gait: int, timeout: float = 30.0) -> float:
    """Send `gait` until the TG walks; returns the sim time it was seen walking.

    gait_command is VOLATILE: a command sent before discovery matched a new policy node is lost,
    so a client resends, as a teleop would.
    """
    t0, deadline = client.now(), time.monotonic() + timeout
    while True:
        client.send(gait)
        time.sleep(0.5)
        states = client.states_between(t0, float("inf"))
        if len(states) and states[-1, 1] == WALK:
            return client.now()
        assert time.monotonic() < deadline, (f"no walking after sending gait {gait} for {timeout} s; "
                                             f"gait_command subscribers matched: "
                                             f"{client.pub.get_subscription_count()}")


def kill(proc) -> None:
    """SIGKILL: a crash, no clean shutdown."""
    signal_group(proc, signal.SIGKILL)
    proc.popen.wait()


def signal_group(proc, sig: int) -> None:
    os.killpg(proc.popen.pid, sig)


def run_scenario(graph: RosGraph, client: GraphClient, wall: dict) -> Scenario:
    start = time.monotonic()
    procs = start_sim_graph(graph, RTF)
    client.wait_ready()
    wall["graph up"] = round(time.monotonic() - start, 1)
    t = {}
    t0 = client.now()
    t["before command"] = (t0, client.wait_sim(1.0))

    t0 = client.send(1)
    client.wait_sim(SEGMENT / 2)
    for bad in ({"gait": 99}, {"gait": 0, "translate": True, "heading": float("nan")},
                {"gait": 0, "turn": 5}):
        client.send(**bad)
    t["forward"] = (t0, client.wait_sim(SEGMENT / 2))
    t["after invalid"] = (t0 + SEGMENT / 2, t["forward"][1])
    t0 = client.send(4)
    t["right"] = (t0, client.wait_sim(SEGMENT))
    t0 = client.send(5)
    t["clockwise"] = (t0, client.wait_sim(SEGMENT))
    for name in ("right", "clockwise"):  # the switches happen while walking
        t["switch to " + name] = (t[name][0] - 1.0, t[name][0] + 1.0)
    t0 = client.send(0)  # custom, no translation, no turn: STOP
    t["stop"] = (t0, client.wait_sim(STOP_S))
    wall["gaits walked"] = round(time.monotonic() - start, 1)

    t0 = client.send(1)
    client.wait_sim(2.0)
    signal_group(procs["mocap_node"], signal.SIGSTOP)  # a mocap stream that stalls
    t1 = client.now()
    client.wait_sim(NO_POSE)
    t["no pose"] = (t1, client.now())
    signal_group(procs["mocap_node"], signal.SIGCONT)
    client.wait(lambda: client.rec.poses[-1][0] > t["no pose"][1], 30.0, "poses again")
    t_poses = client.now()
    # This client and the policy node get the poses independently (DDS, a loaded machine), so
    # "poses again" here is not the policy's moment; what a user relies on is that it resumes
    # once it has them.
    client.wait(lambda: client.rec.states[-1][1] == WALK, 30.0, "walking again once poses are back")
    t["pose back"] = (client.now(), client.wait_sim(5.0))
    wall["resumed after poses [sim s]"] = round(t["pose back"][0] - t_poses, 2)

    kill(procs["policy_node"])
    t0 = client.now()
    client.wait_sim(3.0)
    t["policy dead"] = (t0, client.now())
    alive = {name: p.popen.poll() is None for name, p in procs.items()}
    restarted = start_node(graph, "salamander_policy", "policy_node", RTF)
    assert restarted.wait_for("ready", timeout=90), graph.report()
    t0 = resend_until_walking(client, 1)
    t["resumed"] = (t0, client.wait_sim(5.0))
    wall["done"] = round(time.monotonic() - start, 1)
    logs = {name: p.output() for name, p in procs.items()}
    logs["policy_node_2"] = restarted.output()
    return Scenario(t, client.rec.array("poses"), client.rec.array("states"),
                    client.rec.array("velocities"), logs, alive, wall)


@pytest.fixture(scope="module")
def walk(tmp_path_factory) -> Scenario:
    require_policy()
    import rclpy
    from rclpy.context import Context

    context = Context()
    rclpy.init(context=context)
    wall: dict = {}
    try:
        with RosGraph(tmp_path_factory.mktemp("walk")) as graph:
            client = GraphClient(context)
            try:
                return run_scenario(graph, client, wall)
            finally:
                client.close()
    finally:
        rclpy.try_shutdown(context=context)
        print(f"scenario wall times [s]: {wall}")


def test_stands_and_publishes_nothing_before_the_first_command(walk):
    s = walk.states_in("before command")
    assert len(s) > 20 and np.all(s[:, 1] == STAND) and np.all(s[:, 7:12] == 0.0)
    assert not np.any(walk.velocities[:, 0] < walk.t["forward"][0])


def test_forward_gait_moves_forward(walk):
    forward, left, _ = displacement_in_start_frame(walk.poses_in("forward"))
    print(f"gait 1: {forward:.3f} m forward, {left:.3f} m left in {SEGMENT} s; wall {walk.wall}")
    assert forward > MIN_FORWARD
    assert abs(left) < MAX_DRIFT_RATIO * forward


def test_right_lateral_gait_moves_toward_minus_y(walk):
    forward, left, _ = displacement_in_start_frame(walk.poses_in("right"))
    print(f"gait 4: {forward:.3f} m forward, {left:.3f} m left in {SEGMENT} s")
    assert -left > MIN_LATERAL
    assert abs(forward) < MAX_LATERAL_DRIFT_RATIO * -left


def test_clockwise_gait_turns_clockwise(walk):
    forward, left, dyaw = displacement_in_start_frame(walk.poses_in("clockwise"))
    print(f"gait 5: yaw {dyaw:.3f} rad, moved ({forward:.3f}, {left:.3f}) m in {SEGMENT} s")
    assert dyaw < -MIN_TURN


def test_phases_are_continuous_across_switches(walk):
    s = walk.states
    t, phase = s[:, 0], s[:, 2:7]
    steps = np.abs(np.angle(np.exp(1j * np.diff(phase, axis=0))))
    # The TG integrates the elapsed time, so a late tick (CPU load) or a sample this client
    # lost spans more than one period: the bound is omega_max per elapsed TG period.
    periods = np.maximum(np.diff(t), TG_PERIOD) / TG_PERIOD
    worst = float(np.max(steps / periods[:, None]))
    on_time = float(np.mean(np.abs(np.diff(t) - TG_PERIOD) < 1e-3))
    print(f"{len(s)} phase states, largest step per TG period {worst:.5f} rad "
          f"(bound {OMEGA_MAX * TG_PERIOD:.5f}); {on_time:.3f} of them 0.02 s apart")
    assert worst <= OMEGA_MAX * TG_PERIOD + 1e-9
    for name in ("switch to right", "switch to clockwise"):  # the switches happen while walking
        assert walking(walk.states_in(name)), walk.not_walking_report(name)


def test_invalid_commands_are_rejected_and_the_gait_goes_on(walk):
    log = walk.logs["policy_node"].splitlines()
    rejected = [line for line in log if "gait command rejected" in line]
    assert len(rejected) == 3, walk.logs["policy_node"]
    for words, line in zip(("gait 99", "heading nan is not finite", "turn 5"), rejected, strict=True):
        assert words in line and "keeping [1.0, 0.0, 0.0]" in line
    accepted = [line.split("gait command: ")[1].split(" ->")[0] for line in log if "gait command: gait" in line]
    assert accepted == ["gait 1", "gait 4", "gait 5", "gait 0", "gait 1"]
    forward, left, _ = displacement_in_start_frame(walk.poses_in("after invalid"))
    assert forward > MIN_FORWARD / 2 and abs(left) < MAX_DRIFT_RATIO * forward  # in 10 s
    assert walking(walk.states_in("after invalid"))


def test_stop_holds_the_phases(walk):
    s = from_first_in_mode(walk.states_in("stop"), HOLD, walk.t["stop"], STOP_LAG)
    assert np.all(s[:, 1] == HOLD) and np.all(s[:, 7:12] == 0.0)
    assert np.all(s[:, 2:7] == s[0, 2:7])


def test_stale_body_pose_gives_zero_velocities_then_resumes(walk):
    s = from_first_in_mode(walk.states_in("no pose"), HOLD, walk.t["no pose"], NO_POSE_SKIP)
    assert np.all(s[:, 1] == HOLD) and np.all(s[:, 7:12] == 0.0)
    log = walk.logs["policy_node"]
    assert "stale inputs (body_pose " in log
    # Logged once per stale episode, not per tick (a CPU stall of mocap_node can add an episode).
    assert log.count("stale inputs") == log.count("fresh again: stacks reset, resuming"), log
    # Resumed (the scenario waited for it, up to 30 s) and walks on from then. The first second
    # is left out as after a restarted policy node (test_d): a process that was stopped is
    # scheduled back in, and the 0.5 s pose timeout is 0.17 s of wall time at RTF 3: a late first
    # pose is a real stale episode, answered with a hold. On failure the report says what happened.
    back = walk.states_in("pose back", skip=RESTART_SKIP)
    assert walking(back), walk.not_walking_report("pose back", skip=RESTART_SKIP)


def test_killed_policy_node_ramps_to_hold_and_a_restart_resumes(walk):
    assert walk.alive_after_kill == {"sim_node": True, "mocap_node": True, "tg_node": True,
                                     "policy_node": False}
    s = walk.states_in("policy dead")
    omega = np.abs(s[:, 7:12]).max(axis=1)
    held = s[s[:, 0] > walk.t["policy dead"][0] + VELOCITY_TIMEOUT + RAMP_TIME + 0.2]
    assert len(held) > 20 and np.all(held[:, 1] == HOLD) and np.all(held[:, 7:12] == 0.0)
    ramp = omega[(omega > 0) & (omega < omega.max() - 1e-6)]
    assert len(ramp) >= 5, "omega dropped to zero without a ramp"
    assert np.all(np.diff(omega[omega.argmax():]) <= 1e-12)  # monotone down
    assert walking(walk.states_in("resumed", skip=RESTART_SKIP))
    assert "gait command: gait 1" in walk.logs["policy_node_2"]
    forward, _, _ = displacement_in_start_frame(walk.poses_in("resumed"))
    assert forward > 0.05
