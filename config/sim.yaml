# ROS 2 parameters of the simulated graph: sim_node + mocap_node (source sim) + policy_node +
# tg_node. `/**/name` matches the node in any namespace, so `-r __ns:=/salamander` (or another)
# needs no edit here. Used by scripts/run_graph.py --setup sim and salamander_bringup's
# sim.launch.py alike.
/**/sim_node:
  ros__parameters:
    # sim_node is the clock (/clock, remapped to <namespace>/clock): its timer runs on the steady clock.
    robot_config: ""          # "" = the repository's config/robot.yaml (training physics)
    real_time_factor: 1.0     # sim seconds per wall second; run_graph.py --real-time-factor
    sim_slice: 0.01           # [s] sim time per step (2 physics steps of 0.005 s)
    state_rate: 100.0         # [Hz, sim time] joint_states and sim/girdle_positions
    viewer: false             # true: MuJoCo's passive viewer where a display exists
/**/mocap_node:
  ros__parameters:
    use_sim_time: true
    source: sim               # body_pose from sim/girdle_positions
    frame_id: world
/**/policy_node:
  ros__parameters:
    use_sim_time: true
    policy: ""                # "" = the repository's policies/default
    backend: torch            # torch (policy.pt) or onnx (policy.onnx, ONNX Runtime)
    pose_timeout: 0.5         # [s] no body_pose / phase_state for this long -> zero velocities
    period_tolerance: 0.01    # [s] warn when the mean control period drifts from 0.1 s by more
    reset_stacks_on_command: true
    # The low-latency chain (pose to joint targets in ~3 ms); run_graph.py --chain timers (or
    # chain:=timers) runs it on its timers instead (salamander_bringup.graph.CHAINS says when).
    trigger: pose             # pose: first body_pose past the period boundary; timer: 0.1 s timer
    executor: events          # rclpy's EventsExecutor; single_threaded: its SingleThreadedExecutor
/**/tg_node:
  ros__parameters:
    use_sim_time: true
    period: 0.02              # [s] TG integration step (5 per 0.1 s control period)
    velocity_timeout: 0.3     # [s] no phase_velocity for this long -> ramp to zero (HOLD)
    ramp_time: 0.5            # [s] from the largest phase velocity to zero
    initial_phase: [0.0, 0.0, 0.0, 0.0, 0.0]   # LF, LH, RF, RH, S [rad]
    period_tolerance: 0.004   # [s]
    apply_on_arrival: true    # a new phase_velocity leaves as targets on arrival; false: at the next tick
    executor: events
    robot_config: ""          # target margin and max_rate from config/robot.yaml
