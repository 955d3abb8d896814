# ROS 2 parameters of the hardware graph: dynamixel_node + mocap_node (source qualisys) +
# policy_node + tg_node, all on the wall clock (no simulator, so no /clock: use_sim_time false).
# `/**/name` matches the node in any namespace. Used by scripts/run_graph.py --setup hardware
# and salamander_bringup's hardware.launch.py. Values marked CALIBRATE belong to one robot and
# one lab: set them before the first run (names: salamander_hw/hw_params.py, mocap_node.py).
/**/dynamixel_node:
  ros__parameters:
    port: /dev/ttyUSB0
    baud_rate: 1000000              # servos must be set to the same rate (factory: 57600)
    # JOINT_NAMES order: lf_1 lf_2 lf_3 lh_1 lh_2 lh_3 rf_1 rf_2 rf_3 rh_1 rh_2 rh_3 s_1 s_2 s_3
    servo_ids: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15]            # CALIBRATE
    direction: [1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1]                  # CALIBRATE (+1/-1)
    zero_offset_ticks: [0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0]          # CALIBRATE
    # [rad] goals are clamped to these; within the model's joint range (robot.xml: -1.2..1.2)
    # and around the rest posture, and mapped by direction and zero offset inside the servo's
    # 0..4095 ticks (and its Min/Max Position Limit registers), or the node refuses to start
    position_min: [-1.2, -1.2, -1.2, -1.2, -1.2, -1.2, -1.2, -1.2, -1.2, -1.2, -1.2, -1.2, -1.2, -1.2, -1.2]
    position_max: [1.2, 1.2, 1.2, 1.2, 1.2, 1.2, 1.2, 1.2, 1.2, 1.2, 1.2, 1.2, 1.2, 1.2, 1.2]
    position_p_gain: 800
    position_i_gain: 0
    position_d_gain: 0
    profile_velocity: 0
    profile_acceleration: 0
    control_rate_hz: 50.0           # one servo write per tg_node step (period 0.02 s)
    watchdog_timeout_s: 0.5         # stale joint_targets -> fault_behaviour
    fault_behaviour: hold           # hold | limp
    bus_watchdog_20ms: 25           # servo-side watchdog (x 20 ms) if the computer dies
    max_comm_retries: 2
    max_comm_failures: 3
    homing_speed: 0.2               # [rad/s] slow move to the rest posture on activate
    max_homing_distance: 1.5707963  # [rad] a joint farther from rest refuses the homing (max: a quarter turn)
    max_joint_speed: 2.0            # [rad/s] rate limit of followed targets
    fast_sync_read: false
    # Lifecycle: false = wait for `ros2 lifecycle set <ns>/dynamixel_node configure` / `activate`
    # (apt route). The pip route has no lifecycle CLI: set true to configure and activate at
    # start (torque on, slow homing to the rest posture, then follow tg_node, which stands).
    # Either way, ~/emergency_stop latches torque off; ~/reset (std_srvs/Trigger) homes again
    # from the present positions and resumes, also after LIMP or FAULT, without a restart.
    autostart: false
/**/mocap_node:
  ros__parameters:
    use_sim_time: false
    source: qualisys
    frame_id: world
    qualisys_host: 127.0.0.1        # CALIBRATE: the QTM computer
    qualisys_port: 22223
    front_name: front_girdle        # CALIBRATE: QTM label (3D marker or 6DOF body)
    hind_name: hind_girdle          # CALIBRATE
    use_6d: false
    stream_rate_hz: 0.0             # 0 = every camera frame
/**/policy_node:
  ros__parameters:
    use_sim_time: false
    policy: ""                      # "" = the repository's policies/default
    backend: torch                  # torch (policy.pt) or onnx (policy.onnx, ONNX Runtime)
    pose_timeout: 0.5
    period_tolerance: 0.01
    reset_stacks_on_command: true
    # The low-latency chain (pose to joint targets in ~3 ms); run_graph.py --chain timers (or
    # chain:=timers) runs it on its timers instead (salamander_bringup.graph.CHAINS says when).
    trigger: pose             # pose: first body_pose past the period boundary; timer: 0.1 s timer
    executor: events          # rclpy's EventsExecutor; single_threaded: its SingleThreadedExecutor
/**/tg_node:
  ros__parameters:
    use_sim_time: false
    period: 0.02
    velocity_timeout: 0.3
    ramp_time: 0.5
    initial_phase: [0.0, 0.0, 0.0, 0.0, 0.0]
    period_tolerance: 0.004
    apply_on_arrival: true    # a new phase_velocity leaves as targets on arrival; false: at the next tick
    executor: events
    robot_config: ""
