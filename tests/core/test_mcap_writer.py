"""salamander.ros2msg and salamander.mcap_writer without ROS: schema text, file layout, stamps.

The message packages here are made up in a temporary install prefix, and the CDR bytes are
written by hand, so the tests pin the format itself: what rosbag2 writes and what mcap_ros2
(Foxglove's reader) decodes.
"""

import struct

import pytest
import yaml
from mcap.reader import NonSeekingReader, make_reader
from mcap_ros2.decoder import DecoderFactory

from salamander.mcap_writer import (
    INFINITE_NS,
    McapWriter,
    RecordingPathError,
    check_output_path,
    leading_stamp_ns,
    offered_qos_yaml,
)
from salamander.ros2msg import SEPARATOR, MessageDefinitionError, message_definition, nested_types

TIME_MSG = "int32 sec\nuint32 nanosec\n"
SAMPLE_MSG = "# a stamped sample\nuint8 MODE_A=1\nbuiltin_interfaces/Time stamp\nPart part  # same package\nfloat64[2] v\n"
PART_MSG = "string<=8 name\nfloat64 x\n"


@pytest.fixture
def prefix(tmp_path):
    """An install prefix with share/<pkg>/msg/*.msg of two made-up packages and Time."""
    files = {"builtin_interfaces/msg/Time.msg": TIME_MSG, "demo_msgs/msg/Sample.msg": SAMPLE_MSG,
             "demo_msgs/msg/Part.msg": PART_MSG}
    for rel, text in files.items():
        path = tmp_path / "prefix" / "share" / rel
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(text)
    return tmp_path / "prefix"


def cdr_sample(sec: int, nanosec: int, name: str, x: float, v: tuple[float, float]) -> bytes:
    """demo_msgs/msg/Sample as little-endian CDR, laid out by hand (alignment from the payload start)."""
    body = struct.pack("<iI", sec, nanosec)  # stamp, offset 0
    raw = name.encode() + b"\0"
    body += struct.pack("<I", len(raw)) + raw  # string: length with the NUL, then the bytes
    body += b"\0" * (-len(body) % 8) + struct.pack("<d", x)  # float64 aligned to 8
    body += struct.pack("<2d", *v)  # float64[2]: fixed size, no length prefix
    return b"\x00\x01\x00\x00" + body


def test_nested_types_resolve_packages_and_drop_arrays_bounds_comments_constants():
    assert nested_types(SAMPLE_MSG, "demo_msgs") == ["builtin_interfaces/Time", "demo_msgs/Part"]
    assert nested_types("geometry_msgs/Point[] pts\nstring<=3[<=2] s\n", "x") == ["geometry_msgs/Point"]


def test_message_definition_is_rosbag2s_ros2msg_text(prefix):
    text = message_definition("demo_msgs/msg/Sample", [prefix])
    expected = (SAMPLE_MSG + f"\n{SEPARATOR}\nMSG: builtin_interfaces/Time\n" + TIME_MSG
                + f"\n{SEPARATOR}\nMSG: demo_msgs/Part\n" + PART_MSG)
    assert text == expected
    assert len(SEPARATOR) == 80 and set(SEPARATOR) == {"="}


def test_missing_definition_names_the_type_and_the_prefixes(prefix):
    with pytest.raises(MessageDefinitionError, match=r"demo_msgs/msg/Nope\.msg under the prefixes .*prefix"):
        message_definition("demo_msgs/msg/Nope", [prefix])
    with pytest.raises(MessageDefinitionError, match="not a message type name"):
        message_definition("Sample", [prefix])


def test_leading_stamp_reads_either_byte_order():
    assert leading_stamp_ns(cdr_sample(3, 250_000_000, "a", 0.0, (0.0, 0.0))) == 3_250_000_000
    big_endian = b"\x00\x00\x00\x00" + struct.pack(">iI", 7, 5)
    assert leading_stamp_ns(big_endian) == 7_000_000_005
    with pytest.raises(ValueError, match="too short"):
        leading_stamp_ns(b"\x00\x01\x00\x00\x01")


