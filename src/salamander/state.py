"""Saving and restoring the numpy state of the env's parts, so a resumed training run steps on
exactly as the uninterrupted one would have.

A part's `state_dict()` returns copies of its arrays (and nested parts' dicts); its
`load_state_dict()` puts them back through `restore_arrays`, which refuses a state of another
shape (another number of robots, another stack length) naming the entry, before changing anything.
"""

from collections.abc import Iterable, Mapping

import numpy as np


class StateError(ValueError):
    """A saved state that does not fit the object it is loaded into."""


def checked(current: np.ndarray, saved: object, where: str) -> np.ndarray:
    """A copy of `saved` in `current`'s dtype, refused unless its shape and dtype kind match."""
    current, value = np.asarray(current), np.asarray(saved)
    if value.shape != current.shape:
        raise StateError(f"{where}: saved shape {value.shape}, this one {current.shape}")
    if value.dtype.kind != current.dtype.kind:
        raise StateError(f"{where}: saved dtype {value.dtype}, this one {current.dtype}")
    return value.astype(current.dtype, copy=True)


def restore_arrays(owner: object, state: Mapping, names: Iterable[str], where: str) -> None:
    """Set `owner.<name>` to a checked copy of `state[name]` for every name; all are checked
    before any is set. `where` names the part in the error.
    """
    values = {}
    for name in names:
        if name not in state:
            raise StateError(f"{where}.{name}: missing from the saved state")
        values[name] = checked(getattr(owner, name), state[name], f"{where}.{name}")
    for name, value in values.items():
        setattr(owner, name, value)


def copy_arrays(owner: object, names: Iterable[str]) -> dict[str, np.ndarray]:
    """Copies of `owner.<name>` for every name: a state that later steps do not change."""
    return {name: np.array(getattr(owner, name), copy=True) for name in names}
