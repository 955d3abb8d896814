"""Simulated graph: sim_node + mocap_node (source sim) + tg_node + policy_node.

    ros2 launch salamander_bringup sim.launch.py [namespace:=/salamander] [real_time_factor:=3]
        [domain_id:=N] [discovery:=LOCALHOST|SUBNET|SYSTEM_DEFAULT] [params_file:=PATH]

The node list, config/sim.yaml, the clock remap (`<namespace>/clock`) and the DDS settings come
from salamander_bringup.graph, as for `scripts/run_graph.py --setup sim`.
"""

from launch import LaunchDescription

from salamander_bringup.launch_graph import launch_description


def generate_launch_description() -> LaunchDescription:
    """The sim setup's launch description."""
    return launch_description("sim")
