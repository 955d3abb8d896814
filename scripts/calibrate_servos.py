#!/usr/bin/env python3
"""Calibration helper: ping the servos and print their present positions, torque untouched.

Reads the bus settings of `dynamixel_node` from a parameter file (default config/hardware.yaml:
port, baud_rate, servo_ids, direction, zero_offset_ticks, position limits), pings every ID (one
message names every missing or foreign servo) and prints, per joint, the raw Present Position,
the servo angle from its mid-position, the joint angle after direction and zero offset, whether
it lies within the joint's limits, and the servo's voltage, temperature and hardware errors. It
only reads: torque, goals and every other register stay as they are, so the joints can be moved
by hand meanwhile.

- `--zero`: the robot is held in the joint zero pose (every joint at 0 rad); prints the
  `zero_offset_ticks` line for the parameter file that makes the present pose read 0.
- `--watch SECONDS`: prints the joint angles five times a second, for checking each joint's
  `direction` by moving it by hand in its positive sense.

    scripts/calibrate_servos.py [--params config/hardware.yaml] [--port /dev/ttyUSB0]
                                [--baud 1000000] [--zero] [--watch 10]
Exit codes: 0 read, 1 bus error (port, missing servos, no answer), 2 unusable parameter file.
"""

import argparse
import math
import sys
import time
from pathlib import Path

import yaml

from salamander.constants import JOINT_NAMES
from salamander_hw import control_table as ct
from salamander_hw.dynamixel_bus import BusConfig, DynamixelBus, DynamixelError, JointReading, JointServo
from salamander_hw.hw_params import DEFAULTS

ROOT = Path(__file__).resolve().parents[1]
SECTION = "/**/dynamixel_node"


def node_parameters(path: Path) -> dict:
    """The dynamixel_node section of a ROS 2 parameter file, over the node's defaults."""
    data = yaml.safe_load(path.read_text())
    try:
        params = data[SECTION]["ros__parameters"]
    except (KeyError, TypeError):
        raise ValueError(f"{path}: no '{SECTION}: ros__parameters:' section") from None
    return {**DEFAULTS, **params}


def bus_config(params: dict) -> BusConfig:
    """The bus of the node's parameters (validated by BusConfig and JointServo)."""
    n = len(JOINT_NAMES)
    for key in ("servo_ids", "direction", "zero_offset_ticks", "position_min", "position_max"):
        if len(params[key]) != n:
            raise ValueError(f"{key} needs {n} values (order {' '.join(JOINT_NAMES)})")
    joints = tuple(
        JointServo(name, int(params["servo_ids"][k]), int(params["direction"][k]),
                   int(params["zero_offset_ticks"][k]), float(params["position_min"][k]),
                   float(params["position_max"][k]))
        for k, name in enumerate(JOINT_NAMES))
    return BusConfig(port=str(params["port"]), baud_rate=int(params["baud_rate"]), joints=joints,
                     max_comm_retries=int(params["max_comm_retries"]))


def table(bus: DynamixelBus, reading: JointReading) -> str:
    """One line per joint: ticks, servo and joint angle, limits, health."""
    lines = [f"{'joint':<6}{'ID':>4}{'ticks':>7}{'servo_deg':>11}{'joint_deg':>11}  {'limits_deg':<16}"
             f"{'volt':>6}{'temp':>6}  error"]
    for k, joint in enumerate(bus.config.joints):
        health = bus.read_health(k)
        ticks = int(reading.ticks[k])
        servo_deg = math.degrees((ticks - ct.CENTER_TICK) * ct.RAD_PER_TICK)
        inside = joint.position_min <= reading.position[k] <= joint.position_max
        limits = f"[{math.degrees(joint.position_min):.1f}, {math.degrees(joint.position_max):.1f}]"
        lines.append(f"{joint.name:<6}{joint.servo_id:>4}{ticks:>7}{servo_deg:>11.1f}"
                     f"{math.degrees(reading.position[k]):>11.1f}  {limits + ('' if inside else ' OUT'):<16}"
                     f"{health.voltage:>6.1f}{health.temperature:>6.0f}  {health.error_text or '-'}")
    return "\n".join(lines)


def zero_offsets(reading: JointReading) -> list[int]:
    """zero_offset_ticks that make the present pose read 0 rad on every joint."""
    return [int(t) - ct.CENTER_TICK for t in reading.ticks]


def watch(bus: DynamixelBus, seconds: float) -> None:
    names = " ".join(f"{j.name:>6}" for j in bus.config.joints)
    print(f"joint angles [deg], moving a joint in its positive sense must raise its value\n{names}")
    deadline = time.monotonic() + seconds
    while time.monotonic() < deadline:
        reading = bus.read_state()
        print(" ".join(f"{math.degrees(q):>6.1f}" for q in reading.position), flush=True)
        time.sleep(0.2)


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--params", default=str(ROOT / "config" / "hardware.yaml"),
                   help="ROS 2 parameter file with a dynamixel_node section")
    p.add_argument("--port", default=None, help="override the file's port")
    p.add_argument("--baud", type=int, default=None, help="override the file's baud_rate")
    p.add_argument("--zero", action="store_true", help="print zero_offset_ticks for the present pose")
    p.add_argument("--watch", type=float, default=0.0, metavar="SECONDS",
                   help="then print joint angles for this long")
    args = p.parse_args()
    try:
        params = node_parameters(Path(args.params))
        params["port"] = args.port or params["port"]
        params["baud_rate"] = args.baud or params["baud_rate"]
        config = bus_config(params)
    except (OSError, yaml.YAMLError, ValueError) as err:
        print(f"error: {err}", file=sys.stderr)
        return 2
    try:
        with DynamixelBus(config) as bus:
            bus.ping_all()
            print(f"{config.port} at {config.baud_rate} baud: all {len(config.joints)} servos answer "
                  f"(model {ct.MODEL_NUMBER_XW540_T260}, XW540-T260); torque untouched")
            reading = bus.read_state()
            print(table(bus, reading))
            if args.zero:
                print("# the robot held in the joint zero pose; for the parameter file:")
                print(f"zero_offset_ticks: {zero_offsets(reading)}")
            if args.watch > 0:
                watch(bus, args.watch)
    except DynamixelError as err:
        print(f"error: {err}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
