"""An emulated QTM real-time server (little-endian port protocol) on loopback, asyncio.

Speaks what qtm-rt 3.1.0 sends and parses (qtm_rt/protocol.py, packet.py): the welcome
command, `version`, `getparameters 3d|6d` (XML with labels / body names in stream order),
`streamframes <allframes|frequency:n> <3d|6d>` (no reply: QTM just starts sending data, and
qtm_rt resolves the command on the first data packet) and `streamframes stop`. Frames come from
a script, so tests choose marker positions, NaN dropouts and server-side disconnects.

Test-only: the nodes never import this.
"""

from __future__ import annotations

import asyncio
import contextlib
import math
import struct
from collections.abc import Callable, Sequence

HEADER = struct.Struct("<II")
TYPE_ERROR, TYPE_COMMAND, TYPE_XML, TYPE_DATA = 0, 1, 2, 3
COMPONENT_3D, COMPONENT_6D = 1, 5
NAN3 = (math.nan, math.nan, math.nan)
IDENTITY = (1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0)

Position = tuple[float, float, float] | None
FrameScript = Callable[[int], dict[str, Position]]
"""Frame number -> position [mm] per name; a missing name or None is an untracked marker."""


def frame_packet(
    frame: int, timestamp_us: int, names: Sequence[str], positions: dict[str, Position],
    components: Sequence[str],
) -> bytes:  # fmt: skip
    """A data packet with the requested 3D and/or 6D components."""
    parts = []
    for component in components:
        points = [positions.get(name) or NAN3 for name in names]
        if component == "3d":
            body = struct.pack("<IHH", len(names), 0, 0)
            body += b"".join(struct.pack("<3f", *p) for p in points)
            kind = COMPONENT_3D
        else:
            body = struct.pack("<IHH", len(names), 0, 0)
            for p in points:
                rotation = (math.nan,) * 9 if math.isnan(p[0]) else IDENTITY
                body += struct.pack("<3f9f", *p, *rotation)
            kind = COMPONENT_6D
        parts.append(HEADER.pack(HEADER.size + len(body), kind) + body)
    payload = struct.pack("<qII", timestamp_us, frame, len(parts)) + b"".join(parts)
    return HEADER.pack(HEADER.size + len(payload), TYPE_DATA) + payload


def parameters_xml(names: Sequence[str], sections: Sequence[str], version: str) -> str:
    """The getparameters answer for the 3D labels and/or 6DOF bodies."""
    tag = "QTM_Parameters_Ver_" + version
    body = ""
    if "3d" in sections or "all" in sections:
        labels = "".join(f"<Label><Name>{n}</Name><RGBColor>16711680</RGBColor></Label>" for n in names)
        body += f"<The_3D><AxisUpwards>+Z</AxisUpwards><Labels>{len(names)}</Labels>{labels}</The_3D>"
    if "6d" in sections or "all" in sections:
        bodies = "".join(f'<Body><Name>{n}</Name><Color R="255" G="0" B="0"/><Points/></Body>' for n in names)
        body += f"<The_6D><Bodies>{len(names)}</Bodies>{bodies}</The_6D>"
    return f'<?xml version="1.0"?><{tag}>{body}</{tag}>'


class QtmServer:
    """Serves scripted frames; `disconnects` lists, per connection, after how many frames the
    server drops it (None or a missing entry: never)."""

    def __init__(
        self,
        names: Sequence[str],
        script: FrameScript,
        *,
        capture_rate_hz: float = 200.0,
        disconnects: Sequence[int | None] = (),
    ) -> None:
        """Nothing listens before `start`."""
        self.names = list(names)
        self.script = script
        self.capture_rate_hz = capture_rate_hz
        self.disconnects = list(disconnects)
        self.commands: list[str] = []
        self.connections = 0
        self.frames_sent = 0
        self._server: asyncio.Server | None = None
        self._tasks: set[asyncio.Task] = set()
        self._writers: set[asyncio.StreamWriter] = set()

    @property
    def port(self) -> int:
        """The port the server listens on (chosen by the OS unless given to `start`)."""
        assert self._server is not None
        return self._server.sockets[0].getsockname()[1]

    async def start(self, port: int = 0) -> QtmServer:
        """Listen on 127.0.0.1."""
        self._server = await asyncio.start_server(self._client, "127.0.0.1", port)
        return self

    async def stop(self) -> None:
        """Close the listener and every connection."""
        for task in list(self._tasks):
            task.cancel()
        for writer in list(self._writers):
            writer.close()
        if self._server is not None:
            self._server.close()
            await self._server.wait_closed()

    async def _client(self, reader: asyncio.StreamReader, writer: asyncio.StreamWriter) -> None:
        self._writers.add(writer)
        index = self.connections
        self.connections += 1
        drop_after = self.disconnects[index] if index < len(self.disconnects) else None
        stream: asyncio.Task | None = None
        self._send(writer, TYPE_COMMAND, "QTM RT Interface connected")
        version = "1.25"
        try:
            while True:
                size, kind = HEADER.unpack(await reader.readexactly(HEADER.size))
                text = (await reader.readexactly(size - HEADER.size)).rstrip(b"\0").decode()
                self.commands.append(text)
                words = text.split()
                if kind != TYPE_COMMAND or not words:
                    self._send(writer, TYPE_ERROR, "Parse error")
                elif words[0].lower() == "version" and len(words) == 2:
                    version = words[1]
                    self._send(writer, TYPE_COMMAND, f"Version set to {version}")
                elif words[0].lower() == "getparameters":
                    xml = parameters_xml(self.names, [w.lower() for w in words[1:]], version)
                    self._send(writer, TYPE_XML, xml)
                elif words[0].lower() == "streamframes" and words[1:] == ["stop"]:
                    if stream is not None:
                        stream.cancel()
                elif words[0].lower() == "streamframes" and len(words) >= 3:
                    rate = self.capture_rate_hz
                    if words[1].lower().startswith("frequency:"):
                        rate = min(rate, float(words[1].split(":", 1)[1]))
                    stream = asyncio.ensure_future(
                        self._stream(writer, rate, [w.lower() for w in words[2:]], drop_after)
                    )
                    self._tasks.add(stream)
                    stream.add_done_callback(self._tasks.discard)
                else:
                    self._send(writer, TYPE_ERROR, "Parse error")
        except (asyncio.IncompleteReadError, ConnectionError, asyncio.CancelledError):
            pass
        finally:
            if stream is not None:
                stream.cancel()
            writer.close()
            self._writers.discard(writer)

    async def _stream(
        self, writer: asyncio.StreamWriter, rate: float, components: list[str],
        drop_after: int | None,
    ) -> None:  # fmt: skip
        sent = 0
        with contextlib.suppress(ConnectionError):
            while drop_after is None or sent < drop_after:
                frame = self.frames_sent
                timestamp_us = int(round(frame * 1e6 / self.capture_rate_hz))
                positions = self.script(frame)
                writer.write(frame_packet(frame, timestamp_us, self.names, positions, components))
                self.frames_sent += 1
                sent += 1
                await asyncio.sleep(1.0 / rate)
            writer.close()  # scripted server-side disconnect

    @staticmethod
    def _send(writer: asyncio.StreamWriter, kind: int, text: str) -> None:
        data = text.encode() + b"\0"
        writer.write(HEADER.pack(HEADER.size + len(data), kind) + data)
