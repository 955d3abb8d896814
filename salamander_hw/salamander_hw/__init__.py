"""Dynamixel servo node: consumes joint_targets, publishes joint_states."""
