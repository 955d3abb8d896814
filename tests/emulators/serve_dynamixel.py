"""Serve the emulated bus of 15 XW540-T260 servos on a pseudo-terminal until Ctrl-C.

For trying the bring-up steps of docs/HARDWARE.md by hand without a robot: the printed device
path goes where the robot's USB-RS485 adapter would (`--port` of scripts/calibrate_servos.py,
`port` of dynamixel_node). Test-only, like the emulator itself.

    python tests/emulators/serve_dynamixel.py [--ticks 2=2148,13=1948] [--ids 1-14]
"""

import argparse
import signal
import sys

from dynamixel_bus import EmulatedBus  # this file's own folder is first on sys.path


def parse_ticks(text: str) -> dict[int, int]:
    """`ID=TICKS,...`: initial Present Position per servo (2048 = mid-position)."""
    return {int(k): int(v) for k, v in (item.split("=") for item in text.split(",") if item)}


def parse_ids(text: str) -> range:
    """`FIRST-LAST`: the servo IDs on the bus."""
    first, last = (int(t) for t in text.split("-"))
    return range(first, last + 1)


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--ticks", type=parse_ticks, default={}, help="initial positions, e.g. 2=2148,13=1948")
    p.add_argument("--ids", type=parse_ids, default=range(1, 16), help="servo IDs, e.g. 1-14 [1-15]")
    args = p.parse_args()
    with EmulatedBus(args.ids, initial_ticks=args.ticks) as bus:
        print(f"emulated Dynamixel bus on {bus.port} (IDs {args.ids.start}..{args.ids.stop - 1}, "
              "1000000 baud or any other); Ctrl-C stops it", flush=True)
        signal.sigwait({signal.SIGINT, signal.SIGTERM})
    return 0


if __name__ == "__main__":
    signal.pthread_sigmask(signal.SIG_BLOCK, {signal.SIGINT, signal.SIGTERM})
    sys.exit(main())
