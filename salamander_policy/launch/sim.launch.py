"""Simulated graph: sim_node + mocap_node (source sim) + tg_node + policy_node.

    ros2 launch salamander_policy sim.launch.py [namespace:=/salamander] [real_time_factor:=1.0]

Same executables and parameter file (config/sim.yaml) as `scripts/run_graph.py --setup sim`.
"""

from pathlib import Path

from launch import LaunchDescription
from launch.actions import DeclareLaunchArgument
from launch.substitutions import LaunchConfiguration
from launch_ros.actions import Node
from launch_ros.parameter_descriptions import ParameterValue

import salamander

# The repository's config/ (the core library is installed in editable mode from the repository).
CONFIG = Path(salamander.__file__).resolve().parents[2] / "config"


def generate_launch_description() -> LaunchDescription:
    namespace = LaunchConfiguration("namespace")
    params = LaunchConfiguration("params_file")
    rtf = ParameterValue(LaunchConfiguration("real_time_factor"), value_type=float)  # a double
    nodes = [
        Node(package="salamander_sim", executable="sim_node", namespace=namespace,
             parameters=[params, {"real_time_factor": rtf}], output="screen"),
        Node(package="salamander_mocap", executable="mocap_node", namespace=namespace,
             parameters=[params], output="screen"),
        Node(package="salamander_policy", executable="tg_node", namespace=namespace,
             parameters=[params], output="screen"),
        Node(package="salamander_policy", executable="policy_node", namespace=namespace,
             parameters=[params], output="screen"),
    ]
    return LaunchDescription([
        DeclareLaunchArgument("namespace", default_value="/salamander"),
        DeclareLaunchArgument("params_file", default_value=str(CONFIG / "sim.yaml")),
        DeclareLaunchArgument("real_time_factor", default_value="1.0"),
        *nodes,
    ])
