"""salamander_bringup: the graph stated once, the launchers that read it, the nodes' one exit convention.

- salamander_bringup.graph: node lists, namespaces, clock topics, domain ids and discovery
  ranges, with a clear error for each kind of bad input (plain Python, no ROS needed).
- scripts/run_graph.py refuses bad DDS and namespace input as usage errors before anything starts.
- Each launch file builds its own setup, and setup.py installs both.
- Every executable of every setup is installed where the launchers look; the sim setup's nodes
  end with exit code 0 on SIGINT and on SIGTERM, and an unusable mocap source is refused (exit 1).
"""

import ast
import signal
import subprocess

import pytest
from graph_client import NAMESPACE, require_policy, start_node
from ros_graph import INSTALL, PYTHON, WORKSPACE, requires_ros, ros_env

from salamander_bringup import graph as bringup

RUN_GRAPH = WORKSPACE / "scripts" / "run_graph.py"
LAUNCH = WORKSPACE / "salamander_bringup" / "launch"


def test_each_setup_lists_its_backend_first_and_the_shared_nodes_after():
    assert [e for _, e in bringup.nodes("sim")] == ["sim_node", "mocap_node", "tg_node", "policy_node"]
    assert [e for _, e in bringup.nodes("hardware")] == ["dynamixel_node", "mocap_node", "tg_node", "policy_node"]
    assert bringup.LIFECYCLE <= {e for _, e in bringup.nodes("hardware")}
    with pytest.raises(ValueError, match="unknown setup 'real': one of hardware, sim"):
        bringup.nodes("real")


def test_each_setup_has_its_parameter_file():
    for setup in bringup.SETUPS:
        path = bringup.params_file(setup)
        assert path == WORKSPACE / "config" / f"{setup}.yaml" and path.is_file()


@pytest.mark.parametrize(("name", "ns", "clock"), [
    ("/salamander", "/salamander", "/salamander/clock"),
    ("salamander/", "/salamander", "/salamander/clock"),
    ("lab/robot_2", "/lab/robot_2", "/lab/robot_2/clock"),
    ("/", "/", "/clock"),
])  # fmt: skip
def test_namespaces_are_made_absolute_and_carry_their_clock(name, ns, clock):
    assert bringup.namespace(name) == ns
    assert bringup.clock_topic(name) == clock
    assert bringup.remappings(name) == (("/clock", clock),)


@pytest.mark.parametrize("name", ["9lives", "/a//b", "sala mander", "/a/b-c", "~/x"])
def test_a_namespace_ros_would_refuse_is_refused_with_the_rule(name):
    with pytest.raises(ValueError, match=r"letters, digits and '_'"):
        bringup.namespace(name)


def test_both_setups_default_to_the_low_latency_chain_and_timers_override_it():
    """The parameter files set the event-driven chain on the EventsExecutor; `timers` puts back
    each chain parameter a bare node declares by default, and nothing else."""
    import yaml

    for setup in bringup.SETUPS:
        params = yaml.safe_load(bringup.params_file(setup).read_text())
        policy, tg = params["/**/policy_node"]["ros__parameters"], params["/**/tg_node"]["ros__parameters"]
        assert (policy["trigger"], policy["executor"]) == ("pose", "events"), setup
        assert (tg["apply_on_arrival"], tg["executor"]) == (True, "events"), setup
    assert bringup.chain(bringup.DEFAULT_CHAIN) == {}
    assert bringup.chain("timers") == {
        "policy_node": {"trigger": "timer", "executor": "single_threaded"},
        "tg_node": {"apply_on_arrival": False, "executor": "single_threaded"}}
    with pytest.raises(ValueError, match="unknown chain 'polling': one of events, timers"):
        bringup.chain("polling")


def test_the_domain_comes_from_the_value_then_the_environment_then_zero():
    assert bringup.domain_id(7, {"ROS_DOMAIN_ID": "3"}) == 7
    assert bringup.domain_id("12") == 12
    assert bringup.domain_id(None, {"ROS_DOMAIN_ID": "3"}) == 3
    assert bringup.domain_id(None, {"ROS_DOMAIN_ID": ""}) == 0
    assert bringup.domain_id(None, {}) == 0
    assert bringup.domain_id(bringup.MAX_DOMAIN_ID) == 232


@pytest.mark.parametrize(("value", "env", "message"), [
    (233, {}, "domain id 233 is outside 0..232"),
    (-1, {}, "domain id -1 is outside 0..232"),
    ("seven", {}, "domain id 'seven' is not a whole number 0..232"),
    (None, {"ROS_DOMAIN_ID": "abc"}, "ROS_DOMAIN_ID 'abc' is not a whole number 0..232"),
    (None, {"ROS_DOMAIN_ID": "300"}, "ROS_DOMAIN_ID 300 is outside 0..232"),
])  # fmt: skip
def test_a_bad_domain_is_refused_naming_where_it_came_from(value, env, message):
    with pytest.raises(ValueError) as err:
        bringup.domain_id(value, env)
    assert str(err.value) == message


