"""`scripts/run_graph.py --record`: a short sim walk recorded as MCAP, read back with the library.

One recording per module (starting the graph costs ~10 s of CPU on two cores): the sim graph at
real_time_factor 2 with `--record`, gait 1 once the policy node and the recorder listen, WALK_S
of sim time walked, one Ctrl-C. The file is read with mcap and mcap_ros2 (the readers behind
Foxglove; rosbag2 reads the same records) and checked for its topics, types, schemas, QoS
metadata, rates by header stamp, stamps, and fields, also through rclpy's own deserializer; then
`plot recording` draws the demo's figures from it. Refusals of a bad output path come first and
start nothing.
"""

import subprocess
import sys
import time
from collections import defaultdict
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pytest
import yaml
from graph_client import GraphClient, require_policy
from ros_graph import PYTHON, RUN_GRAPH_DDS, WORKSPACE, RosGraph, requires_ros

from salamander.constants import JOINT_NAMES

pytestmark = [pytest.mark.ros, requires_ros]

NAMESPACE = "/salamander_record"
RTF = 2.0
WALK_S = 4.0  # [s] sim time walked after the command
RECORDER_LOSS = 0.1  # the largest fraction of a stream the recorder may miss on a loaded machine
COMMAND_LAG = 1.5  # [s] a command's DDS delivery to the recorder: 0.75 s of wall time at RTF 2
TYPES = {
    f"{NAMESPACE}/gait_command": "salamander_msgs/msg/GaitCommand",
    f"{NAMESPACE}/body_pose": "geometry_msgs/msg/PoseStamped",
    f"{NAMESPACE}/phase_velocity": "salamander_msgs/msg/PhaseVelocity",
    f"{NAMESPACE}/phase_state": "salamander_msgs/msg/PhaseState",
    f"{NAMESPACE}/joint_targets": "sensor_msgs/msg/JointState",
    f"{NAMESPACE}/joint_states": "sensor_msgs/msg/JointState",
    f"{NAMESPACE}/sim/girdle_positions": "salamander_msgs/msg/GirdlePositions",
    f"{NAMESPACE}/clock": "rosgraph_msgs/msg/Clock",  # the graph's own clock (the launchers' remap)
    "/rosout": "rcl_interfaces/msg/Log",
}
RATES = {"joint_states": (100.0, 0.98), "sim/girdle_positions": (100.0, 0.98), "phase_state": (50.0, 0.8),
         "joint_targets": (50.0, 0.8), "body_pose": (100.0, 0.7), "phase_velocity": (10.0, 0.8)}
"""(rate [Hz, sim time], lowest fraction of it) by header stamp. sim_node stamps joint_states and
girdle positions by sim slice (state_rate 100 Hz): every one arrives. tg_node ticks every 0.02 s
and policy_node every 0.1 s of sim time (config/sim.yaml), and mocap_node passes each girdle
message on as a pose, but on a loaded two-core machine a node falls behind now and then and its
keep-last-1 input drops a sample: those rates are checked for the order, the recorder's own
completeness against the test's subscriber."""


@dataclass
class Recorded:
    path: Path
    log: str
    exit_code: int
    messages: dict  # topic -> [(log_time ns, publish_time ns, data bytes, decoded)]
    channels: dict  # topic -> (mcap Channel, mcap Schema)
    profile: str
    walk: tuple[float, float]  # sim time of the first gait command sent and of the stop
    client_states: np.ndarray  # stamps [s] of the phase_state the test's client received
    client_poses: np.ndarray  # stamps [s] of its body_pose
    sent: list[float]  # sim times the gait command was sent at


def read(path: Path) -> tuple[dict, dict, str]:
    from mcap.reader import make_reader
    from mcap_ros2.decoder import DecoderFactory

    messages, channels = defaultdict(list), {}
    with open(path, "rb") as f:
        reader = make_reader(f, decoder_factories=[DecoderFactory()])
        profile = reader.get_header().profile
        for schema, channel, message, decoded in reader.iter_decoded_messages():
            channels[channel.topic] = (channel, schema)
            messages[channel.topic].append((message.log_time, message.publish_time, message.data, decoded))
    return dict(messages), channels, profile


