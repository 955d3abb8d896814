"""Cross-process DDS smoke test: a GaitCommand published here reaches another process.

Proves the pip-route ROS 2 stack end to end: generated salamander_msgs, Fast DDS discovery on
localhost within the session's domain, and the environment that ros_graph gives subprocesses:
UDP on the loopback interface, no shared memory (config/dds/fastdds_udp_localhost.xml), yet
reachable from a process on rmw's LOCALHOST transports (shared memory and UDP).
"""

import os
from pathlib import Path

import pytest
from ros_graph import RosGraph, requires_ros, spin_until

pytestmark = [pytest.mark.ros, requires_ros]

NAMESPACE = "/salamander_test"

# gait_command is RELIABLE / KEEP_LAST(10) on both ends (docs/ROS.md).
LISTENER = """
import sys

import rclpy
from rclpy.executors import ExternalShutdownException
from rclpy.qos import HistoryPolicy, QoSProfile, ReliabilityPolicy
from salamander_msgs.msg import GaitCommand

rclpy.init()
node = rclpy.create_node("gait_listener", namespace=sys.argv[1])
qos = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=10, reliability=ReliabilityPolicy.RELIABLE)
node.create_subscription(
    GaitCommand, "gait_command", lambda msg: print(f"gait={msg.gait}", flush=True), qos
)
print("listening", flush=True)
try:
    rclpy.spin(node)
except (KeyboardInterrupt, ExternalShutdownException):
    pass
finally:
    node.destroy_node()
    rclpy.try_shutdown()
"""


TALKER = """
import sys
import time

import rclpy
from rclpy.qos import HistoryPolicy, QoSProfile, ReliabilityPolicy
from salamander_msgs.msg import GaitCommand

rclpy.init()
node = rclpy.create_node("gait_talker", namespace=sys.argv[1])
qos = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=10, reliability=ReliabilityPolicy.RELIABLE)
pub = node.create_publisher(GaitCommand, "gait_command", qos)
while rclpy.ok():
    pub.publish(GaitCommand(gait=int(sys.argv[2])))
    rclpy.spin_once(node, timeout_sec=0.2)
"""


def fastdds_shared_memory_maps(pid: int) -> int:
    """How many Fast DDS shared-memory segments (/dev/shm/fastrtps_*) process `pid` has mapped."""
    return Path(f"/proc/{pid}/maps").read_text().count("/dev/shm/fastrtps")


def udp_addresses(pid: int) -> set[str]:
    """The local IPv4 addresses of the UDP sockets process `pid` holds (/proc/net/udp by inode)."""
    inodes = set()
    for fd in Path(f"/proc/{pid}/fd").iterdir():
        target = os.readlink(fd)
        if target.startswith("socket:["):
            inodes.add(target[8:-1])
    addresses = set()
    for line in Path(f"/proc/{pid}/net/udp").read_text().splitlines()[1:]:
        fields = line.split()
        if fields[9] in inodes:
            address = bytes.fromhex(fields[1].split(":")[0])[::-1]  # little-endian hex
            addresses.add(".".join(str(b) for b in address))
    return addresses


def test_test_processes_talk_udp_on_loopback_without_shared_memory(graph, tmp_path):
    listener = graph.start_python("gait_listener", LISTENER, NAMESPACE)
    assert listener.wait_for("listening", timeout=10), "listener did not start"
    # A node on rmw's own LOCALHOST transports, as scripts/run_graph.py starts them by default.
    with RosGraph(tmp_path, env={"ROS_AUTOMATIC_DISCOVERY_RANGE": "LOCALHOST"}) as localhost:
        talker = localhost.start_python("gait_talker", TALKER, NAMESPACE, "4")
        assert listener.wait_for("gait=4", timeout=20), localhost.report()
        assert fastdds_shared_memory_maps(talker.popen.pid) > 0  # the check sees shared memory where it is
        assert fastdds_shared_memory_maps(listener.popen.pid) == 0
        addresses = udp_addresses(listener.popen.pid)
        assert addresses == {"127.0.0.1"}, addresses


def test_gait_command_reaches_other_process(graph, ros_context):
    """Publish GaitCommand{gait: 1}; the listener process must print gait=1 within 10 s."""
    import rclpy
    from rclpy.qos import HistoryPolicy, QoSProfile, ReliabilityPolicy

    from salamander_msgs.msg import GaitCommand

    listener = graph.start_python("gait_listener", LISTENER, NAMESPACE)
    assert listener.wait_for("listening", timeout=10), "listener did not start"

    node = rclpy.create_node("gait_talker", namespace=NAMESPACE, context=ros_context)
    qos = QoSProfile(
        history=HistoryPolicy.KEEP_LAST, depth=10, reliability=ReliabilityPolicy.RELIABLE
    )
    pub = node.create_publisher(GaitCommand, "gait_command", qos)
    try:
        assert spin_until(node, lambda: pub.get_subscription_count() > 0, timeout=10)
        pub.publish(GaitCommand(gait=GaitCommand.FORWARD))
        assert listener.wait_for("gait=1", timeout=10)
    finally:
        node.destroy_node()
