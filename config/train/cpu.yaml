# The paper's method scaled to a 2-core CPU machine, in stages (a curriculum, `stages` below).
# Measured (session 11; README, Results): one uninterrupted run,
# `python -m salamander_train train --preset cpu --seed 0`, nothing else on the cores: 1 h 49 min
# 32 s wall-clock (6,573 s; 6,552 s logged collection + learning), 2,801 updates, 8.96 M control
# steps, 1,368 steps/s, 470 MB max RSS. Its last checkpoint, model_2800.pt
# (docs/attempts/checkpoints/cpu_seed0_model_2800.pt), passes 22 of 22 gaits with the default
# evaluation seed (worst heading gait 18 at 8.6 deg, gaits 5-6 drift 0.209 / 0.139 m), with
# --seed 1 (8.3 deg, 0.205 / 0.209 m) and --seed 2 (9.4 deg, 0.178 / 0.225 m):
# docs/attempts/cpu_model_2800_eval*.json. A run from 0 is deterministic: its logged losses
# repeat those of the earlier runs of these stages update for update. Not shipped yet: it drives
# the legs bang-bang and flips decisions near the 1 s mark, so the sim graph's path departs from
# the training env's beyond tests/ros/test_parity.py's tolerances (phase error at 1 s 0.29-0.63
# rad, position error up to 1.3x the tolerance, 5 runs); the shipped policy (policies/default)
# is model_3250 of docs/attempts/cpu_segmented.yaml.
# How the stages were found (docs/attempts/, each with its measured evaluation): the previous
# shipped recipe (cpu_segmented.yaml) reached the bar only in segments (~2.9 h); in one run it
# walked the lateral gaits at 0.0186 m/s. beta 2.5 / epsilon 3.2 from update 1800 keep the lateral
# speed (cpu_mid.yaml: every translational gait passes at update 2700), but there the rotational
# gaits 5-6 turn with two diagonal legs cycling and circle (0.29-0.30 m drift). Tails from that
# run's model_2700 lowered the drift only with the std cap raised back to 0.5 (w_5 x10 at std 0.25
# for 150 updates: no change; w_5 and w_6 x10 at 0.5 for 100 updates: 0.23 / 0.25 m,
# cpu_mid_tail.yaml, 21 of 22 with --seed 1); this preset runs that tail for 300 updates, from 2501.
# The turn still uses two legs (the other two cover 0.43-0.47 of the circle in 5 s) with less
# axial drift. Deviations from the paper (config/train/paper.yaml) and why:
notes:
  batch: "64 envs x 50 steps = 3,200 transitions per update instead of 42,000: a 42,000 update with 20 epochs takes minutes on 2 cores; many small updates learn faster per wall-clock second"
  network: "[256, 128, 64] instead of [1024, 512, 256]: about 1/10 of the update cost (shared/notes/rsl-rl.md)"
  epochs: "5 epochs instead of 20, matching the smaller batch (rsl-rl's default)"
  learning_rate: "adaptive (KL-targeted, desired_kl 0.01) from 1e-3 instead of fixed 1e-3: a fixed 1e-3 on 16x smaller batches is unstable"
  iterations: "2,801 updates (9.0 M control steps) instead of 100,000 episodes (30 M steps): what 2 CPU cores give in under 2 h"
  stages: "the paper's weights for 1,500 updates, then a heavier yaw penalty (w_4) and, from 1,800, a heavier perpendicular penalty (w_2), with the lateral gaits' reward factors beta / epsilon raised, then a capped action std with the mirror loss, then a tail for the rotational gaits (u_move w_5 and coverage w_6 x10 at std 0.5): at 1/6 of the paper's samples the policy walks every gait but keeps a slow yaw drift (up to 0.02 rad/s on diagonals) that the 100 s deviation angle integrates; 5 s pose stacks make that drift cost little with the paper's weights"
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
  - from_iteration: 2501
    weights: [0.1, 0.3, 0.1, 1.0, 1.0, 0.1]
    action_std_max: 0.5
    reason: "gaits 5-6 circle (two legs cycle, two oscillate): u_move w_5 x10 penalises their translation (0 for every command with |v*| = 1) and coverage w_6 x10 rewards the two idle legs for cycling; std 0.5 so that they explore (measured at 2800: they still oscillate, coverage 0.43-0.47; the drift fell with the axial speed)"
