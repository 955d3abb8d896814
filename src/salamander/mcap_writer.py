"""Write already CDR-serialized ROS 2 messages to an MCAP file of the `ros2` profile.

The file is what `ros2 bag record -s mcap` writes, so `ros2 bag info/play` (rosbag2's mcap
storage) and Foxglove open it: one schema per type (`ros2msg` encoding, the complete .msg text
from salamander.ros2msg, named `pkg/msg/Type`), one channel per topic (`cdr` encoding, with the
channel metadata rosbag2 writes: `offered_qos_profiles`, `topic_type_hash`), a `rosbag2`
metadata record with ROS_DISTRO, chunks compressed with zstd, summary and statistics at the end.

No ROS import here: the recorder node (salamander_policy.recorder_node) hands over bytes and
stamps, this module only knows the file format, and its tests need no workspace.
"""

from __future__ import annotations

import os
import struct
from collections.abc import Mapping, Sequence
from pathlib import Path

import yaml
from mcap.well_known import MessageEncoding, Profile, SchemaEncoding
from mcap.writer import CompressionType, Writer

from salamander.ros2msg import message_definition

LIBRARY = "salamander recorder (mcap-python)"
INFINITE_NS = 2**63 - 1
"""RMW_DURATION_INFINITE: how an endpoint with no deadline / lifespan / lease reports it."""

_QOS_DURATIONS = ("deadline", "lifespan", "liveliness_lease_duration")


class RecordingPathError(ValueError):
    """An output path the recording cannot be written to; the message names it and why."""


def check_output_path(path: str | Path) -> Path:
    """`path` as an absolute file path in an existing, writable folder (nothing is created)."""
    path = Path(path).expanduser().absolute()
    if path.is_dir():
        raise RecordingPathError(f"{path}: is a directory, expected a file name (e.g. run.mcap)")
    if not path.parent.is_dir():
        raise RecordingPathError(f"{path}: directory {path.parent} does not exist")
    if not os.access(path.parent, os.W_OK | os.X_OK):
        raise RecordingPathError(f"{path}: directory {path.parent} is not writable")
    if path.exists() and not os.access(path, os.W_OK):
        raise RecordingPathError(f"{path}: file is not writable")
    return path


def leading_stamp_ns(data: bytes) -> int:
    """The builtin_interfaces/Time that opens a CDR message, in ns (a header's stamp, Clock's clock).

    After the 4-byte encapsulation header (byte 1: 0 big-endian, 1 little-endian) the first
    field's int32 sec and uint32 nanosec follow, aligned already; only meaningful for types whose
    first field is a std_msgs/Header or a builtin_interfaces/Time.
    """
    if len(data) < 12:
        raise ValueError(f"{len(data)} bytes: too short for a CDR message that opens with a time")
    sec, nanosec = struct.unpack_from("<iI" if data[1] & 1 else ">iI", data, 4)
    return sec * 1_000_000_000 + nanosec


def _duration(ns: int) -> dict[str, int]:
    """rmw_time_t as rosbag2 writes it: {sec, nsec}."""
    return {"sec": ns // 1_000_000_000, "nsec": ns % 1_000_000_000}


def offered_qos_yaml(profiles: Sequence[Mapping[str, object]]) -> str:
    """rosbag2's `offered_qos_profiles` text: one YAML entry per publisher's QoS.

    Each profile maps history, reliability, durability, liveliness (rmw's lower-case names:
    keep_last, best_effort, transient_local, ...) and depth, avoid_ros_namespace_conventions
    and the durations deadline, lifespan, liveliness_lease_duration in ns.
    """
    entries = []
    for p in profiles:
        entry: dict[str, object] = {"history": p["history"], "depth": int(p["depth"]),
                                    "reliability": p["reliability"], "durability": p["durability"]}
        entry["deadline"] = _duration(int(p["deadline"]))
        entry["lifespan"] = _duration(int(p["lifespan"]))
        entry["liveliness"] = p["liveliness"]
        entry["liveliness_lease_duration"] = _duration(int(p["liveliness_lease_duration"]))
        entry["avoid_ros_namespace_conventions"] = bool(p["avoid_ros_namespace_conventions"])
        entries.append(entry)
    return yaml.safe_dump(entries, sort_keys=False) if entries else ""


class McapWriter:
    """One open recording: `add_topic` once per topic, then `write` its messages; `close` at the end.

    Without `close` (a killed process) the file still holds every finished chunk and reads
    with a scanning reader; `close` adds the summary that indexed readers and `ros2 bag info`
    use.
    """

    def __init__(self, path: str | Path, type_names: Sequence[str], ros_distro: str = "jazzy",
                 prefixes: Sequence[Path] | None = None) -> None:
        """Check `path` (RecordingPathError) and build the schema of every type in `type_names`
        (`pkg/msg/Type`; MessageDefinitionError for one whose .msg file is not installed) before
        the file is opened, then write the header, the metadata and the schemas.
        """
        self.path = check_output_path(path)
        definitions = {name: message_definition(name, prefixes).encode() for name in type_names}
        self._file = open(self.path, "wb")  # closed in close()
        self._writer = Writer(self._file, compression=CompressionType.ZSTD)
        self._writer.start(profile=Profile.ROS2, library=LIBRARY)
        self._writer.add_metadata("rosbag2", {"ROS_DISTRO": ros_distro})
        self._schemas = {name: self._writer.register_schema(name=name, encoding=SchemaEncoding.ROS2,
                                                            data=text)
                         for name, text in definitions.items()}
        self._topics: dict[int, str] = {}
        self.counts: dict[str, int] = {}
        self._closed = False

    def add_topic(self, topic: str, type_name: str, offered_qos: str = "", type_hash: str = "") -> int:
        """Open the channel of `topic`, whose type is one of `type_names`; returns its id."""
        if type_name not in self._schemas:
            raise KeyError(f"{topic}: type {type_name} is not among the recording's types "
                           f"{sorted(self._schemas)}")
        channel = self._writer.register_channel(
            topic=topic, message_encoding=MessageEncoding.CDR, schema_id=self._schemas[type_name],
            metadata={"offered_qos_profiles": offered_qos, "topic_type_hash": type_hash})
        self._topics[channel] = topic
        self.counts[topic] = 0
        return channel

    def write(self, channel: int, data: bytes, log_time: int, publish_time: int) -> None:
        """Append one message (CDR bytes) of `channel`; times in ns on the recording's clock."""
        topic = self._topics[channel]
        self.counts[topic] += 1
        self._writer.add_message(channel_id=channel, log_time=log_time, data=bytes(data),
                                 publish_time=publish_time, sequence=self.counts[topic])

    def close(self) -> None:
        """Write the summary and close the file (once; later calls do nothing)."""
        if self._closed:
            return
        self._closed = True
        try:
            self._writer.finish()
        finally:
            self._file.close()

    def __enter__(self) -> McapWriter:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()
