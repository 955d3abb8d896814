"""Hardware graph: dynamixel_node + mocap_node (source qualisys) + tg_node + policy_node.

    ros2 launch salamander_policy hardware.launch.py [namespace:=/salamander]

Same executables and parameter file (config/hardware.yaml, calibrate it first) as
`scripts/run_graph.py --setup hardware`. dynamixel_node is a lifecycle node: with
`autostart: false` bring it up with `ros2 lifecycle set <namespace>/dynamixel_node configure`,
then `activate` (torque on, slow homing to the rest posture). After `~/emergency_stop` (or LIMP /
FAULT), `~/reset` homes again from the present positions, the same path as re-activation.
"""

from pathlib import Path

from launch import LaunchDescription
from launch.actions import DeclareLaunchArgument
from launch.substitutions import LaunchConfiguration
from launch_ros.actions import LifecycleNode, Node

import salamander

# The repository's config/ (the core library is installed in editable mode from the repository).
CONFIG = Path(salamander.__file__).resolve().parents[2] / "config"


def generate_launch_description() -> LaunchDescription:
    namespace = LaunchConfiguration("namespace")
    params = LaunchConfiguration("params_file")
    return LaunchDescription([
        DeclareLaunchArgument("namespace", default_value="/salamander"),
        DeclareLaunchArgument("params_file", default_value=str(CONFIG / "hardware.yaml")),
        LifecycleNode(package="salamander_hw", executable="dynamixel_node", name="dynamixel_node",
                      namespace=namespace, parameters=[params], output="screen"),
        Node(package="salamander_mocap", executable="mocap_node", namespace=namespace,
             parameters=[params], output="screen"),
        Node(package="salamander_policy", executable="tg_node", namespace=namespace,
             parameters=[params], output="screen"),
        Node(package="salamander_policy", executable="policy_node", namespace=namespace,
             parameters=[params], output="screen"),
    ])
