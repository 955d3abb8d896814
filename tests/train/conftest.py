"""A tiny real training run, made once per session through the CLI, for the train/ tests."""

from pathlib import Path

import pytest
from train_cli import cli


@pytest.fixture(scope="session")
def smoke_run(tmp_path_factory) -> Path:
    """Run dir of `train --preset cpu --iterations 2 --num-envs 4 --steps-per-env 8`."""
    run_dir = tmp_path_factory.mktemp("smoke") / "run"
    r = cli("train", "--preset", "cpu", "--iterations", "2", "--num-envs", "4", "--steps-per-env", "8",
            "--run-dir", str(run_dir))
    assert r.returncode == 0, r.stderr[-2000:]
    return run_dir


@pytest.fixture(scope="session")
def smoke_checkpoint(smoke_run) -> Path:
    from salamander_train.train import latest_checkpoint

    return latest_checkpoint(smoke_run)


@pytest.fixture(scope="session")
def smoke_policy(smoke_checkpoint, tmp_path_factory) -> Path:
    """The smoke checkpoint exported through the CLI."""
    out = tmp_path_factory.mktemp("export") / "policy"
    r = cli("export", "--checkpoint", str(smoke_checkpoint), "--out", str(out))
    assert r.returncode == 0, r.stderr[-2000:]
    return out


def exported_run(tmp_path_factory, distribution: str) -> Path:
    """A two-update run of the cpu preset with another action distribution, exported."""
    import yaml

    from salamander_train.presets import PRESET_DIR

    tmp = tmp_path_factory.mktemp(distribution)
    preset = yaml.safe_load((PRESET_DIR / "cpu.yaml").read_text())
    preset["network"]["distribution"] = distribution
    (tmp / f"{distribution}.yaml").write_text(yaml.safe_dump(preset))
    r = cli("train", "--preset", str(tmp / f"{distribution}.yaml"), "--iterations", "2", "--num-envs", "4",
            "--steps-per-env", "8", "--run-dir", str(tmp / "run"))
    assert r.returncode == 0, r.stderr[-2000:]
    r = cli("export", "--checkpoint", str(tmp / "run" / "model_1.pt"), "--out", str(tmp / "policy"))
    assert r.returncode == 0, r.stderr[-2000:]
    return tmp / "policy"


@pytest.fixture(scope="session")
def gaussian_policy(tmp_path_factory) -> Path:
    return exported_run(tmp_path_factory, "gaussian")


@pytest.fixture(scope="session")
def beta_policy(tmp_path_factory) -> Path:
    return exported_run(tmp_path_factory, "beta")
