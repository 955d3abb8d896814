"""`ppo.learning_rate_steps`: the rate each update trains with, in a new and in a resumed run, and
the preset errors that name the key."""

from pathlib import Path

import pytest
import torch
import yaml
from train_cli import cli

from salamander import config
from salamander_train.lr_steps import LearningRateStep, rate_at
from salamander_train.presets import PRESET_DIR, TrainConfig

STEPS = [{"update": 2, "learning_rate": 1.0e-3}, {"update": 4, "learning_rate": 5.0e-5}]
TINY = ["--num-envs", "4", "--steps-per-env", "8", "--threads", "1"]


def test_rate_at_is_the_last_step_reached():
    steps = [LearningRateStep(2, 1e-3), LearningRateStep(4, 5e-5)]
    assert [rate_at(u, 3e-4, steps) for u in range(6)] == [3e-4, 3e-4, 1e-3, 1e-3, 5e-5, 5e-5]
    assert rate_at(10, 3e-4, []) == 3e-4


def _preset(tmp_path: Path, **ppo) -> Path:
    data = yaml.safe_load((PRESET_DIR / "cpu.yaml").read_text())
    data["ppo"] |= ppo
    data["runner"]["save_interval"] = 1
    path = tmp_path / "preset.yaml"
    path.write_text(yaml.safe_dump(data))
    return path


@pytest.mark.parametrize(("ppo", "message"), [
    ({"learning_rate_steps": STEPS, "schedule": "adaptive"}, "ppo.learning_rate_steps: change the rate"),
    ({"learning_rate_steps": STEPS[::-1]}, "ppo.learning_rate_steps: updates must increase, got [4, 2]"),
    ({"learning_rate_steps": [{"update": 0, "learning_rate": 1e-3}]},
     "ppo.learning_rate_steps[0].update: must be >= 1"),
    ({"learning_rate_steps": [{"update": 5, "learning_rate": -1e-3}]},
     "ppo.learning_rate_steps[0].learning_rate: must be > 0"),
    ({"learning_rate_steps": [{"update": 5}]}, "missing key ppo.learning_rate_steps[0].learning_rate"),
])
def test_bad_steps_name_the_key(tmp_path, ppo, message):
    with pytest.raises(config.ConfigError, match=message.replace("[", r"\[").replace("]", r"\]")):
        config.load(TrainConfig, _preset(tmp_path, **ppo))


def _rates(run: Path) -> dict[int, float]:
    """The optimizer's rate in each checkpoint: the rate of the update that made it."""
    return {int(p.stem.split("_")[1]): torch.load(p, weights_only=True)["optimizer_state_dict"]
            ["param_groups"][0]["lr"] for p in run.glob("model_*.pt")}


def test_a_run_and_its_resume_follow_the_steps(tmp_path):
    """Updates 0-1 train with the preset's 3e-4, 2-3 with 1e-3, 4-5 with 5e-5; the run is stopped
    after update 2 and resumed, and the resumed updates (whose optimizer state was saved with 1e-3)
    still take the step at update 4.
    """
    preset = str(_preset(tmp_path, learning_rate=3.0e-4, learning_rate_steps=STEPS))
    run = tmp_path / "run"
    first = cli("train", "--preset", preset, "--iterations", "3", "--run-dir", str(run), *TINY)
    assert first.returncode == 0, first.stderr[-2000:]
    resumed = cli("train", "--preset", preset, "--iterations", "6", "--run-dir", str(run), "--resume",
                  *TINY)
    assert resumed.returncode == 0, resumed.stderr[-2000:]
    assert _rates(run) == pytest.approx({0: 3e-4, 1: 3e-4, 2: 1e-3, 3: 1e-3, 4: 5e-5, 5: 5e-5})
    recorded = yaml.safe_load((run / "config.yaml").read_text())["train"]["ppo"]["learning_rate_steps"]
    assert recorded == STEPS
