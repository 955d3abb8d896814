"""Tiny real runs (ours and e2e) trained once per session through the CLI, and their records."""

import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "train"))
from train_cli import cli

from salamander_train.__main__ import main

TINY_TRAIN = ("--preset", "cpu", "--iterations", "2", "--num-envs", "4", "--steps-per-env", "8")
TINY_RECORD = ("--episodes-reward", "1", "--duration-reward", "3", "--episodes-dev", "2",
               "--duration-dev", "2", "--duration-figures", "4", "--segment", "1", "--seed", "3")


def _train(root: Path, name: str, *flags: str) -> Path:
    run_dir = root / name
    r = cli("train", *TINY_TRAIN, *flags, "--run-dir", str(run_dir))
    assert r.returncode == 0, r.stderr[-2000:]
    return run_dir


@pytest.fixture(scope="session")
def tiny_runs(tmp_path_factory) -> dict[str, Path]:
    """{'ours': run dir, 'e2e': run dir} of 2-iteration trainings."""
    root = tmp_path_factory.mktemp("runs")
    return {"ours": _train(root, "ours"), "e2e": _train(root, "e2e", "--e2e")}


@pytest.fixture(scope="session")
def records(tiny_runs, tmp_path_factory) -> Path:
    """experiments/ with all four methods: ours and e2e real, the ablations stand-ins of ours."""
    root = tmp_path_factory.mktemp("experiments")
    plan = [("ours", "ours", ()), ("e2e", "e2e", ()), ("ours", "wo_cov", ("--stand-in",)),
            ("ours", "wo_aug", ("--stand-in",))]
    for run, method, extra in plan:
        assert main(["experiment", "record", "--run-dir", str(tiny_runs[run]), "--method", method,
                     "--out", str(root / f"{method}_seed0"), *TINY_RECORD, *extra]) == 0
    return root


@pytest.fixture(scope="session")
def report(records, tmp_path_factory) -> Path:
    out = tmp_path_factory.mktemp("docs") / "REPORT.md"
    r = cli("experiment", "report", "--experiments", str(records), "--out", str(out))
    assert r.returncode == 0, r.stderr[-2000:]
    return out
