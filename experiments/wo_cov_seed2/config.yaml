preset: cpu
train:
  env:
    num_envs: 64
    threads: 1
    episode_steps: 300
    action_space: phase
    coverage_reward: false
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
    distribution: beta
    init_std: 1.0
    std_max: null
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
    schedule: fixed
    desired_kl: 0.01
  runner:
    num_steps_per_env: 50
    max_iterations: 2301
    save_interval: 50
  augmentation: true
  notes:
    batch: '64 envs x 50 steps = 3,200 transitions per update instead of 42,000: an
      update of 42,000 transitions with 20 epochs takes minutes on 2 cores, and many
      small updates learn faster per wall-clock second'
    network: '[256, 128, 64] instead of [1024, 512, 256]: about 1/10 of the update
      cost'
    epochs: 5 epochs instead of 20, matching the 13x smaller batch (rsl-rl's default)
    iterations: '2,301 updates (7.4 M control steps) instead of 100,000 episodes (30
      M steps): what two CPU cores give in about 1.5 h'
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
seed: 2
device: cpu