def test_dds_environment_is_localhost_unless_another_range_is_asked_for():
    assert bringup.dds_environment(5) == {"ROS_DOMAIN_ID": "5", "ROS_AUTOMATIC_DISCOVERY_RANGE": "LOCALHOST"}
    assert bringup.dds_environment(0, "subnet")["ROS_AUTOMATIC_DISCOVERY_RANGE"] == "SUBNET"
    assert bringup.dds_environment(0, "system_default")["ROS_AUTOMATIC_DISCOVERY_RANGE"] == "SYSTEM_DEFAULT"
    with pytest.raises(ValueError, match="discovery 'lan': one of LOCALHOST, SUBNET, SYSTEM_DEFAULT"):
        bringup.dds_environment(0, "lan")


@pytest.mark.parametrize(("args", "env", "message"), [
    (["--domain-id", "233"], {}, "argument --domain-id: domain id 233 is outside 0..232"),
    (["--discovery", "lan"], {}, "argument --discovery: invalid choice: 'LAN'"),
    (["--namespace", "9lives"], {}, "argument --namespace: namespace '9lives'"),
    ([], {"ROS_DOMAIN_ID": "abc"}, "ROS_DOMAIN_ID 'abc' is not a whole number 0..232 (give --domain-id)"),
])  # fmt: skip
def test_run_graph_refuses_bad_dds_and_namespace_input_before_starting(args, env, message):
    r = subprocess.run([PYTHON, str(RUN_GRAPH), "--setup", "sim", *args], capture_output=True, text=True,
                       env=ros_env(env), timeout=60)
    assert r.returncode == 2 and message in r.stderr, r.stderr
    assert "run_graph: sim graph" not in r.stdout  # nothing started


def test_each_launch_file_builds_its_own_setup_and_is_installed():
    calls = {}
    for path in sorted(LAUNCH.glob("*.launch.py")):
        tree = ast.parse(path.read_text())
        imported = {(n.module, a.name) for n in ast.walk(tree) if isinstance(n, ast.ImportFrom) for a in n.names}
        assert ("salamander_bringup.launch_graph", "launch_description") in imported, path.name
        calls[path.name] = [c.args[0].value for c in ast.walk(tree)
                            if isinstance(c, ast.Call) and getattr(c.func, "id", "") == "launch_description"]
    assert calls == {f"{setup}.launch.py": [setup] for setup in bringup.SETUPS}
    setup_py = (WORKSPACE / "salamander_bringup" / "setup.py").read_text()
    assert '(f"share/{PACKAGE}/launch", glob("launch/*.launch.py"))' in setup_py


@pytest.mark.ros
@requires_ros
def test_every_executable_of_every_setup_is_installed_where_the_launchers_look():
    for setup in bringup.SETUPS:
        for package, executable in bringup.nodes(setup):
            assert (INSTALL / package / "lib" / package / executable).is_file(), (setup, package, executable)
        assert (INSTALL / "salamander_bringup" / "share" / "salamander_bringup" / "launch" / f"{setup}.launch.py").is_file()


@pytest.mark.ros
@pytest.mark.slow
@requires_ros
def test_sim_nodes_exit_0_on_sigint_and_sigterm(graph):
    require_policy()
    stop_with = {"sim_node": signal.SIGTERM, "mocap_node": signal.SIGINT, "tg_node": signal.SIGINT,
                 "policy_node": signal.SIGTERM}
    procs = {e: start_node(graph, package, e, 1.0) for package, e in bringup.nodes("sim")}
    for name in ("sim_node", "tg_node", "policy_node"):
        assert procs[name].wait_for("ready", timeout=90), graph.report()
    for name, proc in procs.items():
        assert proc.popen.poll() is None, graph.report()
        proc.popen.send_signal(stop_with[name])
    for name, proc in procs.items():
        assert proc.popen.wait(timeout=20) == 0, f"{name} after {stop_with[name].name}:\n{proc.output()}"
        assert "Traceback" not in proc.output(), proc.output()


@pytest.mark.ros
@requires_ros
def test_mocap_node_refuses_an_unknown_source(graph):
    proc = graph.start("salamander_mocap", "mocap_node", namespace=NAMESPACE, params={"source": "vicon"})
    assert proc.popen.wait(timeout=60) == 1, proc.output()
    assert "refusing to start: parameter source: 'vicon', allowed one of 'sim', 'qualisys'" in proc.output()
    assert "Traceback" not in proc.output()
