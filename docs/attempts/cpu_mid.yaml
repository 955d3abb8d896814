# Attempt (session 9): the reward-shape factors between the two measured points, and a run that
# ends under 2 h on a slow day. beta 3.5 / epsilon 4.2 (cpu_beta.yaml) held the diagonals (their
# progress gain 1 + 0.707 beta equals their perpendicular factor zeta + 0.707 epsilon, 3.47, as
# the paper's 2.06 = 2.06) and cost gait 1 (forward's perpendicular factor 2.7 -> 4.7); beta 3.5
# alone (cpu_beta_only.yaml) kept gait 1 and turned the diagonals (gain 3.47 vs factor 2.06).
# Here beta 2.5 / epsilon 3.2 from update 1800: diagonals 2.77 vs 2.76 (the paper's ratio),
# lateral gain x1.4 (x1.8 gave 0.0246 m/s, x1.0 0.0186), forward's factor 3.7. The std-capped
# stages start at 2,000 and 2,200 (2,100 / 2,400 before), the w_2 x20 stage is dropped.
# Measured: updates 0-2700 in one uninterrupted run (seed 0, idle cores), 1 h 48 min 9 s
# (6,489 s, 8.64 M control steps, 1,333 steps/s, 534 MB max RSS). model_2700, full eval with the
# default seed (docs/attempts/cpu_mid_model_2700_eval.json): 20 of 22. Every translational gait
# passes, the first one-run checkpoint to do so: deviation 3.4-7.9 deg, lateral 0.0220-0.0222
# m/s, diagonals 5.8-7.8 deg; curved 7-10 pass; the rotational gaits 5-6 turn at 0.16 rad/s but
# drift 0.300 / 0.291 m in 100 s (bar 0.25), 0.33-0.36 m at 2,450-2,500 and 0.28-0.31 m at
# 2,600-2,700. r_toward and r_perp are 0 under a rotational command, so the w_2 stage dropped
# here is not what held them in the longer runs (0.13-0.18 m at 3,200-3,250); the 500 std-capped
# updates against 850 may be.
# Tail (the 2701 stage below, --resume from model_2700, 150 updates in 381 s, 1 h 54 min 30 s in
# all): w_5 x10 does not lower the drift: 2750 0.31 / 0.32 m, 2800 0.29 / 0.32, 2850 0.31 / 0.24.
# Branch points for tails (a run from 0 of this file is deterministic to there):
# docs/attempts/checkpoints/cpu_seed0_model_1750.pt (every attempt here shares updates 0-1799) and
# cpu_mid_seed0_model_2700.pt; copy one into a new run directory and `train --resume`.
notes:
  batch: "64 envs x 50 steps = 3,200 transitions per update instead of 42,000: a 42,000 update with 20 epochs takes minutes on 2 cores; many small updates learn faster per wall-clock second"
  network: "[256, 128, 64] instead of [1024, 512, 256]: about 1/10 of the update cost (shared/notes/rsl-rl.md)"
  epochs: "5 epochs instead of 20, matching the smaller batch (rsl-rl's default)"
  learning_rate: "adaptive (KL-targeted, desired_kl 0.01) from 1e-3 instead of fixed 1e-3: a fixed 1e-3 on 16x smaller batches is unstable"
  iterations: "2,701 updates (8.6 M control steps) instead of 100,000 episodes (30 M steps): what 2 CPU cores give in under 2 h"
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
  max_iterations: 2851
  save_interval: 50
augmentation: true
stages:
  - from_iteration: 1501
    weights: [0.1, 0.1, 0.1, 0.5, 0.1, 0.01]
    reason: "yaw penalty w_4 x5 once the repertoire is learned"
  - from_iteration: 1800
    weights: [0.1, 0.3, 0.1, 1.0, 0.1, 0.01]
    reward_shape: {beta: 2.5, epsilon: 3.2}
    reason: "w_4 x10, perpendicular penalty w_2 x3: diagonals still drifted and walked off their heading; beta 2.5 / epsilon 3.2 hold the lateral speed these penalties cost and keep the diagonals' progress-to-perpendicular ratio at the paper's 1.0"
  - from_iteration: 2000
    action_std_max: 0.5
    reason: "the entropy bonus had grown the action std to 2.6 (actions clip at 1), so training rollouts were bang-bang noise unlike the deterministic policy"
  - from_iteration: 2200
    action_std_max: 0.25
    mirror_loss_coeff: 1.0
    reason: "with the std capped, mirrored samples are off-policy (PPO surrogate loss 0.01 -> 0.14, measured): keep symmetry as rsl-rl's mirror loss and learn on-policy samples only"
  - from_iteration: 2701
    weights: [0.1, 0.3, 0.1, 1.0, 1.0, 0.01]
    reason: "u_move w_5 x10: the rotational gaits 5-6 drifted 0.29-0.30 m in 100 s (bar 0.25), 0.35 -> 0.30 over updates 2450-2700; r_u_move is the one term that penalises translation under a rotational command (r_toward and r_perp are 0 there), and it is 0 for every command with |v*| = 1"
