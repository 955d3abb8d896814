"""sim_node's `viewer: true`: MuJoCo's passive viewer where a display exists, headless otherwise."""

import os

import pytest
from graph_client import SIM_PARAMS
from ros_graph import requires_ros, spin_until

pytestmark = [pytest.mark.ros, requires_ros]

NAMESPACE = "/salamander_viewer"


def start_sim(graph, display: bool):
    if not display:
        for name in ("DISPLAY", "WAYLAND_DISPLAY"):
            graph.env.pop(name, None)
    return graph.start("salamander_sim", "sim_node", params_file=SIM_PARAMS, namespace=NAMESPACE,
                       params={"viewer": True, "real_time_factor": 3.0})


def test_viewer_without_a_display_says_so_and_the_sim_runs_on(graph, ros_context):
    import rclpy
    from rclpy.qos import QoSProfile
    from rosgraph_msgs.msg import Clock

    sim = start_sim(graph, display=False)
    assert sim.wait_for("ready", 60), sim.output()
    assert "viewer: no display (DISPLAY and WAYLAND_DISPLAY are unset); running headless" in sim.output()
    node = rclpy.create_node("viewer_probe", context=ros_context)
    stamps: list[float] = []
    node.create_subscription(Clock, "/clock", lambda m: stamps.append(m.clock.sec + m.clock.nanosec * 1e-9),
                             QoSProfile(depth=10))
    try:
        assert spin_until(node, lambda: len(stamps) > 1 and stamps[-1] > stamps[0], 30), sim.output()
        assert sim.popen.poll() is None
    finally:
        node.destroy_node()


@pytest.mark.skipif(not (os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY")),
                    reason="no display: the viewer cannot open here")
def test_viewer_opens_where_a_display_exists(graph):
    sim = start_sim(graph, display=True)
    assert sim.wait_for("viewer: MuJoCo passive viewer open", 60), sim.output()


def test_display_detection():
    from salamander_sim.viewer import display_missing

    assert display_missing({}) == "no display (DISPLAY and WAYLAND_DISPLAY are unset)"
    assert display_missing({"DISPLAY": ":0"}) is None
    assert display_missing({"WAYLAND_DISPLAY": "wayland-0"}) is None
