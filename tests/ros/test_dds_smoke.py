"""Cross-process DDS smoke test: a GaitCommand published here reaches another process.

Proves the pip-route ROS 2 stack end to end: generated salamander_msgs, Fast DDS discovery on
localhost within the session's domain, and the environment that ros_graph gives subprocesses.
"""

import pytest
from ros_graph import requires_ros, spin_until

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
