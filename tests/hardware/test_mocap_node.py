"""The mocap node as its own process, sim source: girdle positions in, planar body_pose out."""

import math
import re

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


def test_sim_nan_and_jumping_girdles_are_rejected_counted_and_logged(graph, ros_context) -> None:
    """Only finite poses within 2 m/s (+ 0.03 m) of the last good one leave the node."""
    import rclpy
    from geometry_msgs.msg import PoseStamped
    from rclpy.qos import QoSProfile

    from salamander_msgs.msg import GirdlePositions

    proc = graph.start("salamander_mocap", "mocap_node", namespace=NAMESPACE, params={"source": "sim"})
    node = rclpy.create_node("girdle_pub", namespace=NAMESPACE, context=ros_context)
    pub = node.create_publisher(GirdlePositions, "sim/girdle_positions", QoSProfile(depth=10))
    stamps: list[int] = []  # nanosec of every pose that came out
    node.create_subscription(PoseStamped, "body_pose", lambda m: stamps.append(m.header.stamp.nanosec),
                             QoSProfile(depth=100))  # fmt: skip

    def girdles(nanosec: int, dx: float = 0.0, nan: bool = False) -> GirdlePositions:
        msg = GirdlePositions()
        msg.front.x, msg.front.y = (math.nan if nan else 1.0 + dx), 0.5
        msg.hind.x, msg.hind.y = 0.6 + dx, 0.2
        msg.header.stamp.sec, msg.header.stamp.nanosec = 42, nanosec
        return msg

    def sent_until(msg, predicate) -> bool:
        def step() -> bool:
            pub.publish(msg)
            return predicate()
        return spin_until(node, step, 10.0)

    assert sent_until(girdles(0), lambda: 0 in stamps), graph.report()  # the first good pose
    assert sent_until(girdles(10_000_000, nan=True), lambda: "pose rejected: not finite" in proc.output())
    # 42.02 s: 1 m away after 20 ms; the log line waits out the 1 s throttle
    assert sent_until(girdles(20_000_000, dx=1.0), lambda: "pose rejected: jumped 1.000 m in 0.020 s" in proc.output())
    assert sent_until(girdles(30_000_000, dx=0.01), lambda: 30_000_000 in stamps), graph.report()
    assert 10_000_000 not in stamps and 20_000_000 not in stamps
    counts = [int(n) for n in re.findall(r"\((\d+) rejected so far\)", proc.output())]
    assert counts[0] >= 1 and counts[-1] > counts[0]  # one counter for both causes
    node.destroy_node()


def test_qualisys_swapped_girdles_are_rejected(graph, ros_context) -> None:
    """Front and hind labels swapped for frames 30..59 (0.3 s at 100 Hz): a yaw step of pi."""
    import asyncio
    import threading

    import rclpy
    from emulators.qtm_server import QtmServer
    from geometry_msgs.msg import PoseStamped
    from rclpy.qos import QoSProfile

    loop = asyncio.new_event_loop()
    threading.Thread(target=loop.run_forever, daemon=True).start()
    front, hind = (1000.0, 500.0, 30.0), (600.0, 200.0, 30.0)

    def swapping(frame: int) -> dict:
        swapped = 30 <= frame < 60
        return {"front_girdle": hind if swapped else front, "hind_girdle": front if swapped else hind}

    server = QtmServer(["front_girdle", "hind_girdle"], swapping, capture_rate_hz=100.0)
    asyncio.run_coroutine_threadsafe(server.start(), loop).result(5.0)
    try:
        proc = graph.start("salamander_mocap", "mocap_node", namespace=NAMESPACE,
                           params={"source": "qualisys", "qualisys_port": server.port})  # fmt: skip
        node = rclpy.create_node("pose_sub", namespace=NAMESPACE, context=ros_context)
        yaws: list[float] = []
        node.create_subscription(
            PoseStamped, "body_pose", lambda m: yaws.append(2 * math.atan2(m.pose.orientation.z, m.pose.orientation.w)),
            QoSProfile(depth=100),
        )  # fmt: skip
        assert spin_until(node, lambda: server.frames_sent > 100 and len(yaws) > 0, 20.0), graph.report()
        assert "pose rejected: turned 3.142 rad" in proc.output(), graph.report()
        assert yaws and all(y == pytest.approx(math.atan2(0.3, 0.4)) for y in yaws)
        node.destroy_node()
        graph.stop()
    finally:
        asyncio.run_coroutine_threadsafe(server.stop(), loop).result(5.0)
        loop.call_soon_threadsafe(loop.stop)
