"""`salamander-gait estop` and `salamander-gait reset` against the dynamixel node on the emulated bus."""

import subprocess
import time

import pytest
from emulators.dynamixel_bus import EmulatedBus
from ros_graph import WORKSPACE, requires_ros, ros_env

pytestmark = [pytest.mark.ros, requires_ros]

NAMESPACE = "/salamander_test_gait_hw"


def gait_cli(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run(["bash", "-c", 'source scripts/env.sh >/dev/null && exec salamander-gait "$@"',
                           "salamander-gait", *args, "--namespace", NAMESPACE],
                          cwd=WORKSPACE, env=ros_env(), capture_output=True, text=True, timeout=60)


def test_estop_latches_torque_off_and_reset_turns_it_back_on(graph) -> None:
    with EmulatedBus() as emu:
        node = graph.start(
            "salamander_hw", "dynamixel_node", namespace=NAMESPACE,
            params=dict(port=emu.port, baud_rate=1_000_000, autostart=True, control_rate_hz=50.0,
                        watchdog_timeout_s=10.0, homing_speed=5.0),
        )  # fmt: skip
        assert node.wait_for("torque on", 15.0), graph.report()

        def torque(on: bool, timeout: float = 2.0) -> bool:
            deadline = time.monotonic() + timeout
            while time.monotonic() < deadline:
                with emu.lock:
                    if all(s.torque is on for s in emu.servos.values()):
                        return True
                time.sleep(0.02)
            return False

        assert torque(True)
        r = gait_cli("estop")
        assert r.returncode == 0, r.stderr
        assert f"{NAMESPACE}/dynamixel_node/emergency_stop: success" in r.stdout
        assert torque(False), graph.report()

        r = gait_cli("reset")
        assert r.returncode == 0, (r.stdout, r.stderr, graph.report())
        assert "success: left estop" in r.stdout
        assert torque(True), graph.report()

        r = gait_cli("reset")  # nothing latched now: the node refuses, the command says so
        assert r.returncode == 1
        assert "refused: nothing to reset" in r.stdout
        graph.stop()
