"""Support for ROS tests: the colcon workspace, an isolated DDS domain, node processes.

Not a test module. Node executables are started straight from install/<pkg>/lib/<pkg>/ so the
tests need neither the ros2 CLI nor launch (absent on the PyPI route, docs/ROS.md). Every process of one pytest session shares one ROS_DOMAIN_ID
and talks over UDP on the loopback interface only (TEST_DDS), so parallel CI jobs and a lab graph
cannot interfere.
"""

from __future__ import annotations

import contextlib
import ctypes
import importlib.util
import json
import os
import signal
import subprocess
import sys
import threading
import time
from collections.abc import Callable, Iterator, Sequence
from pathlib import Path

import pytest

WORKSPACE = Path(__file__).resolve().parents[1]
INSTALL = WORKSPACE / "install"
VENV = WORKSPACE / ".venv"
BRINGUP = WORKSPACE / "salamander_bringup"  # salamander_bringup.graph: the graph's node list
PYTHON = str(VENV / "bin" / "python") if (VENV / "bin" / "python").exists() else sys.executable
PY_DIR = f"python{sys.version_info.major}.{sys.version_info.minor}"
# 100..199: clear of the default domain 0 and below the 232 limit of DDS port mapping.
DOMAIN_ID = int(os.environ.get("SALAMANDER_TEST_DOMAIN_ID") or 100 + os.getpid() % 100)
TEST_DDS = {"ROS_AUTOMATIC_DISCOVERY_RANGE": "SYSTEM_DEFAULT",
            "FASTRTPS_DEFAULT_PROFILES_FILE": str(WORKSPACE / "config" / "dds" / "fastdds_udp_localhost.xml")}
"""Transport of the test processes: UDP on loopback, without Fast DDS's shared memory. The suite
kills nodes on purpose (SIGKILL), and Fast DDS's shared-memory transport does not always recover
from unclean deaths: a process started after them can be left hearing nothing (docs/ROS.md,
"Transports and crashed nodes"). SYSTEM_DEFAULT makes rmw_fastrtps_cpp take the transports
from the profile instead of adding shared memory as LOCALHOST does."""
RUN_GRAPH_DDS = ("--discovery", TEST_DDS["ROS_AUTOMATIC_DISCOVERY_RANGE"])
"""scripts/run_graph.py's option that keeps the graph it starts on TEST_DDS (its default would put
its nodes back on LOCALHOST, shared memory included)."""


def install_prefixes() -> list[Path]:
    """Return the install/<pkg> prefixes of the built workspace (empty when not built)."""
    if not INSTALL.is_dir():
        return []
    return sorted(p for p in INSTALL.iterdir() if (p / "share" / p.name / "package.xml").exists())


def _prepend(value: str | None, paths: list[Path]) -> str:
    old = [v for v in (value or "").split(os.pathsep) if v]
    new = [str(p) for p in paths if str(p) not in old]
    return os.pathsep.join(new + old)


def ros_env(extra: dict[str, str] | None = None) -> dict[str, str]:
    """Return os.environ plus what `source scripts/env.sh` sets, for node subprocesses."""
    prefixes = install_prefixes()
    env = dict(os.environ)
    env["PATH"] = _prepend(env.get("PATH"), [VENV / "bin"])
    env["PYTHONPATH"] = _prepend(
        env.get("PYTHONPATH"), [p / "lib" / PY_DIR / "site-packages" for p in prefixes]
    )
    env["LD_LIBRARY_PATH"] = _prepend(env.get("LD_LIBRARY_PATH"), [p / "lib" for p in prefixes])
    env["AMENT_PREFIX_PATH"] = _prepend(env.get("AMENT_PREFIX_PATH"), [*prefixes, VENV])
    env["ROS_DOMAIN_ID"] = str(DOMAIN_ID)
    env.update(TEST_DDS)
    env["PYTHONUNBUFFERED"] = "1"  # node output reaches the log files as it happens
    env["RCUTILS_COLORIZED_OUTPUT"] = "0"
    env.update(extra or {})
    return env


def _preload_libraries(prefixes: list[Path]) -> None:
    """Load the generated message libraries so their Python extensions resolve by soname.

    The dynamic loader reads LD_LIBRARY_PATH once at process start; when pytest was started
    without `source scripts/env.sh`, loading the libraries by path first is the remedy.
    """
    pending = sorted(str(lib) for p in prefixes for lib in (p / "lib").glob("lib*.so"))
    while pending:  # dependency order is unknown: retry until no progress
        failed = []
        for lib in pending:
            try:
                ctypes.CDLL(lib, mode=ctypes.RTLD_GLOBAL)
            except OSError:
                failed.append(lib)
        if len(failed) == len(pending):
            return
        pending = failed


