# The paper's Table "Hyperparameter settings", exactly. Meant for a GPU learner (--device cuda);
# on 2 CPU cores one update takes minutes (docs/TRAINING.md).
notes:
  batch: "140 envs x 300 steps = 42,000 transitions per update (the paper's batch size)"
  iterations: "100,000 training episodes / 140 envs, rounded up: 715 updates"
  distribution: "a Beta on [-1, 1] read from its mode and a floored concentration (mode_beta, a subclass of rsl-rl-lib's BetaDistribution): the paper bounds omega to [-pi/2, pi/2] and keeps the entropy bonus 0.01; a Gaussian clipped at the bound lets that bonus grow the std without limit, and rsl-rl's own Beta lets it reach the uniform, whose mean action is 0 (docs/TRAINING.md)"
  value_network: "shared: the critic is the actor's hidden layers with its own one-unit output layer, as the paper's Implementation Details say (salamander_train/shared_backbone.py)"
env:
  num_envs: 140
  threads: 2
  episode_steps: 300
  action_space: phase
  coverage_reward: true
network:
  hidden_dims: [1024, 512, 256]
  activation: elu
  distribution: mode_beta
  value_network: shared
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
  schedule: fixed
  desired_kl: 0.01
runner:
  num_steps_per_env: 300
  max_iterations: 715
  save_interval: 20
augmentation: true
