"""An env restored from another's `state_dict` steps on bit for bit as the original: what makes a
resumed training run the uninterrupted one. Episodes are short so that resets (sampler, random
generator) happen inside the compared steps.
"""

import numpy as np
import pytest
import torch

from salamander.env import EnvConfig, SalamanderEnv
from salamander.randomization import RandomizationConfig
from salamander.state import StateError

RANDOMIZED = EnvConfig(num_envs=3, threads=1, episode_steps=4, commands="continuous",
                       randomization=RandomizationConfig(
                           friction_scale=(0.6, 1.4), mass_scale=(0.9, 1.1), kp_scale=(0.8, 1.2),
                           damping_scale=(0.7, 1.3), latency_steps=(0, 4), pose_noise_m=(1e-4, 1e-3)))


def _env(space: str, seed: int, num: int = 3) -> SalamanderEnv:
    return SalamanderEnv(EnvConfig(num_envs=num, threads=1, episode_steps=4, action_space=space),
                         seed=seed)


def _actions(env: SalamanderEnv, steps: int, seed: int) -> list[torch.Tensor]:
    g = torch.Generator().manual_seed(seed)
    return [torch.randn(env.num_envs, env.num_actions, generator=g) for _ in range(steps)]


def _run(env: SalamanderEnv, actions: list[torch.Tensor]) -> list[tuple]:
    out = []
    for a in actions:
        obs, rew, done, extras = env.step(a)
        out.append((obs["policy"].clone(), rew.clone(), done.clone(), dict(extras["log"])))
    return out


@pytest.mark.parametrize("space", ["phase", "joint"])
def test_a_restored_env_steps_exactly_as_the_original(space):
    original = _env(space, seed=1)
    _run(original, _actions(original, 6, seed=0))  # mid-episode, after one reset
    restored = _env(space, seed=2)  # other sampled phases, commands and physics
    restored.load_state_dict(original.state_dict())
    assert torch.equal(restored.get_observations()["policy"], original.get_observations()["policy"])
    later = _actions(original, 9, seed=1)  # two more resets: the sampler draws again
    for (o1, r1, d1, l1), (o2, r2, d2, l2) in zip(_run(original, later), _run(restored, later),
                                                  strict=True):
        assert torch.equal(o1, o2) and torch.equal(r1, r2) and torch.equal(d1, d2)
        assert l1 == l2  # episode sums reported at each reset
    np.testing.assert_array_equal(restored.gait, original.gait)


def test_a_restored_randomized_env_steps_exactly_as_the_original():
    original = SalamanderEnv(RANDOMIZED, seed=1)
    _run(original, _actions(original, 6, seed=0))  # mid-episode, after one reset: new draws
    restored = SalamanderEnv(RANDOMIZED, seed=2)  # other physics, latencies and noise
    restored.load_state_dict(original.state_dict())
    for a, b in zip(restored.sim.models, original.sim.models, strict=True):  # the physics came along
        np.testing.assert_array_equal(a.body_mass, b.body_mass)
        np.testing.assert_array_equal(a.actuator_gainprm, b.actuator_gainprm)
        np.testing.assert_array_equal(a.geom_friction, b.geom_friction)
        np.testing.assert_array_equal(a.dof_damping, b.dof_damping)
    later = _actions(original, 9, seed=1)  # two more resets: commands and physics drawn again
    for (o1, r1, d1, l1), (o2, r2, d2, l2) in zip(_run(original, later), _run(restored, later),
                                                  strict=True):
        assert torch.equal(o1, o2) and torch.equal(r1, r2) and torch.equal(d1, d2) and l1 == l2
    for key, value in original.state_dict()["randomization"].items():
        np.testing.assert_array_equal(restored.state_dict()["randomization"][key], value)
    broken = original.state_dict()
    del broken["randomization"]
    with pytest.raises(StateError, match="'randomization' missing"):
        restored.load_state_dict(broken)


def test_a_state_is_a_copy_that_later_steps_do_not_change():
    env = _env("phase", seed=0)
    state = env.state_dict()
    phase, sim = state["controller"]["phase"].copy(), state["sim"].copy()
    _run(env, _actions(env, 3, seed=0))
    np.testing.assert_array_equal(state["controller"]["phase"], phase)
    np.testing.assert_array_equal(state["sim"], sim)


def test_a_state_of_other_settings_is_refused_naming_the_entry_and_changes_nothing():
    three = _env("phase", seed=0, num=3)
    two = _env("phase", seed=0, num=2)
    before = two.state_dict()
    with pytest.raises(StateError, match=r"env\.episode_sums\.\w+: saved shape \(3,\), this one \(2,\)"):
        two.load_state_dict(three.state_dict())
    after = two.state_dict()
    np.testing.assert_array_equal(after["sim"], before["sim"])
    np.testing.assert_array_equal(after["controller"]["phase"], before["controller"]["phase"])
    joint = _env("joint", seed=0)
    before = joint.state_dict()
    with pytest.raises(StateError, match=r"controller\.action: missing from the saved state"):
        joint.load_state_dict(three.state_dict())  # physics of the same shape: loaded, then undone
    np.testing.assert_array_equal(joint.state_dict()["sim"], before["sim"])
    broken = three.state_dict()
    del broken["rng"]
    with pytest.raises(StateError, match="'rng' missing"):
        three.load_state_dict(broken)
