"""The `ros2msg` schema text of a ROS 2 message type, built from the .msg files it installs.

An MCAP file of the `ros2` profile (what `ros2 bag record` writes, what Foxglove and
mcap_ros2 read) carries one schema per message type: the type's .msg text, then the text of
every type nested in it, each after a line of 80 `=` and a line `MSG: pkg/Type`, so that a
reader decodes the CDR bytes without the packages installed. rosbag2 builds this text from
`share/<pkg>/msg/<Type>.msg` under the prefixes of AMENT_PREFIX_PATH, nested types depth-first
in sorted order; so does this module, without importing ROS, so that the core library can
write recordings and its tests need no workspace.
"""

import os
import re
from collections.abc import Sequence
from pathlib import Path

PRIMITIVES = frozenset({
    "bool", "byte", "char", "float32", "float64", "int8", "uint8", "int16", "uint16", "int32",
    "uint32", "int64", "uint64", "string", "wstring",
})
SEPARATOR = "=" * 80
_NAME = re.compile(r"^([A-Za-z][A-Za-z0-9_]*)/(?:msg/)?([A-Za-z][A-Za-z0-9_]*)$")
_MAX_DEPTH = 50  # deeper nesting than any real message: a cycle


class MessageDefinitionError(LookupError):
    """A type whose .msg file cannot be found (or whose name is not `pkg/[msg/]Type`)."""


def ament_prefixes() -> list[Path]:
    """The install prefixes of AMENT_PREFIX_PATH, in search order."""
    return [Path(p) for p in os.environ.get("AMENT_PREFIX_PATH", "").split(os.pathsep) if p]


def split_type(name: str) -> tuple[str, str]:
    """(package, type) of `pkg/msg/Type` or `pkg/Type`."""
    match = _NAME.match(name)
    if match is None:
        raise MessageDefinitionError(f"not a message type name (pkg/msg/Type): {name!r}")
    return match.group(1), match.group(2)


def msg_file(name: str, prefixes: Sequence[Path]) -> Path:
    """The first `<prefix>/share/<pkg>/msg/<Type>.msg` that exists."""
    package, type_ = split_type(name)
    for prefix in prefixes:
        path = Path(prefix) / "share" / package / "msg" / f"{type_}.msg"
        if path.is_file():
            return path
    searched = ", ".join(str(p) for p in prefixes) or "none (AMENT_PREFIX_PATH is empty)"
    raise MessageDefinitionError(f"no {package}/msg/{type_}.msg under the prefixes {searched}")


def nested_types(text: str, package: str) -> list[str]:
    """`pkg/Type` of every non-primitive field type in .msg `text`, sorted, each once.

    A field type without a package is in the message's own package; array suffixes (`[]`,
    `[5]`, `[<=3]`) and string bounds (`string<=10`) are not part of the type.
    """
    found = set()
    for line in text.splitlines():
        line = line.split("#", 1)[0].strip()
        if not line:
            continue
        base = re.sub(r"\[[^\]]*\]$", "", line.split()[0]).split("<=")[0]
        if base not in PRIMITIVES:
            found.add(base if "/" in base else f"{package}/{base}")
    return sorted(found)


def message_definition(name: str, prefixes: Sequence[Path] | None = None) -> str:
    """The complete `ros2msg` text of message type `name` (e.g. `std_msgs/msg/Header`)."""
    prefixes = ament_prefixes() if prefixes is None else list(prefixes)
    seen: set[str] = set()

    def text_of(type_name: str, depth: int) -> str:
        if depth > _MAX_DEPTH:
            raise MessageDefinitionError(f"{name}: nesting deeper than {_MAX_DEPTH} at {type_name}")
        text = msg_file(type_name, prefixes).read_text()
        package, _ = split_type(type_name)
        for dep in nested_types(text, package):
            if dep not in seen:
                seen.add(dep)
                text += f"\n{SEPARATOR}\nMSG: {dep}\n" + text_of(dep, depth + 1)
        return text

    return text_of(name, 0)
