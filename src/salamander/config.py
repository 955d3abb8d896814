"""Strict loading of YAML configuration into dataclasses.

Configuration is plain data (YAML under config/). Loading checks every key against the dataclass
it fills: an unknown key, a missing key, a wrong type or a value out of range stops the load with
an error that names the file and the dotted key, before any simulation or training starts.
"""

import dataclasses
import math
import types
import typing
from pathlib import Path
from typing import Any, TypeVar

import yaml

T = TypeVar("T")


class ConfigError(ValueError):
    """A configuration file that cannot be used; the message names the file and the key."""


def _check_union(value: Any, hint: Any, where: str) -> Any:
    args = typing.get_args(hint)
    if value is None and type(None) in args:
        return None
    errors = []
    for arg in (a for a in args if a is not type(None)):
        try:
            return _check(value, arg, where)
        except ConfigError as err:
            errors.append(str(err))
    raise ConfigError(errors[0])


def _check_sequence(value: Any, hint: Any, where: str) -> Any:
    if not isinstance(value, list | tuple):
        raise ConfigError(f"{where}: expected a list, got {type(value).__name__}")
    (item,) = typing.get_args(hint)[:1]
    items = [_check(v, item, f"{where}[{i}]") for i, v in enumerate(value)]
    return tuple(items) if typing.get_origin(hint) is tuple else items


def _check_mapping(value: Any, hint: Any, where: str) -> Any:
    if not isinstance(value, dict):
        raise ConfigError(f"{where}: expected a mapping, got {type(value).__name__}")
    _, vt = typing.get_args(hint)
    return {str(k): _check(v, vt, f"{where}.{k}") for k, v in value.items()}


def _check_float(value: Any, where: str) -> float:
    if isinstance(value, bool) or not isinstance(value, int | float):
        raise ConfigError(f"{where}: expected a number, got {value!r}")
    if not math.isfinite(value):
        raise ConfigError(f"{where}: must be finite, got {value!r}")
    return float(value)


def _check_scalar(value: Any, hint: type, where: str) -> Any:
    """int, bool and str: exactly that type (a bool is not an int here, an int not a bool)."""
    names = {int: "an integer", bool: "true or false", str: "a string"}
    if isinstance(value, bool) != (hint is bool) or not isinstance(value, hint):
        raise ConfigError(f"{where}: expected {names[hint]}, got {value!r}")
    return value


def _check(value: Any, hint: Any, where: str) -> Any:
    """Convert `value` to type `hint` or raise ConfigError naming `where`."""
    origin = typing.get_origin(hint)
    if dataclasses.is_dataclass(hint):
        if not isinstance(value, dict):
            raise ConfigError(f"{where}: expected a mapping, got {type(value).__name__}")
        return _build(hint, value, where)
    if origin in (typing.Union, types.UnionType):
        return _check_union(value, hint, where)
    if origin in (list, tuple):
        return _check_sequence(value, hint, where)
    if origin is dict:
        return _check_mapping(value, hint, where)
    if hint is float:
        return _check_float(value, where)
    if hint in (int, bool, str):
        return _check_scalar(value, hint, where)
    if hint is Any:
        return value
    raise TypeError(f"unsupported config type {hint} at {where}")


def _build(cls: type[T], data: dict, where: str) -> T:
    hints = typing.get_type_hints(cls)
    fields = {f.name: f for f in dataclasses.fields(cls)}
    unknown = sorted(set(data) - set(fields))
    if unknown:
        raise ConfigError(f"{where}: unknown key {where}.{unknown[0]}" if where else
                          f"unknown key {unknown[0]}")
    kwargs = {}
    for name, field in fields.items():
        key = f"{where}.{name}" if where else name
        if name not in data:
            if field.default is dataclasses.MISSING and field.default_factory is dataclasses.MISSING:
                raise ConfigError(f"missing key {key}")
            continue
        kwargs[name] = _check(data[name], hints[name], key)
    obj = cls(**kwargs)
    validate = getattr(obj, "validate", None)
    if validate is not None:
        for key, message in validate():
            raise ConfigError(f"{where + '.' if where else ''}{key}: {message}")
    return obj


def from_dict(cls: type[T], data: dict, source: str = "<dict>") -> T:
    """Build dataclass `cls` from a mapping; errors are prefixed with `source`."""
    if not isinstance(data, dict):
        raise ConfigError(f"{source}: expected a mapping at the top level")
    try:
        return _build(cls, data, "")
    except ConfigError as err:
        raise ConfigError(f"{source}: {err}") from None


def load_yaml(path: str | Path) -> dict:
    """Read a YAML mapping, with errors that name the file."""
    path = Path(path)
    if not path.is_file():
        raise ConfigError(f"{path}: configuration file not found")
    try:
        data = yaml.safe_load(path.read_text())
    except yaml.YAMLError as err:
        raise ConfigError(f"{path}: not valid YAML: {err}") from None
    if not isinstance(data, dict):
        raise ConfigError(f"{path}: expected a mapping at the top level")
    return data


def load(cls: type[T], path: str | Path) -> T:
    """Load YAML file `path` into dataclass `cls` with full validation."""
    return from_dict(cls, load_yaml(path), str(path))


def to_dict(obj: Any) -> dict:
    """Plain-data copy of a config dataclass, for saving the resolved configuration."""
    return dataclasses.asdict(obj)
