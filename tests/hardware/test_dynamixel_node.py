"""The dynamixel node as its own process against the emulated bus in this test process."""

import time

import pytest
from emulators.dynamixel_bus import EmulatedBus
from ros_graph import requires_ros, spin_until

from salamander.constants import JOINT_NAMES, TG_OFFSET

pytestmark = [pytest.mark.ros, requires_ros]

NAMESPACE = "/salamander_test_hw"


def test_targets_reach_goal_registers_and_stale_targets_go_limp(graph, ros_context) -> None:
    from rclpy.qos import QoSProfile
    from sensor_msgs.msg import JointState

    with EmulatedBus() as emu:
        node_proc = graph.start(
            "salamander_hw", "dynamixel_node", namespace=NAMESPACE,
            params=dict(port=emu.port, baud_rate=1_000_000, autostart=True,
                        control_rate_hz=50.0, watchdog_timeout_s=0.4, fault_behaviour="limp",
                        homing_speed=5.0, max_joint_speed=10.0, bus_watchdog_20ms=25),
        )  # fmt: skip
        assert node_proc.wait_for("torque on", 15.0), graph.report()
        # homing: lf_2 (ID 2) reaches the rest posture TG_OFFSET = 31 deg -> 2048 + 352.7
        deadline = time.monotonic() + 5.0
        while emu.servos[2].get(116, 4) != 2401 and time.monotonic() < deadline:
            time.sleep(0.05)
        assert emu.servos[2].get(116, 4) == 2401

        import rclpy

        node = rclpy.create_node("target_pub", namespace=NAMESPACE, context=ros_context)
        pub = node.create_publisher(JointState, "joint_targets", QoSProfile(depth=1))
        states: list[JointState] = []
        node.create_subscription(JointState, "joint_states", states.append, 10)
        target = JointState(name=list(JOINT_NAMES), position=[0.0] * 15)
        target.position[1] = TG_OFFSET
        target.position[0] = 0.1  # lf_1 on ID 1: 2048 + 65.2 -> 2113

        def reached() -> bool:
            pub.publish(target)
            return emu.servos[1].get(116, 4) == 2113

        assert spin_until(node, reached, 10.0), graph.report()
        assert spin_until(node, lambda: len(states) > 0, 5.0)
        assert list(states[-1].name) == list(JOINT_NAMES)
        assert all(s.torque for s in emu.servos.values())

        # no more targets: after 0.4 s the node goes limp (torque off on every servo)
        deadline = time.monotonic() + 3.0
        while any(s.torque for s in emu.servos.values()) and time.monotonic() < deadline:
            time.sleep(0.05)
        assert not any(s.torque for s in emu.servos.values()), graph.report()
        assert node_proc.wait_for("limp", 2.0)
        node.destroy_node()
        graph.stop()
