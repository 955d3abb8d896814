"""research/overlapped_loop.py: the overlapped loop trains what it says it trains.

Its first update is rsl-rl's own, each later one learns from the rollout of the parameters one
update older, a seed's run repeats bit for bit, an error in the update stops the run with that
error, and `compare` judges both loops' runs at their common last update.
"""

import contextlib
import dataclasses
import io
import json

import pytest
import torch
import yaml

from salamander.constants import ACTION_DIM
from salamander.env import SalamanderEnv
from salamander.policy_io import load_checkpoint
from salamander_train.__main__ import main as salamander_train
from salamander_train.presets import PRESET_DIR, load_preset
from salamander_train.runner.train import runner_config

ITERATIONS = "2"


@pytest.fixture(scope="module")
def loop(import_script):
    return import_script("overlapped_loop")


@pytest.fixture(scope="module")
def tiny_preset(tmp_path_factory):
    """The cpu preset with 4 envs x 8 steps and episodes of 4 steps (so that rewards are logged):
    an update in well under a second."""
    cfg = yaml.safe_load((PRESET_DIR / "cpu.yaml").read_text())
    cfg["env"]["num_envs"], cfg["runner"]["num_steps_per_env"] = 4, 8
    cfg["env"]["episode_steps"] = 4
    path = tmp_path_factory.mktemp("preset") / "tiny.yaml"
    path.write_text(yaml.safe_dump(cfg))
    return str(path)


@pytest.fixture(scope="module")
def runs(loop, tiny_preset, tmp_path_factory):
    """Run directories: rsl-rl's loop, and the overlapped loop twice, same preset and seed."""
    root = tmp_path_factory.mktemp("runs")
    with contextlib.redirect_stderr(io.StringIO()):
        salamander_train(["train", "--preset", tiny_preset, "--iterations", ITERATIONS,
                          "--run-dir", str(root / "rsl_rl")])
        for name in ("overlapped", "again"):
            assert loop.main(["train", "--preset", tiny_preset, "--iterations", ITERATIONS,
                              "--run-dir", str(root / name)]) == 0
    return root


def _params(path) -> dict[str, torch.Tensor]:
    ckpt = load_checkpoint(path)
    return {f"{n}.{k}": v for n in ("actor_state_dict", "critic_state_dict") for k, v in ckpt[n].items()}


def _equal(a: dict, b: dict) -> bool:
    return a.keys() == b.keys() and all(torch.equal(a[k], b[k]) for k in a)


def test_the_first_update_is_rsl_rls_and_the_second_is_not(runs):
    """Update 0 learns from the initial parameters' rollout in both loops, with the same random
    numbers in the same order; update 1 learns from the rollout of the parameters before update 0,
    where rsl-rl's loop collects with those after it."""
    assert _equal(_params(runs / "overlapped" / "model_0.pt"), _params(runs / "rsl_rl" / "model_0.pt"))
    assert not _equal(_params(runs / "overlapped" / "model_1.pt"), _params(runs / "rsl_rl" / "model_1.pt"))


def test_an_overlapped_run_repeats_bit_for_bit(runs):
    assert _equal(_params(runs / "overlapped" / "model_1.pt"), _params(runs / "again" / "model_1.pt"))


def test_the_probe_does_not_train_into_a_run_that_exists(loop, runs, tiny_preset, capsys):
    with pytest.raises(SystemExit) as exc:
        loop.main(["train", "--preset", tiny_preset, "--iterations", "1", "--run-dir", str(runs / "again")])
    assert exc.value.code == 2 and "not empty" in capsys.readouterr().err


def _tiny_runner(loop, runner_class=None):
    cfg = load_preset("cpu")
    cfg = dataclasses.replace(cfg, env=dataclasses.replace(cfg.env, num_envs=4),
                              runner=dataclasses.replace(cfg.runner, num_steps_per_env=8))
    torch.manual_seed(0)
    env = SalamanderEnv(cfg.env, seed=0)
    with contextlib.redirect_stdout(io.StringIO()):
        runner = (runner_class or loop.OverlappedRunner)(env, runner_config(cfg), log_dir=None, device="cpu")
    return runner, env


