"""Planar yaw to and from a unit quaternion (x, y, z, w), the orientation of ROS poses."""

import math


def yaw_from_quaternion(x: float, y: float, z: float, w: float) -> float:
    """Yaw (rotation about z) of a quaternion; exact for planar ones, the z-y-x yaw otherwise."""
    return math.atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z))


def quaternion_from_yaw(yaw: float) -> tuple[float, float, float, float]:
    """The planar quaternion (x, y, z, w) of a rotation by `yaw` about z."""
    return 0.0, 0.0, math.sin(0.5 * yaw), math.cos(0.5 * yaw)
