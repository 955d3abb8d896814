# Attempt (session 10): cpu_mid.yaml (updates 0-2700 unchanged, so a run from 0 repeats its
# model_2700) and a 100-update tail for the rotational gaits 5-6. Their policy turns with two
# diagonal legs cycling at the phase-velocity limit (LH +pi/2, RF -pi/2 for gait 5) and the other
# two oscillating (coverage 0.45); the shipped policy turns with all four (coverage 0.97). With
# two legs the body also moves along its axis at 15-48 mm/s, set by the random initial phase
# offset of the two legs, so it circles (radius 0.1-0.3 m) instead of turning in place; the
# 100 s deviation distance is that circle's chord. Tails of 100 updates from model_2700 (gaits
# 5-6, 10 x 100 s): u_move w_5 x10 with std 0.5 -> 0.26 m at 2800 (|v_x| 32 -> 26 mm/s);
# coverage w_6 x10 with std 0.5 -> 0.267 / 0.242 m (full eval: 21 of 22, every other gait
# passes); turn reward w_3 x3 -> 0.28 m, no faster turning. This file combines the two.
# Measured: one uninterrupted run from 0 (seed 0, idle cores): 1 h 54 min 59 s (6,900 s, 8.96 M
# control steps, 1,300 steps/s, 472 MB max RSS; updates 0-2700 repeat cpu_mid's exactly, the logged
# losses match). model_2800, full eval, default seed (94.6 s; cpu_mid_tail_model_2800_eval.json):
# 22 of 22, worst gait 19 at 9.03 deg, gaits 5-6 drift 0.231 / 0.248 m at 0.173 / 0.164 rad/s.
# With --seed 1: 21 of 22, gait 5 drifts 0.305 m (gait 6 0.222). Checkpoint:
# docs/attempts/checkpoints/cpu_mid_tail_seed0_model_2800.pt.
notes:
  batch: "64 envs x 50 steps = 3,200 transitions per update instead of 42,000: a 42,000 update with 20 epochs takes minutes on 2 cores; many small updates learn faster per wall-clock second"
  network: "[256, 128, 64] instead of [1024, 512, 256]: about 1/10 of the update cost (shared/notes/rsl-rl.md)"
  epochs: "5 epochs instead of 20, matching the smaller batch (rsl-rl's default)"
  learning_rate: "adaptive (KL-targeted, desired_kl 0.01) from 1e-3 instead of fixed 1e-3: a fixed 1e-3 on 16x smaller batches is unstable"
  iterations: "2,801 updates (9.0 M control steps) instead of 100,000 episodes (30 M steps): what 2 CPU cores give in under 2 h"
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
  max_iterations: 2801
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
    weights: [0.1, 0.3, 0.1, 1.0, 1.0, 0.1]
    action_std_max: 0.5
    reason: "gaits 5-6 circle (two legs cycle, two oscillate): u_move w_5 x10 penalises their translation (0 for every command with |v*| = 1) and coverage w_6 x10 rewards the two idle legs for cycling; std 0.5 so that the idle legs explore"