def test_offered_qos_yaml_is_rosbag2s_layout():
    profile = {"history": "unknown", "depth": 0, "reliability": "reliable", "durability": "volatile",
               "deadline": INFINITE_NS, "lifespan": 10_000_000_000, "liveliness": "automatic",
               "liveliness_lease_duration": INFINITE_NS, "avoid_ros_namespace_conventions": False}
    loaded = yaml.safe_load(offered_qos_yaml([profile]))
    assert loaded == [{"history": "unknown", "depth": 0, "reliability": "reliable", "durability": "volatile",
                       "deadline": {"sec": 9223372036, "nsec": 854775807},
                       "lifespan": {"sec": 10, "nsec": 0}, "liveliness": "automatic",
                       "liveliness_lease_duration": {"sec": 9223372036, "nsec": 854775807},
                       "avoid_ros_namespace_conventions": False}]
    assert offered_qos_yaml([]) == ""


def test_recording_reads_back_with_mcap_ros2(prefix, tmp_path):
    path = tmp_path / "run.mcap"
    with McapWriter(path, ["demo_msgs/msg/Sample"], ros_distro="jazzy", prefixes=[prefix]) as writer:
        channel = writer.add_topic("/ns/sample", "demo_msgs/msg/Sample", "- qos: x\n", "RIHS01_ab")
        for k in range(3):
            data = cdr_sample(k, 500_000_000, f"p{k}", 1.5 * k, (k, -k))
            writer.write(channel, data, log_time=10 + k, publish_time=leading_stamp_ns(data))
    assert writer.counts == {"/ns/sample": 3}

    with open(path, "rb") as f:
        reader = make_reader(f, decoder_factories=[DecoderFactory()])
        header, summary = reader.get_header(), reader.get_summary()
        decoded = list(reader.iter_decoded_messages())
        metadata = {m.name: m.metadata for m in reader.iter_metadata()}
    assert header.profile == "ros2"
    assert metadata == {"rosbag2": {"ROS_DISTRO": "jazzy"}}
    (schema,) = summary.schemas.values()
    assert (schema.name, schema.encoding) == ("demo_msgs/msg/Sample", "ros2msg")
    assert schema.data.decode() == message_definition("demo_msgs/msg/Sample", [prefix])
    (ch,) = summary.channels.values()
    assert (ch.topic, ch.message_encoding) == ("/ns/sample", "cdr")
    assert ch.metadata == {"offered_qos_profiles": "- qos: x\n", "topic_type_hash": "RIHS01_ab"}
    assert summary.statistics.channel_message_counts == {ch.id: 3}
    for k, (_, _, message, msg) in enumerate(decoded):
        assert (message.log_time, message.publish_time, message.sequence) == (10 + k, k * 10**9 + 5 * 10**8, k + 1)
        assert (msg.stamp.sec, msg.stamp.nanosec, msg.part.name, msg.part.x) == (k, 500_000_000, f"p{k}", 1.5 * k)
        assert list(msg.v) == [k, -k]
    with open(path, "rb") as f:  # every record and CRC, front to back, as `mcap doctor` reads it
        records = list(NonSeekingReader(f, validate_crcs=True).iter_messages())
    assert len(records) == 3


def test_unknown_topic_type_is_refused(prefix, tmp_path):
    with McapWriter(tmp_path / "a.mcap", ["demo_msgs/msg/Part"], prefixes=[prefix]) as writer:
        with pytest.raises(KeyError, match="demo_msgs/msg/Sample is not among"):
            writer.add_topic("/x", "demo_msgs/msg/Sample")


def test_bad_output_paths_are_refused_before_anything_is_written(prefix, tmp_path):
    with pytest.raises(RecordingPathError, match=f"directory {tmp_path / 'missing'} does not exist"):
        check_output_path(tmp_path / "missing" / "run.mcap")
    with pytest.raises(RecordingPathError, match="is a directory"):
        check_output_path(tmp_path)
    with pytest.raises(MessageDefinitionError):  # a type without .msg: refused before the file opens
        McapWriter(tmp_path / "never.mcap", ["demo_msgs/msg/Nope"], prefixes=[prefix])
    assert not (tmp_path / "never.mcap").exists() and not (tmp_path / "missing").exists()
