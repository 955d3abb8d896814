"""scripts/calibrate_servos.py against the emulated bus: what it prints, and that it only reads."""

import os
import re
import subprocess
import sys

import yaml
from emulators.dynamixel_bus import EmulatedBus
from ros_graph import WORKSPACE, ros_env

SCRIPT = WORKSPACE / "scripts" / "calibrate_servos.py"
DIRECTION = [1, -1] + [1] * 13  # lf_2 mounted reversed


def params_file(tmp_path, **overrides) -> str:
    base = yaml.safe_load((WORKSPACE / "config" / "hardware.yaml").read_text())
    section = base["/**/dynamixel_node"]["ros__parameters"]
    section.update(direction=DIRECTION, **overrides)
    path = tmp_path / "hardware.yaml"
    path.write_text(yaml.safe_dump({"/**/dynamixel_node": {"ros__parameters": section}}))
    return str(path)


def calibrate(port: str, params: str, *args: str) -> subprocess.CompletedProcess:
    env = ros_env()
    env["PYTHONPATH"] = os.pathsep.join([str(WORKSPACE / "salamander_hw"), env["PYTHONPATH"]])
    return subprocess.run([sys.executable, str(SCRIPT), "--params", params, "--port", port,
                           "--baud", "1000000", *args], env=env, capture_output=True, text=True,
                          timeout=60)


def row(out: str, joint: str) -> list[str]:
    (line,) = [l for l in out.splitlines() if l.split() and l.split()[0] == joint]
    return line.split()


def test_prints_present_positions_and_zero_offsets_without_writing(tmp_path):
    with EmulatedBus(initial_ticks={2: 2148, 13: 1948}) as emu:
        r = calibrate(emu.port, params_file(tmp_path), "--zero")
        assert r.returncode == 0, r.stderr
        assert "all 15 servos answer" in r.stdout
        lf_2 = row(r.stdout, "lf_2")
        assert lf_2[1:5] == ["2", "2148", "8.8", "-8.8"]  # 100 ticks = 8.79 deg, reversed servo
        assert row(r.stdout, "s_1")[1:5] == ["13", "1948", "-8.8", "-8.8"]
        assert row(r.stdout, "lf_1")[1:5] == ["1", "2048", "0.0", "0.0"]
        assert row(r.stdout, "lf_1")[-3:] == ["12.0", "35", "-"]  # volts, deg C, no error
        offsets = re.search(r"^zero_offset_ticks: (\[.*\])$", r.stdout, re.M).group(1)
        assert yaml.safe_load(offsets) == [0, 100] + [0] * 10 + [-100, 0, 0]
        assert all(not s.writes for s in emu.servos.values())  # nothing written, torque untouched

        # the printed offsets in the parameter file: the same pose now reads 0 on every joint
        r = calibrate(emu.port, params_file(tmp_path, zero_offset_ticks=yaml.safe_load(offsets)))
        assert r.returncode == 0, r.stderr
        assert all(row(r.stdout, j)[4] in ("0.0", "-0.0") for j in ("lf_1", "lf_2", "s_1", "rh_3"))


def test_position_outside_the_limits_is_marked(tmp_path):
    with EmulatedBus(initial_ticks={7: 2048 + 1100}) as emu:  # 96.7 deg, limit 90
        r = calibrate(emu.port, params_file(tmp_path))
        assert r.returncode == 0, r.stderr
        assert "OUT" in row(r.stdout, "rf_1") and "OUT" not in row(r.stdout, "rf_2")


def test_missing_servos_and_a_bad_file_are_named(tmp_path):
    with EmulatedBus(ids=range(1, 14)) as emu:
        r = calibrate(emu.port, params_file(tmp_path))
        assert r.returncode == 1
        assert "missing servo IDs 14, 15" in r.stderr
    bad = tmp_path / "bad.yaml"
    bad.write_text("/**/mocap_node:\n  ros__parameters: {}\n")
    r = calibrate("/dev/null", str(bad))
    assert r.returncode == 2 and "no '/**/dynamixel_node: ros__parameters:' section" in r.stderr


def test_the_standalone_emulator_serves_the_helper_as_the_bring_up_guide_runs_them(tmp_path):
    serve = subprocess.Popen([sys.executable, str(WORKSPACE / "tests" / "emulators" / "serve_dynamixel.py"),
                              "--ticks", "5=2248"], stdout=subprocess.PIPE, text=True)
    try:
        port = re.search(r"emulated Dynamixel bus on (\S+)", serve.stdout.readline()).group(1)
        r = calibrate(port, params_file(tmp_path))
        assert r.returncode == 0, r.stderr
        assert row(r.stdout, "lh_2")[1:4] == ["5", "2248", "17.6"]
    finally:
        serve.send_signal(2)
        assert serve.wait(timeout=10) == 0
