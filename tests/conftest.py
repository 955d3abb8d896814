"""Session-wide test set-up: an own DDS domain on localhost, the colcon workspace importable.

Runs before any test module is imported, so `import rclpy` and `from salamander_msgs.msg import
...` work in-process once scripts/setup.sh has built the workspace.
"""

import importlib
import sys
from pathlib import Path

import pytest
import ros_graph
from ros_graph import graph, ros_context  # noqa: F401  (fixtures for all tests)

ros_graph.configure_test_process()

SCRIPTS = Path(__file__).resolve().parents[1] / "scripts"


@pytest.fixture(scope="session")
def import_script():
    """Import a module of scripts/ by name: the benchmarks and tools there are scripts, not a
    package, and their pure functions are tested in-process."""
    sys.path.insert(0, str(SCRIPTS))
    try:
        yield importlib.import_module
    finally:
        sys.path.remove(str(SCRIPTS))