def configure_test_process() -> None:
    """Give the pytest process the same domain and workspace as its node subprocesses."""
    os.environ["ROS_DOMAIN_ID"] = str(DOMAIN_ID)
    os.environ.update(TEST_DDS)
    prefixes = install_prefixes()
    for site in reversed([p / "lib" / PY_DIR / "site-packages" for p in prefixes]):
        if site.is_dir() and str(site) not in sys.path:
            sys.path.insert(0, str(site))
    # The graph module from the source, ahead of its installed copy: what scripts/run_graph.py reads.
    sys.path.insert(0, str(BRINGUP))
    if not prefixes:
        return
    os.environ["AMENT_PREFIX_PATH"] = _prepend(
        os.environ.get("AMENT_PREFIX_PATH"), [*prefixes, VENV]
    )
    ld_path = os.environ.get("LD_LIBRARY_PATH", "").split(os.pathsep)
    if not all(str(p / "lib") in ld_path for p in prefixes):
        _preload_libraries(prefixes)


def _ros_missing() -> str | None:
    generated = INSTALL / "salamander_msgs" / "lib" / PY_DIR / "site-packages" / "salamander_msgs"
    if not (generated / "msg" / "__init__.py").exists():
        return f"ROS 2 workspace not built ({generated} missing): run scripts/setup.sh"
    if importlib.util.find_spec("rclpy") is None:
        return "rclpy not importable: run scripts/setup.sh, then source scripts/env.sh"
    return None


_MISSING = _ros_missing()
requires_ros = pytest.mark.skipif(_MISSING is not None, reason=_MISSING or "")
"""Skip marker for tests that need the built workspace; use with `pytest.mark.ros`."""


def _param(value: object) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, list | tuple):
        return json.dumps(list(value))
    return str(value)


def ros_args(
    params_file: str | Path | None = None,
    namespace: str | None = None,
    params: dict[str, object] | None = None,
    remaps: dict[str, str] | None = None,
) -> list[str]:
    """Return `--ros-args --params-file F -r __ns:=/ns -r a:=b -p k:=v` for a node command."""
    args = ["--ros-args"]
    if params_file is not None:
        args += ["--params-file", str(params_file)]
    if namespace is not None:
        args += ["-r", f"__ns:={namespace}"]
    for src, dst in (remaps or {}).items():
        args += ["-r", f"{src}:={dst}"]
    for key, value in (params or {}).items():
        args += ["-p", f"{key}:={_param(value)}"]
    return args


class Process:
    """One started process; stdout and stderr go together into `log`."""

    def __init__(self, name: str, cmd: list[str], log: Path, env: dict[str, str]) -> None:
        self.name, self.cmd, self.log = name, cmd, log
        with open(log, "wb") as out:  # the child keeps its own descriptor
            self.popen = subprocess.Popen(
                cmd, stdout=out, stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL,
                env=env, cwd=WORKSPACE, start_new_session=True,
            )

    def output(self) -> str:
        """Return everything the process wrote so far."""
        return self.log.read_text(errors="replace")

    def wait_for(self, text: str, timeout: float = 10.0) -> bool:
        """Wait until `text` appears in the output; False on timeout or early exit."""
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            if text in self.output():
                return True
            if self.popen.poll() is not None:
                return text in self.output()
            time.sleep(0.05)
        return False

    def stop(self, timeout: float = 5.0) -> int:
        """SIGINT the process group (rclpy shuts down cleanly), SIGKILL it if that hangs."""
        for sig in (signal.SIGINT, signal.SIGKILL):
            if self.popen.poll() is not None:
                break
            try:
                os.killpg(self.popen.pid, sig)
                self.popen.wait(timeout)
            except (ProcessLookupError, subprocess.TimeoutExpired):
                pass
        return self.popen.wait()


