# The cpu preset (cpu.yaml) for a policy meant beyond the paper: any heading and randomised
# physics. Commands between the 22 and physics that differ from config/robot.yaml's guesses are
# what a real floor asks of the policy; everything else is cpu.yaml's, so runs compare.
env:
  num_envs: 64  # x 50 steps = 3,200 transitions per update (paper: 42,000)
  threads: 1  # torch's threads: a seed's run repeats bit for bit at a fixed count
  physics_threads: 2  # the physics gives the same numbers on any count; two collect faster
  episode_steps: 300
  action_space: phase
  coverage_reward: true
  commands: continuous  # translational episodes walk any heading, not only 16; eval stays on the 22
  randomization:  # drawn per robot at every reset, around config/robot.yaml (whose values are guesses)
    friction_scale: [0.6, 1.4]  # floor materials: dry tile, wood, concrete and rubber mats under printed feet
    mass_scale: [0.9, 1.1]  # 3D-printed parts: infill, walls and filament move a part's mass by about 10 %
    kp_scale: [0.8, 1.2]  # XW540-T260 datasheet: torque is rated at one voltage; it varies with it and heat
    damping_scale: [0.7, 1.3]  # the datasheet gives no damping: back-EMF and gear losses are estimates
    latency_steps: [0, 4]  # physics steps of 5 ms: up to one TG tick (0.02 s) before a new target acts
    pose_noise_m: [0.0001, 0.001]  # Qualisys motion capture: about 0.1-1 mm per girdle coordinate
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
