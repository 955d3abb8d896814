"""Where the project's data files live: `config/` and `policies/` of a source checkout, or the
copies a non-editable install puts under `<prefix>/share/salamander/`.

One lookup for every caller (robot physics, training presets, the shipped policy, the launch
files), so the same code runs from a checkout, an editable install and a wheel.
"""

import sys
from pathlib import Path

_CHECKOUT = Path(__file__).resolve().parents[2]
_INSTALLED = Path(sys.prefix) / "share" / "salamander"


def data_root() -> Path:
    """The folder that holds `config/` and `policies/`: the checkout's when this module runs from
    one (it has `config/robot.yaml`), otherwise the installed copy.
    """
    return _CHECKOUT if (_CHECKOUT / "config" / "robot.yaml").is_file() else _INSTALLED


def data_path(*parts: str) -> Path:
    """A path below the data root, such as the presets folder `config/train`."""
    return data_root().joinpath(*parts)
