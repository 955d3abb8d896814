# Attempt, measured, NOT a working preset: cpu_segmented.yaml's curriculum compressed to fit
# 2 h on 2 cores (w_4 and w_2 stages merged, every stage earlier, 2,801 updates at 64 envs).
# `python -m salamander_train train --preset docs/attempts/cpu_2h.yaml --seed 0 --run-dir runs/cpu_2h`
# ran uninterrupted on idle cores (solver tolerance 1e-10 then): 1 h 49 min 37 s wall-clock,
# 8,963,200 control steps, 1,364 steps/s, 471 MB max RSS. Full default-seed eval of checkpoints
# 2600-2800: each fails gaits 11-14 and 19-22 (deviation 13-28 deg): they walk 12-20 deg off psi*
# in their body frame (body_direction_error_deg), and 250 updates of w_2 = 2.0 do not lower that.
# Deviations from the paper and their reasons: the notes of cpu_segmented.yaml.
env:
  num_envs: 64
  threads: 2
  episode_steps: 300
  action_space: phase
  coverage_reward: true
network:
  hidden_dims: [256, 128, 64]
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
  learning_rate: 1.0e-3
  max_grad_norm: 1.0
  schedule: adaptive
  desired_kl: 0.01
runner:
  num_steps_per_env: 50
  max_iterations: 2801
  save_interval: 50
augmentation: true
stages:
  - from_iteration: 1500
    weights: [0.1, 0.3, 0.1, 1.0, 0.1, 0.01]
    reason: "w_4 x10, w_2 x3 once the repertoire is learned"
  - from_iteration: 1750
    action_std_max: 0.5
    reason: "cap the action std"
  - from_iteration: 1950
    action_std_max: 0.25
    mirror_loss_coeff: 1.0
    reason: "std cap 0.25, mirror loss instead of augmentation"
  - from_iteration: 2550
    weights: [0.1, 2.0, 0.1, 1.0, 0.1, 0.01]
    reason: "w_2 x20 against the diagonals' body-frame lean"
