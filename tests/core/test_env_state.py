"""An env restored from another's `state_dict` steps on bit for bit as the original: what makes a
resumed training run the uninterrupted one. Episodes are short so that resets (sampler, random
generator) happen inside the compared steps.
"""

import numpy as np
import pytest
import torch

from salamander.env import EnvConfig, SalamanderEnv
from salamander.state import StateError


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
