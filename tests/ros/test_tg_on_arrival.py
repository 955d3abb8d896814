"""tg_node applies a new phase velocity when it arrives, not at its next timer tick.

With the slowest allowed period (0.1 s) a velocity that waited for the timer would take
effect 50 ms late on average and up to 100 ms; applied on arrival, the phase_state that
carries it is stamped within a few milliseconds of the send, and the phases move on from
the arrival with the old velocities integrated up to it (no jump).
"""

import time

import numpy as np
import pytest
from graph_client import SIM_PARAMS
from ros_graph import requires_ros, spin_until

pytestmark = [pytest.mark.ros, requires_ros]

NAMESPACE = "/salamander_tg_on_arrival"
PERIOD = 0.1


def test_a_new_phase_velocity_leaves_as_targets_on_arrival(graph, ros_context):
    import rclpy
    from rclpy.qos import QoSProfile
    from sensor_msgs.msg import JointState

    from salamander_msgs.msg import PhaseState, PhaseVelocity

    graph.start("salamander_policy", "tg_node", params_file=SIM_PARAMS, namespace=NAMESPACE,
                params={"use_sim_time": False, "period": PERIOD, "velocity_timeout": 5.0,
                        "apply_on_arrival": True})
    node = rclpy.create_node("tg_probe", namespace=NAMESPACE, context=ros_context)
    states: list[tuple[float, float, tuple, tuple]] = []  # (arrival, stamp, omega, phase)
    targets: list[float] = []
    qos = QoSProfile(depth=50)
    node.create_subscription(PhaseState, "phase_state", lambda m: states.append(
        (time.time(), m.header.stamp.sec + m.header.stamp.nanosec * 1e-9, tuple(m.omega), tuple(m.phase))), qos)
    node.create_subscription(JointState, "joint_targets", lambda m: targets.append(
        m.header.stamp.sec + m.header.stamp.nanosec * 1e-9), qos)
    pub = node.create_publisher(PhaseVelocity, "phase_velocity", qos)
    try:
        assert spin_until(node, lambda: states and pub.get_subscription_count(), 30), "tg_node did not come up"
        delays = []
        for k in range(8):
            omega = (0.2 + 0.1 * k, -0.3, 0.4, 0.5, 0.1)
            sent = time.time()
            pub.publish(PhaseVelocity(omega=list(omega)))
            assert spin_until(node, lambda o=omega: any(s[2] == pytest.approx(o) for s in states), 10)
            first = next(s for s in states if s[2] == pytest.approx(omega))
            delays.append(first[1] - sent)
            assert first[1] in targets or spin_until(node, lambda f=first: f[1] in targets, 5)
            spin_until(node, lambda: False, 0.037 * (k + 1) % PERIOD)  # sends at varied timer phases
        assert max(delays) < 0.3 * PERIOD, f"stamp - send [s]: {np.round(delays, 4).tolist()}"
        # Between two consecutive states the phases advance by the omega of the later state's
        # predecessor (the old velocity up to the arrival), never by more than omega_max * period.
        stamps = np.array([s[1] for s in states])
        phases = np.unwrap(np.array([s[3] for s in states]), axis=0)
        steps = np.abs(np.diff(phases, axis=0)).max(axis=1)
        assert np.all(steps <= np.pi / 2 * np.maximum(np.diff(stamps), 0) + 1e-6)
    finally:
        node.destroy_node()
