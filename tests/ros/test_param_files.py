"""config/{sim,hardware}.yaml name only parameters that their nodes declare, with the file's values.

rclpy ignores a parameter-file key that no node declares, and a section whose node name has a
typo matches nothing, so a misspelt `watchdog_timeout_s` would leave the default in force
without a word. Each node of a setup is started as a process with the file (in a namespace, so
the `/**/name` wildcards are exercised too) and asked over its parameter services, which see
exactly what the node declared, wherever and however it declared it (mocap_node declares the
Qualisys parameters only when source is qualisys). A value of the wrong type already makes the
node refuse to start, which fails here as well.

The same services show that every parameter is read-only (the nodes read them once, so a live
change would be ignored): described with a description and, for numbers, a range, and refused
by SetParameters with the reason, as `ros2 param set` would be.
"""

import math

import pytest
import yaml
from graph_client import require_policy
from ros_graph import RosGraph, call_service, requires_ros, spin_until

from salamander_bringup import graph as bringup

pytestmark = [pytest.mark.ros, pytest.mark.slow, requires_ros]

PACKAGES = {executable: package for nodes in bringup.SETUPS.values() for package, executable in nodes}


def setup_nodes(setup: str) -> set[str]:
    """Executables the launchers start for `setup` (the file's users)."""
    return {executable for _, executable in bringup.nodes(setup)}


def sections(path) -> dict[str, dict]:
    """Node name -> ros__parameters of each `/**/name` section."""
    data = yaml.safe_load(path.read_text())
    out = {}
    for key, body in data.items():
        assert key.startswith("/**/"), f"{path.name}: section {key!r} is not namespace-independent"
        out[key.removeprefix("/**/")] = body["ros__parameters"]
    return out


def same(a: object, b: object) -> bool:
    if isinstance(a, list | tuple):
        return len(a) == len(b) and all(same(x, y) for x, y in zip(a, b, strict=True))
    if isinstance(a, float) or isinstance(b, float):
        return math.isclose(float(a), float(b), rel_tol=1e-12, abs_tol=1e-12)
    return a == b


BUILTIN = {"use_sim_time", "start_type_description_service"}  # rclpy's own, not the node's


def check_read_only(node, name: str, declared: dict[str, object]) -> None:
    """Every parameter `name` declared is read-only, described, ranged if numeric; set is refused."""
    from rcl_interfaces.msg import ParameterType
    from rcl_interfaces.srv import DescribeParameters, SetParameters
    from rclpy.parameter import Parameter

    own = sorted(set(declared) - BUILTIN)
    describer = node.create_client(DescribeParameters, f"{name}/describe_parameters")
    setter = node.create_client(SetParameters, f"{name}/set_parameters")
    assert spin_until(node, lambda: describer.service_is_ready() and setter.service_is_ready(), 30.0)
    descriptors = call_service(node, describer, DescribeParameters.Request(names=own)).descriptors
    for d in descriptors:
        assert d.read_only and d.description, f"{name}: {d.name} is not read-only with a description"
        if d.type in (ParameterType.PARAMETER_INTEGER, ParameterType.PARAMETER_DOUBLE):
            assert d.integer_range or d.floating_point_range, f"{name}: {d.name} has no range"
    first = next(n for n in own if isinstance(declared[n], bool | int | float | str))
    request = SetParameters.Request(parameters=[Parameter(first, value=declared[first]).to_parameter_msg()])
    result = call_service(node, setter, request).results[0]
    assert not result.successful, f"{name}: {first} was set live"
    assert result.reason == f"Trying to set a read-only parameter: {first}.", result.reason


def node_parameters(node, name: str, timeout: float) -> dict[str, object]:
    """All parameters `name` declared, with their values, over its parameter services."""
    from rcl_interfaces.srv import GetParameters, ListParameters
    from rclpy.parameter import parameter_value_to_python

    lister = node.create_client(ListParameters, f"{name}/list_parameters")
    getter = node.create_client(GetParameters, f"{name}/get_parameters")
    assert spin_until(node, lambda: lister.service_is_ready() and getter.service_is_ready(), timeout), (
        f"{name}: no parameter services"
    )
    request = ListParameters.Request(depth=ListParameters.Request.DEPTH_RECURSIVE)
    names = list(call_service(node, lister, request).result.names)
    values = call_service(node, getter, GetParameters.Request(names=names)).values
    return {n: parameter_value_to_python(v) for n, v in zip(names, values, strict=True)}


@pytest.mark.parametrize("setup", ["sim", "hardware"])
def test_every_key_is_a_declared_parameter_and_applied(setup, tmp_path, ros_context) -> None:
    import rclpy

    require_policy()  # policy_node loads it at start
    path = bringup.params_file(setup)
    files = sections(path)
    assert set(files) == setup_nodes(setup), f"{path.name}: sections {sorted(files)}"
    namespace = f"/salamander_params_{setup}"
    with RosGraph(tmp_path / "logs") as graph:
        procs = {name: graph.start(PACKAGES[name], name, params_file=path, namespace=namespace)
                 for name in files}  # fmt: skip
        node = rclpy.create_node("param_probe", namespace=namespace, context=ros_context)
        try:
            for name, expected in files.items():
                declared = node_parameters(node, name, 90.0)
                assert procs[name].popen.poll() is None, graph.report()
                unknown = sorted(set(expected) - set(declared))
                assert not unknown, f"{path.name}: {name} does not declare {unknown}"
                wrong = {k: (v, declared[k]) for k, v in expected.items() if not same(v, declared[k])}
                assert not wrong, f"{path.name}: {name} file value vs node value {wrong}"
                check_read_only(node, name, declared)
        finally:
            node.destroy_node()
