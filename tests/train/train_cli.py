"""Run the offline CLI in a subprocess, as a user would (not a test module)."""

import os
import subprocess
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]


def cli(*args: str, timeout: float = 120, env: dict[str, str] | None = None) -> subprocess.CompletedProcess:
    """`python -m salamander_train ARGS` in a subprocess, from the repository root; `env` adds to
    (or replaces entries of) this process's environment.
    """
    return subprocess.run([sys.executable, "-m", "salamander_train", *args], cwd=REPO,
                          capture_output=True, text=True, timeout=timeout,
                          env=None if env is None else {**os.environ, **env})
