"""Motion-capture node: publishes body_pose from the simulator or a Qualisys system."""
