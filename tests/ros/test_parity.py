"""Parity with training: the sim graph and SalamanderEnv, same start, same command.

Both start from the state the sim node starts in (rest posture settled at the origin; the
TG's initial phases from config/sim.yaml) and get gait 1. The graph runs at real time
(real_time_factor 1) so that DDS and timer latency count as they would on the robot. The
env is stepped with the same exported policy, as training steps it.

What separates the two, besides the contact dynamics, which amplify any difference over time:
the TG spreads each 0.1 s phase increment over five 0.02 s steps where training jumps to the
new targets at once (targets lag by up to 0.08 s x omega); a new phase velocity reaches the
TG up to one TG period plus DDS latency after the policy's tick; the first targets are rate
limited from the rest posture; and timer jitter under CPU load. Measured with the interim
shipped policy (iteration 250), two runs: max position error 0.068-0.070 m over a 1.48 m
walk (final 0.018-0.020 m), max yaw error 0.09 rad, phase error after 1 s 0.008-0.033 rad;
iteration 150: 0.13-0.16 m, 0.19-0.26 rad. With a 0.1 s TG period (each new phase
velocity then waits a whole period, both timers firing on the same /clock update) the
errors double (0.31 m, 0.33 rad, 0.1 rad after 1 s). The tolerances keep a margin of ~2x.
"""

import math

import numpy as np
import pytest
from graph_client import GraphClient, require_policy, start_sim_graph
from ros_graph import requires_ros

from salamander_bringup import graph as bringup

pytestmark = [pytest.mark.ros, pytest.mark.slow, requires_ros]

DURATION = 15.0  # [s sim] of walking compared
TG_PERIOD = 0.02
INITIAL_PHASE = np.zeros(5)  # config/sim.yaml tg_node initial_phase
POSITION_TOLERANCE = 0.2  # [fraction of the env's path length so far] + 5 cm, every 0.1 s
YAW_TOLERANCE = 0.3  # [rad]
PHASE_TOLERANCE_1S = 0.2  # [rad] after the first second, before the dynamics diverge


def env_rollout(policy_dir, steps: int) -> tuple[np.ndarray, np.ndarray]:
    """Poses (steps + 1, 3) and phases (steps + 1, 5) of the training env, every 0.1 s."""
    import torch

    from salamander.constants import RESET_HEIGHT, SETTLE_TIME
    from salamander.env import EnvConfig, SalamanderEnv
    from salamander.gaits import COMMAND_TABLE
    from salamander.policy_io import load_policy
    from salamander.pose import body_pose_from_girdles
    from salamander.tg import rest_posture

    policy = load_policy(policy_dir)
    env = SalamanderEnv(EnvConfig(num_envs=1, threads=1))
    ids = np.array([0])
    env.sim.reset(ids, rest_posture()[None], RESET_HEIGHT,
                  round(SETTLE_TIME / env.robot.model.opt.timestep))
    pose = body_pose_from_girdles(env.sim.front, env.sim.hind)
    env.controller.reset(ids, INITIAL_PHASE[None], pose, COMMAND_TABLE[0][None])
    poses, phases = [pose[0]], [INITIAL_PHASE.copy()]
    for _ in range(steps):
        env.step(torch.as_tensor(policy(env.controller.observe())))
        poses.append(body_pose_from_girdles(env.sim.front, env.sim.hind)[0])
        phases.append(env.controller.phase[0].copy())
    env.close()
    return np.array(poses), np.array(phases)


def in_start_frame(poses: np.ndarray) -> np.ndarray:
    """(x, y) in the body frame of the first pose, and the unwrapped yaw change."""
    x0, y0, yaw0 = poses[0]
    c, s = math.cos(yaw0), math.sin(yaw0)
    dx, dy = poses[:, 0] - x0, poses[:, 1] - y0
    dyaw = np.concatenate([[0.0], np.cumsum(np.angle(np.exp(1j * np.diff(poses[:, 2]))))])
    return np.stack([c * dx + s * dy, -s * dx + c * dy, dyaw], axis=1)


@pytest.mark.parametrize("chain", list(bringup.CHAINS))
def test_graph_trajectory_matches_the_training_env(graph, ros_context, chain):
    """Both chains (salamander_bringup.graph.CHAINS: events, the setups' default, and timers)
    must walk the training env's path.
    """
    policy_dir = require_policy()
    start_sim_graph(graph, rtf=1.0, overrides=bringup.chain(chain) or None)
    client = GraphClient(ros_context)
    try:
        client.wait_ready()
        t_sent = client.send(1)
        client.wait(lambda: len(client.states_between(t_sent, math.inf)) and
                    np.any(client.states_between(t_sent, math.inf)[:, 1] == 1), 30.0, "WALK")
        walk = client.states_between(t_sent, math.inf)
        t0 = walk[walk[:, 1] == 1][0, 0] - TG_PERIOD  # the first WALK state is one step in
        client.wait_sim(t0 + DURATION + 0.2 - client.now())
        poses = client.poses_between(t0 - 0.05, t0 + DURATION + 0.1)
        states = client.states_between(t0, t0 + DURATION + 0.1)
    finally:
        client.close()

    steps = round(DURATION / 0.1)
    env_poses, env_phases = env_rollout(policy_dir, steps)
    times = t0 + 0.1 * np.arange(steps + 1)
    graph_poses = np.stack([np.interp(times, poses[:, 0], poses[:, k]) for k in (1, 2)] +
                           [np.interp(times, poses[:, 0], np.unwrap(poses[:, 3]))], axis=1)
    g, e = in_start_frame(graph_poses), in_start_frame(env_poses)
    position_error = np.hypot(g[:, 0] - e[:, 0], g[:, 1] - e[:, 1])
    path = np.concatenate([[0.0], np.cumsum(np.hypot(*np.diff(e[:, :2], axis=0).T))])
    yaw_error = np.abs(g[:, 2] - e[:, 2])
    k1 = 10  # phases after 1 s
    graph_phase_1s = np.array([np.interp(times[k1], states[:, 0], np.unwrap(states[:, 2 + j]))
                               for j in range(5)])
    phase_error = np.abs(np.angle(np.exp(1j * (graph_phase_1s - env_phases[k1]))))
    print(f"parity ({chain}) over {DURATION} s: env moved ({e[-1, 0]:.3f}, {e[-1, 1]:.3f}) m, yaw {e[-1, 2]:.3f}; "
          f"graph ({g[-1, 0]:.3f}, {g[-1, 1]:.3f}) m, yaw {g[-1, 2]:.3f}; max position error "
          f"{position_error.max():.3f} m ({(position_error / np.maximum(path, 1e-9))[10:].max():.3f} "
          f"of the path after 1 s), final {position_error[-1]:.3f} m; max yaw error "
          f"{yaw_error.max():.3f} rad; phase error at 1 s {phase_error.max():.3f} rad")
    assert np.all(position_error <= POSITION_TOLERANCE * path + 0.05)
    assert np.all(yaw_error <= YAW_TOLERANCE)
    assert np.all(phase_error <= PHASE_TOLERANCE_1S)
