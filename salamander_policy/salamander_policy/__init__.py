"""Policy and trajectory-generator nodes: gait command to phase velocities to joint targets."""