def test_each_update_learns_from_the_rollout_of_the_parameters_one_update_older(loop):
    """After update 0, the rollout pending for update 1 holds the log-probabilities of the
    parameters update 0 started from, which are no longer the learner's."""
    runner, env = _tiny_runner(loop)
    try:
        before = {k: v.clone() for k, v in runner.alg.actor.state_dict().items()}
        runner.learn(1)
        st = runner.behaviour.storage
        assert st.step == 8
        obs, actions = st.observations.flatten(0, 1), st.actions.flatten(0, 1)
        stored = st.actions_log_prob.flatten(0, 1).squeeze(-1)

        def log_prob(state_dict):
            actor = runner.behaviour.actor
            saved = {k: v.clone() for k, v in actor.state_dict().items()}
            actor.load_state_dict(state_dict)
            with torch.no_grad():
                actor(obs, stochastic_output=True)
                out = actor.get_output_log_prob(actions)
            actor.load_state_dict(saved)
            return out

        assert torch.allclose(log_prob(before), stored, atol=1e-5)
        assert not torch.allclose(log_prob(runner.alg.actor.state_dict()), stored, atol=1e-3)
        assert _equal(runner.behaviour.actor.state_dict(), runner.alg.actor.state_dict())
    finally:
        env.close()


def test_an_update_that_raises_stops_the_run_with_its_error(loop):
    runner, env = _tiny_runner(loop)

    def broken():
        raise FloatingPointError("loss is NaN")

    runner.alg.update = broken
    try:
        with pytest.raises(FloatingPointError, match="loss is NaN"):
            runner.learn(2)
    finally:
        env.close()


def test_the_learners_actor_samples_its_mean_and_leaves_the_generator(loop):
    runner, env = _tiny_runner(loop)
    try:
        dist = runner.alg.actor.distribution
        raw = torch.zeros(3, 2, ACTION_DIM)
        raw[:, 0] = 0.7
        dist.update(raw)
        state = torch.get_rng_state()
        assert torch.equal(dist.sample(), dist.deterministic_output(raw))
        assert torch.equal(torch.get_rng_state(), state)
        runner.behaviour.actor.distribution.update(raw)
        runner.behaviour.actor.distribution.sample()
        assert not torch.equal(torch.get_rng_state(), state)  # the behaviour policy still draws
    finally:
        env.close()


def test_compare_judges_both_loops_at_their_common_last_update(loop, runs, tmp_path):
    out = tmp_path / "cmp.json"
    assert loop.main(["compare", "--baseline", str(runs / "rsl_rl"), "--overlapped", str(runs / "overlapped"),
                      "--episodes", "1", "--duration", "2", "--window", "1",
                      "--figure", str(tmp_path / "cmp.png"), "--json", str(out)]) == 0
    doc = json.loads(out.read_text())
    assert doc["updates"] == int(ITERATIONS)
    assert list(doc["runs"]) == ["rsl-rl loop, seed 0", "overlapped, seed 0"]
    assert all(r["gaits_judged"] == 22 and r["policy"].endswith("model_1.pt") for r in doc["runs"].values())
    assert (tmp_path / "cmp.png").stat().st_size > 0


def test_without_the_lag_the_same_machinery_is_rsl_rls_loop_bit_for_bit(loop):
    """The behaviour copy, the storage hand-over, the collection and the update in its thread,
    run in rsl-rl's order (collect after the update, the learner drawing its discarded samples):
    six updates end on rsl-rl's parameters exactly, so what the overlapped loop changes is the
    lag alone."""
    runner, env = _tiny_runner(loop)
    reference, ref_env = _tiny_runner(loop, loop.DataParallelRunner)
    start = torch.get_rng_state()  # the same after either runner is built
    try:
        reference.logger.log = runner.logger.log = lambda **kw: None
        reference.learn(6)
        torch.set_rng_state(start)
        del runner.alg.actor.distribution.sample  # draws again, as in rsl-rl's update
        obs = env.get_observations()
        runner.alg.train_mode()
        runner.behaviour.train_mode()
        runner._sync_behaviour()
        obs = runner._collect(obs)
        for _ in range(6):
            runner._hand_over()
            update = loop._Update(runner.alg)
            update.start()
            update.finish()
            runner._sync_behaviour()
            obs = runner._collect(obs)
        assert _equal(runner.alg.actor.state_dict(), reference.alg.actor.state_dict())
    finally:
        env.close()
        ref_env.close()
