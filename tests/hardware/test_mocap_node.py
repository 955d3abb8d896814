"""The mocap node as its own process, sim source: girdle positions in, planar body_pose out."""

import math

import pytest
from ros_graph import requires_ros, spin_until

pytestmark = [pytest.mark.ros, requires_ros]

NAMESPACE = "/salamander_test_mocap"


def test_sim_girdles_give_body_pose(graph, ros_context) -> None:
    import rclpy
    from geometry_msgs.msg import PoseStamped
    from rclpy.qos import QoSProfile

    from salamander_msgs.msg import GirdlePositions

    proc = graph.start("salamander_mocap", "mocap_node", namespace=NAMESPACE, params={"source": "sim"})
    node = rclpy.create_node("girdle_pub", namespace=NAMESPACE, context=ros_context)
    pub = node.create_publisher(GirdlePositions, "sim/girdle_positions", QoSProfile(depth=1))
    poses: list[PoseStamped] = []
    node.create_subscription(PoseStamped, "body_pose", poses.append, QoSProfile(depth=1))
    msg = GirdlePositions()
    msg.front.x, msg.front.y, msg.front.z = 1.0, 0.5, 0.03
    msg.hind.x, msg.hind.y, msg.hind.z = 0.6, 0.2, 0.03
    msg.header.stamp.sec = 42

    def received() -> bool:
        pub.publish(msg)
        return bool(poses)

    assert spin_until(node, received, 10.0), graph.report()
    pose = poses[-1]
    yaw = math.atan2(0.3, 0.4)  # centre (0.8, 0.35), axis hind -> front (0.4, 0.3)
    assert (pose.pose.position.x, pose.pose.position.y, pose.pose.position.z) == pytest.approx(
        (0.8, 0.35, 0.0)
    )
    assert pose.pose.orientation.z == pytest.approx(math.sin(yaw / 2))
    assert pose.pose.orientation.w == pytest.approx(math.cos(yaw / 2))
    assert pose.header.stamp.sec == 42  # the sim stamp carries over
    node.destroy_node()
    assert proc.popen.poll() is None


def test_qualisys_source_gives_body_pose(graph, ros_context) -> None:
    import asyncio
    import threading

    import rclpy
    from emulators.qtm_server import QtmServer
    from geometry_msgs.msg import PoseStamped
    from rclpy.qos import QoSProfile

    loop = asyncio.new_event_loop()
    threading.Thread(target=loop.run_forever, daemon=True).start()

    def still(_frame: int) -> dict:
        return {"front_girdle": (1000.0, 500.0, 30.0), "hind_girdle": (600.0, 200.0, 30.0)}

    server = QtmServer(["hind_girdle", "front_girdle"], still, capture_rate_hz=100.0)
    asyncio.run_coroutine_threadsafe(server.start(), loop).result(5.0)
    try:
        graph.start(
            "salamander_mocap", "mocap_node", namespace=NAMESPACE,
            params={"source": "qualisys", "qualisys_port": server.port, "use_6d": True},
        )  # fmt: skip
        node = rclpy.create_node("pose_sub", namespace=NAMESPACE, context=ros_context)
        poses: list[PoseStamped] = []
        node.create_subscription(PoseStamped, "body_pose", poses.append, QoSProfile(depth=1))
        assert spin_until(node, lambda: bool(poses), 10.0), graph.report()
        position = poses[-1].pose.position
        assert (position.x, position.y) == pytest.approx((0.8, 0.35))
        assert poses[-1].pose.orientation.z == pytest.approx(math.sin(math.atan2(0.3, 0.4) / 2))
        node.destroy_node()
        graph.stop()
    finally:
        asyncio.run_coroutine_threadsafe(server.stop(), loop).result(5.0)
        loop.call_soon_threadsafe(loop.stop)
