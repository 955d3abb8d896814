"""Where a result came from: the code's git commit, recorded with every training session and
experiment record so that a shipped policy names the code that trained it.
"""

import subprocess
from pathlib import Path

_HERE = Path(__file__).resolve().parent


def _git(*args: str) -> str | None:
    try:
        out = subprocess.run(["git", *args], capture_output=True, text=True, timeout=10, cwd=_HERE)
    except (OSError, subprocess.SubprocessError):
        return None
    return out.stdout.strip() if out.returncode == 0 else None


def code_commit() -> str | None:
    """HEAD of the checkout this package runs from (None outside a git checkout)."""
    return _git("rev-parse", "HEAD") or None


def code_dirty() -> bool | None:
    """Whether tracked files differ from HEAD (None outside a git checkout)."""
    status = _git("status", "--porcelain", "--untracked-files=no")
    return None if status is None else bool(status)
