preset: cpu
train:
  env:
    num_envs: 64
    threads: 1
    episode_steps: 300
    action_space: phase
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
    distribution: beta
    init_std: 1.0
    std_max: null
    value_network: separate
  ppo:
    num_learning_epochs: 5
    num_mini_batches: 4
    clip_param: 0.2
    gamma: 0.99
    lam: 0.95
    value_loss_coef: 1.0
    entropy_coef: 0.01
    learning_rate: 0.0003
    max_grad_norm: 1.0
    schedule: fixed
    desired_kl: 0.01
  runner:
    num_steps_per_env: 50
    max_iterations: 4001
    save_interval: 50
  augmentation: false
  notes:
    batch: '64 envs x 50 steps = 3,200 transitions per update instead of 42,000: an
      update of 42,000 transitions with 20 epochs takes minutes on 2 cores, and many
      small updates learn faster per wall-clock second'
    network: '[256, 128, 64] instead of [1024, 512, 256]: about 1/10 of the update
      cost'
    epochs: 5 epochs instead of 20, matching the 13x smaller batch (rsl-rl's default)
    value_network: 'separate actor and critic MLPs (rsl-rl''s default) instead of
      the paper''s shared backbone: with a shared backbone none of seeds 0-3 swept
      every leg in 250 updates, with separate networks two did (docs/TRAINING.md)'
    learning_rate: '3e-4 instead of 1e-3: the paper''s rate goes with batches 13 times
      larger; scaled by the square root of the batch it is 2.8e-4, and with it five
      of six seeds sweep every leg on forward against two with 1e-3'
    iterations: '4,001 updates (12.8 M control steps) instead of 100,000 episodes
      (30 M steps): with 3e-4 the lateral, diagonal and oblique gaits reach their
      headings after about 3,000 updates'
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
seed: 1
device: cpu
