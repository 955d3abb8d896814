"""MuJoCo simulation node: consumes joint_targets, publishes joint_states and girdle positions."""