class BackgroundNode:
    """Base of the test process's own nodes: `self.node`, spun by its own executor in a daemon
    thread from `_spin_in_background` until `close`.
    """

    node: object

    def _spin_in_background(self, context) -> None:
        from rclpy.executors import SingleThreadedExecutor

        self.executor = SingleThreadedExecutor(context=context)
        self.executor.add_node(self.node)
        self.thread = threading.Thread(target=self._spin, daemon=True)
        self.thread.start()

    def _spin(self) -> None:
        with contextlib.suppress(Exception):  # the context shuts down under the spinning executor
            self.executor.spin()

    def close(self) -> None:
        self.executor.shutdown(timeout_sec=1.0)
        self.thread.join(timeout=2.0)
        self.node.destroy_node()


class RosGraph:
    """Start node executables and helper scripts; stop them all and show their logs at exit."""

    def __init__(self, log_dir: Path, env: dict[str, str] | None = None) -> None:
        self.log_dir = Path(log_dir)
        self.log_dir.mkdir(parents=True, exist_ok=True)
        self.env = ros_env({"ROS_LOG_DIR": str(self.log_dir / "ros"), **(env or {})})
        self.processes: list[Process] = []

    def _start(self, name: str, cmd: list[str]) -> Process:
        proc = Process(name, cmd, self.log_dir / f"{name}-{len(self.processes)}.log", self.env)
        self.processes.append(proc)
        return proc

    def start(self, package: str, executable: str, prefix: Sequence[str] = (), **ros_kwargs: object) -> Process:
        """Start install/<package>/lib/<package>/<executable>, under the `prefix` command if
        given (as a launch file's `prefix`); kwargs as for `ros_args`."""
        exe = INSTALL / package / "lib" / package / executable
        if not exe.exists():
            raise FileNotFoundError(f"{exe} missing: run scripts/setup.sh")
        return self._start(executable, [*prefix, str(exe), *ros_args(**ros_kwargs)])  # type: ignore[arg-type]

    def start_python(self, name: str, code: str, *args: str) -> Process:
        """Run a Python snippet with the workspace environment (small helper nodes in tests)."""
        return self._start(name, [PYTHON, "-c", code, *args])

    def start_script(self, name: str, script: Path, *args: str) -> Process:
        """Run a Python script (scripts/run_graph.py) with the workspace environment."""
        return self._start(name, [PYTHON, str(script), *args])

    def stop(self) -> None:
        """Stop every process, newest first."""
        for proc in reversed(self.processes):
            proc.stop()

    def report(self) -> str:
        """Return every process's command, exit code and output."""
        parts = []
        for proc in self.processes:
            command = " ".join(proc.cmd)
            command = command if len(command) < 300 else command[:300] + " ..."
            parts.append(f"===== {proc.name} (rc={proc.popen.poll()}): {command}")
            parts.append(proc.output())
        return "\n".join(parts)

    def __enter__(self) -> RosGraph:
        return self

    def __exit__(self, *exc: object) -> None:
        self.stop()
        # pytest shows captured output only for failing tests, so this costs passing ones nothing.
        print(self.report())


def spin_until(node, predicate: Callable[[], bool], timeout: float = 10.0) -> bool:
    """Spin `node` until `predicate()` holds; False on timeout.

    An executor of the node's own context: the global one belongs to the default context.
    """
    from rclpy.executors import SingleThreadedExecutor

    executor = SingleThreadedExecutor(context=node.context)
    executor.add_node(node)
    try:
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            if predicate():
                return True
            executor.spin_once(timeout_sec=0.05)
        return predicate()
    finally:
        executor.remove_node(node)
        executor.shutdown()


def call_service(node, client, request, attempts: int = 3, timeout: float = 10.0):
    """`client`'s response to `request`, sent again when a response does not come.

    service_is_ready() sees the server's request reader only; a response sent before the
    server has matched this client's response reader is dropped ("failed to send response"),
    a discovery race of Fast DDS, not a fault of the node under test.
    """
    for _ in range(attempts):
        future = client.call_async(request)
        if spin_until(node, future.done, timeout):
            return future.result()
        client.remove_pending_request(future)
    raise AssertionError(f"{client.service_name}: no response in {attempts} x {timeout} s")


@pytest.fixture
def graph(tmp_path: Path) -> Iterator[RosGraph]:
    """Node processes for one test, stopped at teardown (logs shown if the test failed)."""
    with RosGraph(tmp_path / "ros_logs") as g:
        yield g


@pytest.fixture
def ros_context() -> Iterator[object]:
    """An initialised rclpy Context of its own for in-process nodes, shut down afterwards."""
    import rclpy
    from rclpy.context import Context

    context = Context()
    rclpy.init(context=context)
    try:
        yield context
    finally:
        rclpy.try_shutdown(context=context)