@pytest.fixture(scope="module")
def recorded(tmp_path_factory) -> Recorded:
    policy = require_policy()
    import rclpy
    from rclpy.context import Context

    tmp = tmp_path_factory.mktemp("record")
    path = tmp / "walk.mcap"
    context = Context()
    rclpy.init(context=context)
    try:
        with RosGraph(tmp / "logs") as graph:
            proc = graph.start_script("run_graph", WORKSPACE / "scripts" / "run_graph.py", "--setup", "sim",
                                      "--namespace", NAMESPACE, "--real-time-factor", str(RTF), *RUN_GRAPH_DDS,
                                      "--policy", str(policy), "--record", str(path))
            client = GraphClient(context, namespace=NAMESPACE)
            try:
                client.wait_ready(timeout=90)
                # the policy node and the recorder: a command before both matched is lost to one
                client.wait(lambda: client.pub.get_subscription_count() >= 2, 90, "two gait_command readers")
                sent = []
                while not (client.rec.states[-1][1] == 1 or len(sent) >= 60):  # resent: VOLATILE
                    sent.append(client.send(1))
                    time.sleep(0.5)
                client.wait(lambda: client.rec.states[-1][1] == 1, 10, "WALK")
                t0, t1 = sent[0], client.wait_sim(WALK_S)
                seen = client.rec.array("states")[:, 0], client.rec.array("poses")[:, 0]
            finally:
                client.close()
            code = proc.stop(timeout=20)
            log = proc.output()
    finally:
        rclpy.try_shutdown(context=context)
    messages, channels, profile = read(path)
    return Recorded(path, log, code, messages, channels, profile, (t0, t1), *seen, sent)


def span_rate(stamps_ns: list[int]) -> float:
    """Stamps per second of header-stamp time between the first and the last."""
    t = np.sort(np.array(stamps_ns)) * 1e-9
    return (len(t) - 1) / (t[-1] - t[0])


def test_bad_record_paths_are_refused_before_any_node_starts(tmp_path, graph):
    for target, reason in ((tmp_path / "none" / "x.mcap", f"directory {tmp_path / 'none'} does not exist"),
                           (tmp_path, "is a directory")):
        r = subprocess.run([PYTHON, str(WORKSPACE / "scripts" / "run_graph.py"), "--setup", "sim",
                            "--namespace", "/salamander_record_refused", "--record", str(target)],
                           capture_output=True, text=True, env=graph.env, timeout=60)
        assert r.returncode == 2 and reason in r.stderr, r.stderr
        assert "run_graph: sim graph" not in r.stdout  # nothing started
    assert not (tmp_path / "none").exists()
    node = graph.start("salamander_policy", "recorder_node", namespace="/salamander_record_refused",
                       params={"path": str(tmp_path / "none" / "x.mcap")})
    assert node.popen.wait(timeout=60) == 1
    assert "refusing to start" in node.output() and "does not exist" in node.output(), node.output()


def test_the_recording_holds_every_topic_with_its_type_schema_and_qos(recorded):
    assert recorded.exit_code == 0, recorded.log
    assert f"[{NAMESPACE[1:]}.recorder_node]: wrote {recorded.path}" in recorded.log
    assert recorded.profile == "ros2"
    assert {t: s.name for t, (_, s) in recorded.channels.items()} == TYPES
    for topic, (channel, schema) in recorded.channels.items():
        assert channel.message_encoding == "cdr" and schema.encoding == "ros2msg"
        assert channel.metadata["topic_type_hash"].startswith("RIHS01_"), topic
        offered = yaml.safe_load(channel.metadata["offered_qos_profiles"])
        assert offered and all(q["reliability"] == "reliable" for q in offered), (topic, offered)
    rosout = yaml.safe_load(recorded.channels["/rosout"][0].metadata["offered_qos_profiles"])
    assert all(q["durability"] == "transient_local" for q in rosout)
    assert "MSG: std_msgs/Header" in recorded.channels[f"{NAMESPACE}/phase_state"][1].data.decode()


