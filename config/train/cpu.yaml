# The paper's method (config/train/paper.yaml) scaled to a machine with two CPU cores: the same
# observation, actions, action distribution, reward (alpha..delta and w_1..w_6 of the paper's
# table for the whole run) and symmetry augmentation; a smaller batch, network and epoch count
# so that one run fits in 3-4 h on two cores. docs/TRAINING.md explains each choice and what it costs.
notes:
  batch: "64 envs x 50 steps = 3,200 transitions per update instead of 42,000: an update of 42,000 transitions with 20 epochs takes minutes on 2 cores, and many small updates learn faster per wall-clock second"
  network: "[256, 128, 64] instead of [1024, 512, 256]: about 1/10 of the update cost"
  epochs: "5 epochs instead of 20, matching the 13x smaller batch (rsl-rl's default)"
  value_network: "separate actor and critic MLPs (rsl-rl's default) instead of the paper's shared backbone: with a shared backbone none of seeds 0-3 swept every leg in 250 updates, with separate networks two did (docs/TRAINING.md)"
  learning_rate: "5e-4 instead of 1e-3: the paper's rate goes with batches 13 times larger (scaled by the square root of the batch it is 2.8e-4); with rsl-rl's Beta, 3e-4 swept every leg on forward in five of six seeds against two with 1e-3 but moved the lateral gaits about a thousand updates later; 5e-4 with mode_beta sweeps every leg from update 250 (seed 0)"
  iterations: "4,001 updates (12.8 M control steps) instead of 100,000 episodes (30 M steps): the sideways gaits are the last to reach their headings"
  distribution: "mode_beta instead of rsl-rl's Beta: rsl-rl's Beta collapses to the uniform (mean action 0, no gradient) late in runs with 5e-4 or 1e-3; mode_beta keeps the widest Beta at Beta(2, 2) (docs/TRAINING.md)"
  threads: "1 torch thread: a run repeats bit for bit only at a fixed torch thread count, and one thread is the count the preset's seed-0 run was measured with"
  physics_threads: "2: the physics gives the same numbers on any thread count, and two threads take the collection of an update from 1.77 s to 1.04 s on two cores (scripts/bench_data_parallel.py)"
env:
  num_envs: 64
  threads: 1
  physics_threads: 2
  episode_steps: 300
  action_space: phase
  coverage_reward: true
network:
  hidden_dims: [256, 128, 64]
  activation: elu
  distribution: mode_beta
  value_network: separate
ppo:
  num_learning_epochs: 5
  num_mini_batches: 4
  clip_param: 0.2
  gamma: 0.99
  lam: 0.95
  value_loss_coef: 1.0
  entropy_coef: 0.01
  learning_rate: 5.0e-4
  max_grad_norm: 1.0
  schedule: fixed
  desired_kl: 0.01
runner:
  num_steps_per_env: 50
  max_iterations: 4001
  save_interval: 50
augmentation: true
