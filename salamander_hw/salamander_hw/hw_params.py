"""Parameters of the dynamixel node, declared with typed defaults and read once into configs.

Kept out of the node so the node file holds only ROS wiring; every number goes into
`BusConfig` / `SafetyConfig`, which validate it.
"""

import math
from dataclasses import dataclass

from rclpy.node import Node

from salamander.constants import JOINT_NAMES
from salamander_hw.dynamixel_bus import BusConfig, JointServo
from salamander_hw.safety import SafetyConfig

N = len(JOINT_NAMES)
DEFAULTS: dict[str, object] = {
    "port": "/dev/ttyUSB0",
    "baud_rate": 1_000_000,
    "servo_ids": list(range(1, N + 1)),
    "direction": [1] * N,
    "zero_offset_ticks": [0] * N,
    "position_min": [-math.pi / 2] * N,
    "position_max": [math.pi / 2] * N,
    "position_p_gain": 800,
    "position_i_gain": 0,
    "position_d_gain": 0,
    "profile_velocity": 0,
    "profile_acceleration": 0,
    "control_rate_hz": 50.0,
    "watchdog_timeout_s": 0.5,
    "fault_behaviour": "hold",
    "bus_watchdog_20ms": 25,
    "max_comm_retries": 2,
    "max_comm_failures": 3,
    "homing_speed": 0.2,
    "max_joint_speed": 2.0,
    "fast_sync_read": False,
    "autostart": False,
}


@dataclass(frozen=True)
class HwSettings:
    """Everything the node reads from its parameters."""

    bus: BusConfig
    safety: SafetyConfig
    control_rate_hz: float
    autostart: bool


def declare(node: Node) -> None:
    """Declare every parameter with its typed default."""
    for name, value in DEFAULTS.items():
        node.declare_parameter(name, value)


def read(node: Node) -> HwSettings:
    """Read the parameters once; ValueError says which one is wrong."""
    p = {name: node.get_parameter(name).value for name in DEFAULTS}
    for name in ("servo_ids", "direction", "zero_offset_ticks", "position_min", "position_max"):
        if len(p[name]) != N:
            raise ValueError(f"parameter {name} needs {N} values (order {JOINT_NAMES})")
    joints = tuple(
        JointServo(
            JOINT_NAMES[k],
            int(p["servo_ids"][k]),
            int(p["direction"][k]),
            int(p["zero_offset_ticks"][k]),
            float(p["position_min"][k]),
            float(p["position_max"][k]),
        )  # fmt: skip
        for k in range(N)
    )
    bus = BusConfig(
        port=str(p["port"]),
        baud_rate=int(p["baud_rate"]),
        joints=joints,
        position_p_gain=int(p["position_p_gain"]),
        position_i_gain=int(p["position_i_gain"]),
        position_d_gain=int(p["position_d_gain"]),
        profile_velocity=int(p["profile_velocity"]),
        profile_acceleration=int(p["profile_acceleration"]),
        bus_watchdog_20ms=int(p["bus_watchdog_20ms"]),
        max_comm_retries=int(p["max_comm_retries"]),
        fast_sync_read=bool(p["fast_sync_read"]),
    )
    safety = SafetyConfig(
        target_timeout_s=float(p["watchdog_timeout_s"]),
        fault_behaviour=str(p["fault_behaviour"]),
        max_comm_failures=int(p["max_comm_failures"]),
        homing_speed=float(p["homing_speed"]),
        max_joint_speed=float(p["max_joint_speed"]),
    )
    rate = float(p["control_rate_hz"])
    if rate <= 0:
        raise ValueError("control_rate_hz must be positive")
    return HwSettings(bus, safety, rate, bool(p["autostart"]))
