"""Hardware graph: dynamixel_node + mocap_node (source qualisys) + tg_node + policy_node.

    ros2 launch salamander_bringup hardware.launch.py [namespace:=/salamander] [domain_id:=N]
        [discovery:=LOCALHOST|SUBNET|SYSTEM_DEFAULT] [params_file:=PATH]

The node list, config/hardware.yaml (calibrate it first) and the DDS settings come from
salamander_bringup.graph, as for `scripts/run_graph.py --setup hardware`; a lab network whose
mocap or operator computers take part needs `discovery:=SUBNET` and the lab's `domain_id`.
dynamixel_node is a lifecycle node: with `autostart: false` bring it up with
`ros2 lifecycle set <namespace>/dynamixel_node configure`, then `activate` (torque on, slow
homing to the rest posture). After `~/emergency_stop` (or LIMP / FAULT), `~/reset` homes again
from the present positions, the same path as re-activation.
"""

from launch import LaunchDescription

from salamander_bringup.launch_graph import launch_description


def generate_launch_description() -> LaunchDescription:
    """The hardware setup's launch description."""
    return launch_description("hardware")
