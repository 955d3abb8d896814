#!/usr/bin/env python3
"""Start the salamander graph as processes (the pip route: no `ros2 launch` there).

The same executables, parameter files, clock remap and DDS settings as
salamander_bringup/launch/{sim,hardware}.launch.py, all from salamander_bringup.graph, started
with the environment and command lines of salamander_bringup.processes:

    scripts/run_graph.py --setup sim [--namespace /salamander] [--real-time-factor 3]
        [--domain-id N] [--discovery LOCALHOST|SUBNET|SYSTEM_DEFAULT] [--record FILE.mcap]

Discovery stays on this machine unless `--discovery SUBNET` (a lab network) or `SYSTEM_DEFAULT`
(the middleware's own configuration, e.g. config/dds/fastdds_udp_localhost.xml); the domain is
`--domain-id`, else the environment's ROS_DOMAIN_ID, else 0. Every node subscribes to its own
namespace's clock (`<namespace>/clock`), so two sim graphs in two namespaces do not share one.

Every option is checked before any node starts (a usage error, exit code 2, naming the option,
the value and what is allowed): --real-time-factor in salamander_ros.ranges.REAL_TIME_FACTOR and
for the sim only, --policy an existing directory, --record a file that can be written.

Ctrl-C (or SIGTERM) is forwarded to every node as SIGINT, so each shuts rclpy down cleanly;
a node that does not stop within 5 s is killed. A node that exits on its own stops the whole
graph (exit code: the node's, or 1), since the rest cannot walk without it.
"""

import argparse
import os
import signal
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
# The bringup's and the ranges' modules from this checkout's source (plain Python, importable
# before any build).
sys.path[:0] = [str(ROOT / "salamander_bringup"), str(ROOT / "salamander_ros")]
from salamander_bringup import graph  # noqa: E402
from salamander_bringup.processes import STOP_TIMEOUT, Process, Workspace, graph_ros_args, stop  # noqa: E402
from salamander_ros.ranges import REAL_TIME_FACTOR, option  # noqa: E402

WORKSPACE = Workspace(ROOT)


def start_recorder(setup: str, namespace: str, path: Path) -> Process:
    """recorder_node writing `path`, in the graph's namespace and on its clock (sim time in sim)."""
    command = [str(WORKSPACE.executable("salamander_policy", "recorder_node")),
               *graph_ros_args(setup, namespace, {"path": str(path), "use_sim_time": setup == "sim"})]
    return "recorder_node", WORKSPACE.spawn(command)


def checked(check):
    """An argparse type from one of graph's checks: its ValueError becomes the usage error."""

    def parse(text: str):
        try:
            return check(text)
        except ValueError as err:
            raise argparse.ArgumentTypeError(str(err)) from None

    parse.__name__ = check.__name__  # argparse names the type in its messages
    return parse


def dds_settings(parser: argparse.ArgumentParser, args: argparse.Namespace) -> dict[str, str]:
    """ROS_DOMAIN_ID and ROS_AUTOMATIC_DISCOVERY_RANGE from the options (the domain from the
    environment when not given); a bad ROS_DOMAIN_ID in the environment is a usage error too.
    """
    try:
        return graph.dds_environment(graph.domain_id(args.domain_id), args.discovery)
    except ValueError as err:
        parser.error(f"{err} (give --domain-id)")


def parsed_options() -> tuple[argparse.Namespace, dict[str, str]]:
    """The options, each checked (a usage error otherwise), and the DDS environment they give."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--setup", choices=sorted(graph.SETUPS), required=True)
    parser.add_argument("--namespace", type=checked(graph.namespace), default=graph.DEFAULT_NAMESPACE)
    parser.add_argument("--domain-id", type=checked(graph.domain_id), default=None,
                        help=f"ROS_DOMAIN_ID 0..{graph.MAX_DOMAIN_ID} (default: the environment's, else 0)")
    parser.add_argument("--discovery", type=str.upper, choices=graph.DISCOVERY_RANGES,
                        default=graph.DEFAULT_DISCOVERY,
                        help="LOCALHOST: this machine only (default); SUBNET: a lab network; SYSTEM_DEFAULT: "
                             "the middleware's configuration (FASTRTPS_DEFAULT_PROFILES_FILE)")
    parser.add_argument("--real-time-factor", type=option(REAL_TIME_FACTOR), default=None,
                        help=f"sim only: overrides config/sim.yaml's real_time_factor ({REAL_TIME_FACTOR})")
    parser.add_argument("--policy", default=None, help="policy directory (default: policies/default)")
    parser.add_argument("--chain", choices=list(graph.CHAINS), default=graph.DEFAULT_CHAIN,
                        help="what drives the control chain: events (the parameter files' low-latency "
                             "chain, the default) or the nodes' timers")
    parser.add_argument("--record", type=Path, default=None, metavar="FILE.mcap",
                        help="also record the graph's topics to this MCAP file (docs/INTERFACES.md)")
    args = parser.parse_args()
    if args.real_time_factor is not None and args.setup != "sim":
        parser.error(f"--real-time-factor: sim only, the {args.setup} graph runs on the wall clock")
    if args.policy is not None and not Path(args.policy).is_dir():
        parser.error(f"--policy {args.policy}: no such directory (an exported policy: policy.json, "
                     "policy.pt)")
    if args.record is not None:
        from salamander.mcap_writer import RecordingPathError, check_output_path

        try:
            args.record = check_output_path(args.record)
        except RecordingPathError as err:
            parser.error(f"--record {err}")
    return args, dds_settings(parser, args)


def main() -> int:
    args, dds = parsed_options()
    os.environ.update(dds)  # for the node processes and anything else this script starts
    overrides = graph.chain(args.chain)
    if args.real_time_factor is not None:  # a float: `-p x:=3` would make it an integer parameter
        overrides.setdefault("sim_node", {})["real_time_factor"] = float(args.real_time_factor)
    if args.policy is not None:
        overrides.setdefault("policy_node", {})["policy"] = str(Path(args.policy).resolve())
    stopping = False

    def on_signal(signum, frame):
        nonlocal stopping
        stopping = True

    signal.signal(signal.SIGINT, on_signal)
    signal.signal(signal.SIGTERM, on_signal)
    # The recorder first, so that it is listening when the graph's first messages go out.
    procs: list[Process] = []
    try:
        if args.record:
            procs.append(start_recorder(args.setup, args.namespace, args.record))
        procs += WORKSPACE.start_graph(args.setup, args.namespace, overrides)
    except FileNotFoundError as err:  # not built: nothing of the graph started
        stop(procs)
        raise SystemExit(f"run_graph: {err}") from None
    print(f"run_graph: {args.setup} graph in {args.namespace} (domain {dds['ROS_DOMAIN_ID']}, "
          f"discovery {dds['ROS_AUTOMATIC_DISCOVERY_RANGE']}, clock {graph.clock_topic(args.namespace)}): "
          f"{', '.join(n for n, _ in procs)} (Ctrl-C stops all)", flush=True)
    rc = 0
    while not stopping:
        ended = [(n, p.returncode) for n, p in procs if p.poll() is not None]
        if ended:
            name, code = ended[0]
            print(f"run_graph: {name} exited with code {code}; stopping the graph", file=sys.stderr)
            rc = code or 1
            break
        time.sleep(0.2)
    for name in stop(procs):
        print(f"run_graph: {name} did not stop within {STOP_TIMEOUT:g} s: killed", file=sys.stderr)
    return rc


if __name__ == "__main__":
    sys.exit(main())
