# The paper's method (paper.yaml) scaled to two CPU cores: the same observation, actions, reward,
# action distribution and symmetry augmentation; a smaller batch, network and epoch count.
env:
  num_envs: 64  # x 50 steps = 3,200 transitions per update (paper: 42,000)
  threads: 1  # torch's threads: a seed's run repeats bit for bit at a fixed count
  physics_threads: 2  # the physics gives the same numbers on any count; two collect faster
  episode_steps: 300
  action_space: phase
  coverage_reward: true
  commands: paper  # the paper's 22 commands (robust.yaml: any heading)
  randomization: null  # the paper's method: config/robot.yaml's physics (robust.yaml: ranges)
network:
  hidden_dims: [256, 128, 64]  # paper: [1024, 512, 256]; about 1/10 of the update cost
  activation: elu
  value_network: separate  # paper: shared; separate networks swept every leg in more seeds
ppo:
  num_learning_epochs: 5  # paper: 20, for a 13x smaller batch (rsl-rl's default)
  num_mini_batches: 4
  clip_param: 0.2
  gamma: 0.99
  lam: 0.95
  value_loss_coef: 1.0
  entropy_coef: 0.01
  learning_rate: 5.0e-4  # paper: 1e-3, which goes with its 13x larger batches
  max_grad_norm: 1.0
runner:
  num_steps_per_env: 50  # paper: 300
  max_iterations: 4001  # 12.8 M control steps (paper: 100,000 episodes, 30 M)
  save_interval: 50
augmentation: true
population:  # `python -m salamander_train population --preset cpu` (docs/POPULATION.md)
  members: 4  # two run at a time on two cores (--concurrent), one CPU each
  interval: 50  # updates between exploit and explore; about 3 min of a member's training
  quantile: 0.25  # the bottom quarter copies a member of the top quarter
  resample_probability: 0.25
  max_failures: 2  # restarts of a member that raises, from its last checkpoint
  keep_best: 3  # checkpoints with the best screen scores, kept in best/
  mutations:  # every member starts at the ppo values above; each bound must contain them
    learning_rate: {low: 1.0e-4, high: 2.0e-3, log: true}
    entropy_coef: {low: 1.0e-3, high: 3.0e-2, log: true}
    lam: {low: 0.9, high: 0.99}
  screen:  # the objective, after every interval: 22 gaits x 2 rollouts x 60 s on eval seed 1000
    episodes: 2
    duration_s: 60.0
    seeds: 1
