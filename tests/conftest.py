"""Session-wide test set-up: an own DDS domain on localhost, the colcon workspace importable.

Runs before any test module is imported, so `import rclpy` and `from salamander_msgs.msg import
...` work in-process once scripts/setup.sh has built the workspace.
"""

import ros_graph
from ros_graph import graph, ros_context  # noqa: F401  (fixtures for all tests)

ros_graph.configure_test_process()
