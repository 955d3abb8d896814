"""Make tests/ importable (for `emulators`) and salamander_hw/salamander_mocap without colcon."""

import sys
from pathlib import Path

_ROOT = Path(__file__).resolve().parents[2]
for path in (_ROOT / "tests", _ROOT / "salamander_hw", _ROOT / "salamander_mocap"):
    if str(path) not in sys.path:
        sys.path.insert(0, str(path))
