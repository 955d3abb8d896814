# Attempt (session 7): cpu_segmented.yaml with the progress reward w_1 doubled from update
# 1800 on, to hold the lateral gaits' speed that the heavier w_4 / w_2 stages cost in the
# session-6 one-run measurement (0.026 m/s at 1500 -> 0.0186 at 3250, bar 0.02). Rotational
# gaits see the same reward as before (r_toward is 0 when the command has no translation).
# Measured: resumed from model_1750.pt of that run (bit-identical up to there with any run of
# this file and seed 0), updates 1751-3250 in 61 min. Lateral gaits held: 0.0247 m/s at 2000,
# 0.0227 at 2400, 0.0222-0.0227 at 3200. But gaits 1-2 wandered in yaw from update 2000 on (per-
# episode yaw rate +-0.006 rad/s; deviation 12-16 deg at 3150-3250, bar 10) and the diagonals
# 19-22 leaned 10-12 deg in their body frame: w_1 : w_4 is one ratio for every gait, so halving
# the yaw penalty's relative weight for the lateral gaits halves it for forward/backward too.
# Full evals, default seed: 3100 fails 1, 2, 20; 3150 fails 1, 2, 20, 22; 3200 and 3250 fail 1, 2
# (model_3200: docs/attempts/cpu_w1x2_resumed_model_3200_eval.json).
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
    weights: [0.2, 0.3, 0.1, 1.0, 0.1, 0.01]
    reason: "w_4 x10, perpendicular penalty w_2 x3: diagonals still drifted and walked off their heading"
  - from_iteration: 2100
    action_std_max: 0.5
    reason: "the entropy bonus had grown the action std to 2.6 (actions clip at 1), so training rollouts were bang-bang noise unlike the deterministic policy"
  - from_iteration: 2400
    action_std_max: 0.25
    mirror_loss_coeff: 1.0
    reason: "with the std capped, mirrored samples are off-policy (PPO surrogate loss 0.01 -> 0.14, measured): keep symmetry as rsl-rl's mirror loss and learn on-policy samples only"
  - from_iteration: 3159
    weights: [0.2, 2.0, 0.1, 1.0, 0.1, 0.01]
    reason: "perpendicular penalty w_2 x20: the diagonal gaits walked 8 deg off psi* in their body frame (body_direction_error_deg, +-0.6 deg over rollouts), towards the faster forward/backward direction"
