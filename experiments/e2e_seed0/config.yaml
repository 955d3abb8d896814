train:
  env:
    num_envs: 64
    threads: 1
    episode_steps: 300
    action_space: joint
    coverage_reward: true
    smoothness_weight: 0.05
    reset_height: 0.11
    settle_time: 0.3
    reward:
      alpha: 1.0
      beta: 1.5
      zeta: 0.5
      epsilon: 2.2
      delta: 0.75
      weights:
      - 0.1
      - 0.1
      - 0.1
      - 0.1
      - 0.1
      - 0.01
  network:
    hidden_dims:
    - 256
    - 128
    - 64
    activation: elu
    init_std: 1.0
  ppo:
    num_learning_epochs: 5
    num_mini_batches: 4
    clip_param: 0.2
    gamma: 0.99
    lam: 0.95
    value_loss_coef: 1.0
    entropy_coef: 0.01
    learning_rate: 0.001
    max_grad_norm: 1.0
    schedule: adaptive
    desired_kl: 0.01
  runner:
    num_steps_per_env: 50
    max_iterations: 3000
    save_interval: 50
  augmentation: true
  stages:
  - from_iteration: 1501
    weights:
    - 0.1
    - 0.1
    - 0.1
    - 0.5
    - 0.1
    - 0.01
    action_std_max: null
    mirror_loss_coeff: null
    reason: yaw penalty w_4 x5 once the repertoire is learned
  - from_iteration: 1800
    weights:
    - 0.1
    - 0.3
    - 0.1
    - 1.0
    - 0.1
    - 0.01
    action_std_max: null
    mirror_loss_coeff: null
    reason: 'w_4 x10, perpendicular penalty w_2 x3: diagonals still drifted and walked
      off their heading'
  - from_iteration: 2100
    weights: null
    action_std_max: 0.5
    mirror_loss_coeff: null
    reason: the entropy bonus had grown the action std to 2.6 (actions clip at 1),
      so training rollouts were bang-bang noise unlike the deterministic policy
  - from_iteration: 2400
    weights: null
    action_std_max: 0.25
    mirror_loss_coeff: 1.0
    reason: 'with the std capped, mirrored samples are off-policy (PPO surrogate loss
      0.01 -> 0.14, measured): keep symmetry as rsl-rl''s mirror loss and learn on-policy
      samples only'
  notes:
    batch: '64 envs x 50 steps = 3,200 transitions per update instead of 42,000: a
      42,000 update with 20 epochs takes minutes on 2 cores; many small updates learn
      faster per wall-clock second'
    network: '[256, 128, 64] instead of [1024, 512, 256]: about 1/10 of the update
      cost'
    epochs: 5 epochs instead of 20, matching the smaller batch (rsl-rl's default)
    learning_rate: 'adaptive (KL-targeted, desired_kl 0.01) from 1e-3 instead of fixed
      1e-3: a fixed 1e-3 on 16x smaller batches is unstable'
    iterations: '3,000 updates (9.6 M control steps; the shipped checkpoint 2,951
      updates, 9.4 M) instead of 100,000 episodes (30 M steps): what 2 CPU cores give
      in about 3 h'
    stages: 'the paper''s weights for 1,500 updates, then a heavier yaw penalty (w_4)
      and, from 1,800, a heavier perpendicular penalty (w_2), then a capped action
      std with the mirror loss: at 1/6 of the paper''s samples the policy walks every
      gait but keeps a slow yaw drift (up to 0.02 rad/s on diagonals) that the 100
      s deviation angle integrates; 5 s pose stacks make that drift cost little with
      the paper''s weights'
robot:
  scene: scene.xml
  timestep: 0.005
  ground_friction: 1.0
  mass_scale: 1.0
  servo:
    kp: 40.0
    kv: 0.0
    damping: 1.5
    armature: 0.08
    frictionloss: 0.05
    force_limit: 9.5
  targets:
    margin: 0.05
    max_rate: 1.5
seed: 0
device: cpu
