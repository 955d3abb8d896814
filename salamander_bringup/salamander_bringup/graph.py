"""The salamander graph, stated once: the executables of each setup, the parameter file they
share, and the settings that keep one graph apart from another (namespace, clock, DDS domain).

The launch files (apt route), scripts/run_graph.py (pip route) and the graph tests all read this
module, so the three start the same graph. Plain Python without rclpy or launch, because the
launcher script imports it before any ROS environment exists.

Clock: sim_node publishes `/clock`, and every node with `use_sim_time` subscribes to `/clock`
(rclpy's own subscription, an absolute name). Both launchers remap `/clock` to
`<namespace>/clock` for every node of a graph, so two simulated graphs in two namespaces run on
two clocks, even on one machine and one domain; rclpy applies the remap rule to its clock
subscription as to any other (docs/GRAPH.md).
"""

from __future__ import annotations

import os
import re
from collections.abc import Mapping
from pathlib import Path

SETUPS: dict[str, tuple[tuple[str, str], ...]] = {
    "sim": (("salamander_sim", "sim_node"), ("salamander_mocap", "mocap_node"),
            ("salamander_policy", "tg_node"), ("salamander_policy", "policy_node")),
    "hardware": (("salamander_hw", "dynamixel_node"), ("salamander_mocap", "mocap_node"),
                 ("salamander_policy", "tg_node"), ("salamander_policy", "policy_node")),
}
"""(package, executable) per setup, in start order: the backend first, the policy last."""

CHAINS: dict[str, dict[str, dict[str, object]]] = {
    "events": {},
    "timers": {"policy_node": {"trigger": "timer", "executor": "single_threaded"},
               "tg_node": {"apply_on_arrival": False, "executor": "single_threaded"}},
}
"""Parameter overrides of the control chain, by name. `events` is the setups' parameter files
as they are: the pose at the period boundary starts the policy's period, a new phase velocity
leaves as targets at once, both nodes on rclpy's EventsExecutor (pose to joint targets in about
3 ms). `timers` runs the policy on its 0.1 s timer and applies a new velocity at the next TG
tick (about 31 ms): the chain to pick when the pose stream is slower or more irregular than
the 0.1 s period (each period then waits for the watchdog), or where rclpy's EventsExecutor,
experimental in Jazzy, is not wanted (docs/INTERFACES.md, "Timing of the control chain")."""
DEFAULT_CHAIN = "events"


def chain(name: str) -> dict[str, dict[str, object]]:
    """A copy of chain `name`'s overrides, for the caller to add to; ValueError for an unknown chain."""
    try:
        return {node: dict(params) for node, params in CHAINS[name].items()}
    except KeyError:
        raise ValueError(f"unknown chain {name!r}: one of {', '.join(CHAINS)}") from None


LIFECYCLE = frozenset({"dynamixel_node"})
"""Executables that are lifecycle nodes (launch_ros starts them as LifecycleNode)."""

DEFAULT_NAMESPACE = "/salamander"
CLOCK = "/clock"
DISCOVERY_RANGES = ("LOCALHOST", "SUBNET", "SYSTEM_DEFAULT")
"""ROS_AUTOMATIC_DISCOVERY_RANGE values offered: this machine only (the default), the lab's
subnet (Jazzy's own default, which would let two graphs on one domain across a lab mix), or the
middleware's own configuration, e.g. the UDP-only loopback profile
config/dds/fastdds_udp_localhost.xml in FASTRTPS_DEFAULT_PROFILES_FILE (docs/ROS.md, "Transports
and crashed nodes")."""
DEFAULT_DISCOVERY = "LOCALHOST"
MAX_DOMAIN_ID = 232  # Fast DDS maps the domain to UDP ports; above 232 they exceed 65535

_TOKEN = re.compile(r"[A-Za-z_][A-Za-z0-9_]*")


def nodes(setup: str) -> tuple[tuple[str, str], ...]:
    """(package, executable) of every node `setup` starts; ValueError for an unknown setup."""
    try:
        return SETUPS[setup]
    except KeyError:
        raise ValueError(f"unknown setup {setup!r}: one of {', '.join(sorted(SETUPS))}") from None


def params_file(setup: str) -> Path:
    """config/<setup>.yaml of the checkout or of the installed core (salamander.resources)."""
    nodes(setup)
    from salamander.resources import data_path  # the core: only where a parameter file is wanted

    return data_path("config", f"{setup}.yaml")


def namespace(name: str) -> str:
    """`name` as an absolute ROS namespace ("salamander" -> "/salamander", "/" stays "/").

    ValueError for a name ROS would refuse, said before any node starts instead of by each one.
    """
    stripped = name.strip("/")
    if stripped and not all(_TOKEN.fullmatch(token) for token in stripped.split("/")):
        raise ValueError(f"namespace {name!r}: each part between '/' must be letters, digits and '_', "
                         "not starting with a digit")
    return "/" + stripped


def clock_topic(ns: str) -> str:
    """The clock topic of the graph in namespace `ns`: `<ns>/clock` (`/clock` in the root)."""
    ns = namespace(ns)
    return CLOCK if ns == "/" else ns + CLOCK


def remappings(ns: str) -> tuple[tuple[str, str], ...]:
    """Remap rules (from, to) for every node of the graph in `ns`: its own clock."""
    return ((CLOCK, clock_topic(ns)),)


def domain_id(value: str | int | None, environ: Mapping[str, str] | None = None) -> int:
    """A checked ROS_DOMAIN_ID: `value`, or (None) the environment's, or 0 when that is unset.

    An empty string means unset, as it does to rcl.
    """
    if value is None:
        value = (os.environ if environ is None else environ).get("ROS_DOMAIN_ID", "")
        where = "ROS_DOMAIN_ID"
    else:
        where = "domain id"
    if isinstance(value, str):
        text = value.strip()
        if not text:
            return 0
        if not text.isdigit():
            raise ValueError(f"{where} {value!r} is not a whole number 0..{MAX_DOMAIN_ID}")
        value = int(text)
    if not 0 <= value <= MAX_DOMAIN_ID:
        raise ValueError(f"{where} {value} is outside 0..{MAX_DOMAIN_ID}")
    return value


def dds_environment(domain: int, discovery: str = DEFAULT_DISCOVERY) -> dict[str, str]:
    """The environment variables that put a graph's processes on `domain` with `discovery`."""
    scope = discovery.upper()
    if scope not in DISCOVERY_RANGES:
        raise ValueError(f"discovery {discovery!r}: one of {', '.join(DISCOVERY_RANGES)}")
    return {"ROS_DOMAIN_ID": str(domain_id(domain)), "ROS_AUTOMATIC_DISCOVERY_RANGE": scope}
