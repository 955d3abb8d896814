"""The launch description of one setup, built from salamander_bringup.graph for `ros2 launch`.

Both launch files are this function with their setup's name, so they start what
scripts/run_graph.py starts: the same executables, parameter file, clock remap and DDS
settings. Imports launch and launch_ros, which exist on an apt ROS 2 install only.

Launch arguments: namespace, params_file, chain (events, the default, or timers:
salamander_bringup.graph.CHAINS), domain_id (default: the environment's ROS_DOMAIN_ID,
else 0), discovery (LOCALHOST, the default, SUBNET or SYSTEM_DEFAULT) and for the sim setup real_time_factor
(default: the parameter file's). They are read in an OpaqueFunction, so a bad value stops the
launch with the reason before any node starts.
"""

from __future__ import annotations

from launch import LaunchContext, LaunchDescription
from launch.actions import DeclareLaunchArgument, OpaqueFunction, SetEnvironmentVariable
from launch.substitutions import EnvironmentVariable, LaunchConfiguration
from launch_ros.actions import LifecycleNode, Node

from salamander_bringup import graph
from salamander_ros.ranges import REAL_TIME_FACTOR


def _arguments(setup: str) -> list[DeclareLaunchArgument]:
    arguments = [
        DeclareLaunchArgument("namespace", default_value=graph.DEFAULT_NAMESPACE,
                              description="namespace of every node and topic of the graph"),
        DeclareLaunchArgument("params_file", default_value=str(graph.params_file(setup)),
                              description="parameter file of every node"),
        DeclareLaunchArgument("chain", default_value=graph.DEFAULT_CHAIN, choices=list(graph.CHAINS),
                              description="what drives the control chain: events (low latency) or timers"),
        DeclareLaunchArgument("domain_id",
                              default_value=EnvironmentVariable("ROS_DOMAIN_ID", default_value="0"),
                              description=f"ROS_DOMAIN_ID of the nodes, 0..{graph.MAX_DOMAIN_ID}"),
        DeclareLaunchArgument("discovery", default_value=graph.DEFAULT_DISCOVERY,
                              choices=list(graph.DISCOVERY_RANGES),
                              description="ROS_AUTOMATIC_DISCOVERY_RANGE: SUBNET for a lab network, "
                                          "SYSTEM_DEFAULT for the middleware's own profile"),
    ]
    if setup == "sim":
        arguments.append(DeclareLaunchArgument("real_time_factor", default_value="",
                                               description=f"sim seconds per wall second, {REAL_TIME_FACTOR} "
                                                           "(empty: the parameter file's)"))
    return arguments


def _overrides(context: LaunchContext, setup: str) -> dict[str, dict[str, object]]:
    """Executable -> parameters given as launch arguments (a float stays a double parameter)."""
    overrides = graph.chain(LaunchConfiguration("chain").perform(context))
    if setup != "sim":
        return overrides
    text = LaunchConfiguration("real_time_factor").perform(context).strip()
    if not text:
        return overrides
    try:
        value = float(text)
    except ValueError:
        raise ValueError(f"real_time_factor:={text!r} is not a number, allowed {REAL_TIME_FACTOR}") from None
    rtf = REAL_TIME_FACTOR.check("real_time_factor", value)
    return {**overrides, "sim_node": {"real_time_factor": rtf}}


def _graph(context: LaunchContext, setup: str) -> list:
    """The environment actions, then one Node (LifecycleNode) per executable of the setup."""
    ns = graph.namespace(LaunchConfiguration("namespace").perform(context))
    domain = graph.domain_id(LaunchConfiguration("domain_id").perform(context))
    env = graph.dds_environment(domain, LaunchConfiguration("discovery").perform(context))
    params = LaunchConfiguration("params_file").perform(context)
    overrides = _overrides(context, setup)
    actions: list = [SetEnvironmentVariable(name, value) for name, value in env.items()]
    for package, executable in graph.nodes(setup):
        kind = LifecycleNode if executable in graph.LIFECYCLE else Node
        extra = [overrides[executable]] if executable in overrides else []
        actions.append(kind(package=package, executable=executable, name=executable, namespace=ns,
                            parameters=[params, *extra], remappings=list(graph.remappings(ns)),
                            output="screen"))
    return actions


def launch_description(setup: str) -> LaunchDescription:
    """Arguments of `setup`, then the graph built from their values at launch time."""
    graph.nodes(setup)
    return LaunchDescription([*_arguments(setup), OpaqueFunction(function=_graph, args=[setup])])