def test_nothing_is_lost_and_rates_by_header_stamp_match_the_graph(recorded):
    counts = {t: len(m) for t, m in recorded.messages.items()}
    print(f"recorded counts: {counts}")
    # As many as the test's own deep-queued subscriber got during the walk (none doubled), or a
    # few fewer: the graph's writers keep the last sample only (STREAM), so a reader that falls
    # behind by more than one sample loses the older one, however deep its own queue; on two idle
    # cores the recorder (every topic, in Python) was seen 0.6 s behind and 15 of 231 short.
    t0, t1 = recorded.walk
    for name, seen in (("phase_state", recorded.client_states), ("body_pose", recorded.client_poses)):
        stamps = np.array([pub * 1e-9 for _, pub, _, _ in recorded.messages[f"{NAMESPACE}/{name}"]])
        mine = np.sum((stamps >= t0) & (stamps <= t1))
        theirs = np.sum((seen >= t0) & (seen <= t1))
        assert theirs - RECORDER_LOSS * theirs - 2 <= mine <= theirs + 2, f"{name}: recorded {mine}, client got {theirs}"
    for name, (rate, lowest) in RATES.items():
        # distinct stamps: tg_node's tick on a phase_velocity's arrival can share the sim time
        # (0.01 s resolution) of the timer tick before it
        stamps = sorted({pub for _, pub, _, _ in recorded.messages[f"{NAMESPACE}/{name}"]})
        measured = span_rate(stamps)
        assert lowest * rate <= measured <= 1.05 * rate, f"{name}: {measured:.1f} Hz ({len(stamps)} stamps)"
    # sim_node publishes the clock once per timer tick that advanced the sim (one or more 0.01 s
    # slices): steady, if less often than 100 Hz when the machine lags; each tick once, and in order
    # once the recorder is matched (while it matches, DDS can deliver the first few out of order:
    # seen once, 0.03 s before 0.01 s and 0.02 s)
    clock = np.array([pub for _, pub, _, _ in recorded.messages[f"{NAMESPACE}/clock"]]) * 1e-9
    assert len(np.unique(clock)) == len(clock) and len(clock) >= (clock.max() - clock.min()) * 20
    walking = clock[(clock >= t0) & (clock <= t1)]
    assert len(walking) and np.all(np.diff(walking) > 0)


def test_stamps_log_time_on_the_sim_clock_publish_time_from_the_header(recorded):
    for topic, messages in recorded.messages.items():
        for log_time, publish_time, _, msg in messages[:50]:
            stamp = msg.clock if topic.endswith("/clock") else getattr(msg, "stamp", None)
            stamp = msg.header.stamp if hasattr(msg, "header") else stamp
            ns = stamp.sec * 10**9 + stamp.nanosec
            assert publish_time == (ns if ns else log_time), topic
    # log_time is the recorder's receive time on the sim clock: close to the stamp it was sent with
    lag = np.array([(log - pub) * 1e-9 for log, pub, _, _ in recorded.messages[f"{NAMESPACE}/phase_state"]])
    assert np.median(np.abs(lag)) < 0.05 and np.percentile(np.abs(lag), 95) < 0.5, np.percentile(lag, [5, 50, 95])
    commands = recorded.messages[f"{NAMESPACE}/gait_command"]
    assert commands and all(m.gait == 1 for _, _, _, m in commands)
    # When the graph got it, in sim time: within COMMAND_LAG of a send. A wall-clock stamp would be
    # off by decades, a node's own zero-based clock by the graph's start-up.
    for log_time, _, _, _ in commands:
        assert min(abs(log_time * 1e-9 - t) for t in recorded.sent) < COMMAND_LAG, (log_time, recorded.sent)


def test_messages_deserialize_to_the_fields_the_graph_sent(recorded):
    from rclpy.serialization import deserialize_message

    from salamander_msgs.msg import PhaseState

    modes = {m.mode for _, _, _, m in recorded.messages[f"{NAMESPACE}/phase_state"]}
    assert modes >= {0, 1}  # STAND before the command, WALK after
    for _, _, data, decoded in recorded.messages[f"{NAMESPACE}/phase_state"][-20:]:
        native = deserialize_message(data, PhaseState)  # the same bytes through rclpy
        assert (native.mode, list(native.phase), list(native.omega)) == (decoded.mode, list(decoded.phase),
                                                                         list(decoded.omega))
        assert len(decoded.phase) == 5 and all(0.0 <= p < 2 * np.pi for p in decoded.phase)
    for topic in ("joint_states", "joint_targets"):
        last = recorded.messages[f"{NAMESPACE}/{topic}"][-1][3]
        assert list(last.name) == list(JOINT_NAMES) and len(last.position) == len(JOINT_NAMES)
    poses = recorded.messages[f"{NAMESPACE}/body_pose"]
    assert {m.header.frame_id for _, _, _, m in poses} == {"world"}
    assert poses[-1][3].pose.position.x - poses[0][3].pose.position.x > 0.05  # gait 1 walked forward
    lines = [(m.name, m.msg) for _, _, _, m in recorded.messages["/rosout"]]
    assert any(name.endswith("policy_node") and msg.startswith("ready") for name, msg in lines), lines[:10]


def test_plot_recording_draws_the_demo_figures_from_the_file(recorded, tmp_path):
    out = tmp_path / "figures"
    r = subprocess.run([sys.executable, "-m", "salamander_train", "plot", "recording", "--mcap",
                        str(recorded.path), "--out", str(out)], capture_output=True, text=True, timeout=120,
                       cwd=WORKSPACE)
    assert r.returncode == 0, r.stderr
    assert f"{NAMESPACE}:" in r.stdout and "gaits 1" in r.stdout
    for name in ("trajectory.png", "phases.png"):
        assert (out / name).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
