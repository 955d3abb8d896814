"""A non-editable `pip install .` runs `eval` on the shipped policy without the checkout.

The wheel must carry the robot configuration, the presets and the shipped policy as data files
(salamander.resources), so the installed package resolves them under its own prefix, not
through paths relative to a source tree.
"""

import subprocess
import sys
import sysconfig
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]


@pytest.mark.slow
def test_non_editable_install_evaluates_the_shipped_policy(tmp_path):
    venv = tmp_path / "venv"
    subprocess.run([sys.executable, "-m", "venv", str(venv)], check=True)
    py = venv / "bin" / "python"
    r = subprocess.run([str(py), "-m", "pip", "install", "-q", "--no-deps", str(REPO)],
                       capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stderr[-3000:]
    # Dependencies (torch, mujoco, rsl-rl ...) come from this environment as a plain path entry:
    # its .pth files, among them the editable install of the checkout, are not processed.
    site = Path(sysconfig.get_paths(vars={"base": str(venv), "platbase": str(venv)})["purelib"])
    (site / "deps.pth").write_text(sysconfig.get_paths()["purelib"] + "\n")
    where = subprocess.run([str(py), "-c", "import salamander.resources as r, salamander; "
                            "print(salamander.__file__); print(r.data_root())"],
                           capture_output=True, text=True, cwd=tmp_path, timeout=120)
    assert where.returncode == 0, where.stderr[-3000:]
    module, root = where.stdout.split()
    assert Path(module).is_relative_to(venv), f"salamander imported from {module}, not the install"
    assert Path(root) == venv / "share" / "salamander"
    out = tmp_path / "eval.json"
    r = subprocess.run([str(py), "-m", "salamander_train", "eval", "--checkpoint", f"{root}/policies/default",
                        "--gaits", "1", "--episodes", "1", "--duration", "2", "--json", str(out)],
                       capture_output=True, text=True, cwd=tmp_path, timeout=300)
    assert r.returncode == 0, r.stderr[-3000:]
    assert out.is_file() and '"gait": 1' in out.read_text()
