"""QoS of the graph's topics; publisher and subscriber of each topic use the same profile.

Streams keep only the newest sample (KEEP_LAST 1): a late phase velocity or pose is worth
nothing once a newer one exists. They stay RELIABLE so that any subscriber can match (a
best-effort publisher cannot serve a reliable subscriber such as `ros2 topic echo`), and
mocap_node publishes body_pose the same way. gait_command is RELIABLE / VOLATILE with a depth
of 10, which is what `ros2 topic pub` offers by default, so a command typed by hand arrives.
"""

from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy

STREAM = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=1, reliability=ReliabilityPolicy.RELIABLE,
                    durability=DurabilityPolicy.VOLATILE)
COMMAND = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=10, reliability=ReliabilityPolicy.RELIABLE,
                     durability=DurabilityPolicy.VOLATILE)
