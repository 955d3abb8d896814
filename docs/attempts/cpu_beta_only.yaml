# Attempt (session 8): cpu_segmented.yaml with the lateral boost beta 1.5 -> 3.5 from update
# 1800 on, epsilon kept at 2.2. cpu_beta.yaml (beta 3.5 and epsilon 4.2) passed every lateral,
# diagonal, rotational and curved gait but gait 1 wandered in yaw (11-12 deg): epsilon also lifts
# the forward gaits' perpendicular penalty (zeta + epsilon |v*_x|: 2.7 -> 4.7), and cpu_w1x2.yaml
# showed the same wander when forward's progress-to-perpendicular balance moved the other way.
# beta alone changes only commands with v*_y (lateral x1.8, diagonal x1.68); forward and backward
# see the paper's reward, as in the session-6 run whose gaits 1-2 passed (5.0 / 3.4 deg).
# Measured: one run from update 0 (seed 0), 3,251 updates in 2 h 23 min on a machine ~25 % slower
# than session 6's (1,100-1,450 steps/s; cores shared with tests for ~15 min). Full evals, default
# seed: model_3150 and model_3250 pass 18 of 22 gaits; forward and backward pass again (3250: 6.3 /
# 5.8 deg), lateral 0.0246 m/s, all obliques within 5.3 deg, rotational and curved pass; the four
# diagonals 11-14 fail, 10.8-14.4 deg, each turning at 0.0034-0.0044 rad/s with the mirror signs.
# epsilon 4.2 held the diagonals (2.1-3.6 deg) and cost gait 1: one factor, two gait families.
# model_3250: docs/attempts/cpu_beta_only_model_3250_eval.json.
notes:
  batch: "64 envs x 50 steps = 3,200 transitions per update instead of 42,000: a 42,000 update with 20 epochs takes minutes on 2 cores; many small updates learn faster per wall-clock second"
  network: "[256, 128, 64] instead of [1024, 512, 256]: about 1/10 of the update cost (shared/notes/rsl-rl.md)"
  epochs: "5 epochs instead of 20, matching the smaller batch (rsl-rl's default)"
  learning_rate: "adaptive (KL-targeted, desired_kl 0.01) from 1e-3 instead of fixed 1e-3: a fixed 1e-3 on 16x smaller batches is unstable"
  iterations: "3,251 updates (11.4 M control steps, the last 300 with 128 envs) instead of 100,000 episodes (30 M steps): what 2 CPU cores gave in about 3 h"
  stages: "the paper's weights for 1,500 updates, then a heavier yaw penalty (w_4) and, from 1,800, a heavier perpendicular penalty (w_2), then a capped action std with the mirror loss: at 1/6 of the paper's samples the policy walks every gait but keeps a slow yaw drift (up to 0.02 rad/s on diagonals) that the 100 s deviation angle integrates; 5 s pose stacks make that drift cost little with the paper's weights"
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
  max_iterations: 3251
  save_interval: 50
augmentation: true
stages:
  - from_iteration: 1501
    weights: [0.1, 0.1, 0.1, 0.5, 0.1, 0.01]
    reason: "yaw penalty w_4 x5 once the repertoire is learned"
  - from_iteration: 1800
    weights: [0.1, 0.3, 0.1, 1.0, 0.1, 0.01]
    reward_shape: {beta: 3.5}
    reason: "w_4 x10, perpendicular penalty w_2 x3: diagonals still drifted and walked off their heading"
  - from_iteration: 2100
    action_std_max: 0.5
    reason: "the entropy bonus had grown the action std to 2.6 (actions clip at 1), so training rollouts were bang-bang noise unlike the deterministic policy"
  - from_iteration: 2400
    action_std_max: 0.25
    mirror_loss_coeff: 1.0
    reason: "with the std capped, mirrored samples are off-policy (PPO surrogate loss 0.01 -> 0.14, measured): keep symmetry as rsl-rl's mirror loss and learn on-policy samples only"
  - from_iteration: 3159
    weights: [0.1, 2.0, 0.1, 1.0, 0.1, 0.01]
    reason: "perpendicular penalty w_2 x20: the diagonal gaits walked 8 deg off psi* in their body frame (body_direction_error_deg, +-0.6 deg over rollouts), towards the faster forward/backward direction"
