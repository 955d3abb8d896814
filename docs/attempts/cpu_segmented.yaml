# Attempt, the cpu preset until session 11: its model_3250 (trained in segments, ~2.9 h, the
# first 1,500 updates on shared cores) was the shipped policy; in one run it missed the bar (below).
# Git history holds that policy (policies/default before session 11).
# The paper's method scaled to a 2-core CPU machine, in stages (a curriculum, `stages` below).
# Measured (README and policies/default/training.json before session 11): that policy is model_3250.pt
# of this preset (seed 0), all 22 gaits within the success bar with the default evaluation seed
# and with --seed 1 (solver tolerance 1e-8; trained at 1e-10); 10,467 s logged collection +
# learning in segments, of which the first 1,500 updates ran on cores shared with other
# trainings, and updates 2,951-3,250 ran with --num-envs 128 (6,400 transitions per update).
# Tried, not in the preset: w_4 = 3.0 for updates 3601-4000 did not improve the bar; w_2 = 2.0
# beyond ~3,300 updates brings back a 0.005 rad/s yaw drift on gaits 15-18.
# Not yet within 2 h in one run: this preset as it stands (64 envs throughout, solver tolerance
# 1e-8), one uninterrupted run on idle cores, took 1 h 54 min (10.40 M steps, 1,523 steps/s); its
# checkpoints 3100-3250 hold every translational heading within 4.3-5.9 deg but walk the lateral
# gaits 3-4 at 0.0186 m/s (bar 0.02; docs/attempts/cpu_one_run_model_3200_eval.json), down from
# 0.026 at update 1500 to 0.018 at 2100, in the heavier w_4 / w_2 stages. Compressed
# to 2,801 updates (docs/attempts/cpu_2h.yaml, 1 h 50 min at tolerance 1e-10) it failed gaits
# 11-14 and 19-22 (13-28 deg, a 12-20 deg body-frame lean).
# Tails resumed from that run's update 1750 (docs/attempts): w_1 x2 from 1800 keeps the lateral
# speed but lets gaits 1-2 wander (cpu_w1x2.yaml); beta 3.5 / epsilon 4.2 from 1800 passes 21/22,
# all but gait 1 at 11 deg (cpu_beta.yaml).
# beta 3.5 alone (cpu_beta_only.yaml, one run from 0) passes gaits 1-2 again but fails the four
# diagonals 11-14 (10.8-14.4 deg, a steady turn). beta 2.5 / epsilon 3.2 from 1800 with the
# std-capped stages earlier, ending at 2,700 (cpu_mid.yaml, one run in 1 h 48 min): every
# translational and curved gait passes, the rotational 5-6 drift 0.29-0.30 m (bar 0.25).
# Deviations from the paper (config/train/paper.yaml) and why:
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
