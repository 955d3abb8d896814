# The paper's Table "Hyperparameter settings", exactly; meant for a GPU learner (--device cuda).
env:
  num_envs: 140  # x 300 steps = 42,000 transitions per update (the paper's batch)
  threads: 2
  episode_steps: 300
  action_space: phase
  coverage_reward: true
  commands: paper  # the paper's 22 commands (robust.yaml: any heading)
  randomization: null  # the paper's method: config/robot.yaml's physics (robust.yaml: ranges)
network:
  hidden_dims: [1024, 512, 256]
  activation: elu
  value_network: shared  # the critic is the actor's hidden layers with its own output layer
ppo:
  num_learning_epochs: 20
  num_mini_batches: 4
  clip_param: 0.2
  gamma: 0.99
  lam: 0.95
  value_loss_coef: 1.0
  entropy_coef: 0.01
  learning_rate: 1.0e-3
  max_grad_norm: 1.0
runner:
  num_steps_per_env: 300
  max_iterations: 715  # 100,000 training episodes / 140 envs, rounded up
  save_interval: 20
augmentation: true
population:  # `python -m salamander_train population --preset paper` (docs/POPULATION.md)
  members: 4
  interval: 20  # updates between exploit and explore (an update is 13x the cpu preset's batch)
  quantile: 0.25
  resample_probability: 0.25
  max_failures: 2
  keep_best: 3
  mutations:
    learning_rate: {low: 2.0e-4, high: 4.0e-3, log: true}
    entropy_coef: {low: 1.0e-3, high: 3.0e-2, log: true}
    lam: {low: 0.9, high: 0.99}
  screen:
    episodes: 2
    duration_s: 60.0
    seeds: 1
