"""Qualisys source through the real qtm-rt client against the emulated QTM server."""

import asyncio
import math

import numpy as np
import pytest
from emulators.qtm_server import QtmServer, parameters_xml

from salamander_mocap.qualisys_source import (
    PoseSample,
    QualisysConfig,
    QualisysSource,
    backoff_delay,
    girdle_indices,
    stream_rate,
)

# front girdle at (1000, 500, 30) mm, hind at (600, 200, 30) mm:
# centre (0.8, 0.35) m, axis (0.4, 0.3) m -> yaw atan2(0.3, 0.4) = 0.6435 rad
FRONT, HIND = (1000.0, 500.0, 30.0), (600.0, 200.0, 30.0)
EXPECTED = [0.8, 0.35, math.atan2(3.0, 4.0)]
NAMES = ["tail", "hind_girdle", "front_girdle"]  # stream order differs from config order


def still(_frame: int) -> dict:
    return {"front_girdle": FRONT, "hind_girdle": HIND, "tail": (0.0, 0.0, 0.0)}


def config(port: int, **kw: object) -> QualisysConfig:
    base = dict(
        host="127.0.0.1",
        port=port,
        front="front_girdle",
        hind="hind_girdle",
        backoff_initial_s=0.02,
        backoff_max_s=0.1,
        timeout_s=1.0,
        stall_timeout_s=1.0,
    )
    base.update(kw)
    return QualisysConfig(**base)


async def collect(server: QtmServer, cfg: QualisysConfig, count: int, limit: float = 3.0):
    samples: list[PoseSample] = []
    source = QualisysSource(cfg, samples.append, clock=lambda: 123.0)

    async def until_enough() -> None:
        while len(samples) < count:
            await asyncio.sleep(0.005)
        source.stop()

    await asyncio.wait_for(asyncio.gather(source.run(), until_enough()), limit)
    return samples, source


def test_pure_helpers() -> None:
    assert stream_rate(0) == "allframes" and stream_rate(50) == "frequency:50"
    assert [backoff_delay(a, 0.5, 3.0) for a in range(4)] == [0.5, 1.0, 2.0, 3.0]
    xml = parameters_xml(NAMES, ["6d"], "1.25")
    assert girdle_indices(xml, config(0, use_6d=True)) == (2, 1)
    with pytest.raises(LookupError, match="front_girdle"):
        girdle_indices(parameters_xml(["a", "hind_girdle"], ["3d"], "1.25"), config(0))


@pytest.mark.parametrize("use_6d", [False, True])
def test_pose_from_markers(use_6d: bool) -> None:
    async def main() -> tuple:
        server = await QtmServer(NAMES, still).start()
        try:
            return await collect(server, config(server.port, use_6d=use_6d), 3), server
        finally:
            await server.stop()

    (samples, source), server = asyncio.run(main())
    assert samples[0].pose == pytest.approx(EXPECTED, abs=1e-6)
    # camera time: frame n at 200 Hz -> n * 5 ms; receive time from the injected clock
    assert samples[1].camera_time_s == pytest.approx(samples[1].frame_number / 200.0)
    assert samples[0].receive_time_s == 123.0
    assert source.dropped == 0
    component = "6d" if use_6d else "3d"
    assert f"getparameters {component}" in server.commands
    assert f"streamframes allframes {component}" in server.commands


def test_nan_frames_counted_not_published() -> None:
    def script(frame: int) -> dict:
        positions = still(frame)
        if frame % 2 == 1:
            positions["hind_girdle"] = None  # occluded: QTM sends NaN
        return positions

    async def main() -> tuple:
        server = await QtmServer(NAMES, script).start()
        try:
            return await collect(server, config(server.port), 4)
        finally:
            await server.stop()

    samples, source = asyncio.run(main())
    assert all(s.frame_number % 2 == 0 for s in samples)
    assert all(np.all(np.isfinite(s.pose)) for s in samples)
    assert source.dropped >= 3  # frames 1, 3, 5 (and maybe 7) before the 4th good one


def test_dropped_connection_recovered() -> None:
    async def main() -> tuple:
        server = await QtmServer(NAMES, still, disconnects=[3]).start()
        try:
            return (*await collect(server, config(server.port), 6), server)
        finally:
            await server.stop()

    samples, source, server = asyncio.run(main())
    assert server.connections == 2 and source.reconnects == 1
    assert len(samples) >= 6 and samples[-1].pose == pytest.approx(EXPECTED, abs=1e-6)


def test_connect_refused_then_server_appears() -> None:
    async def main() -> tuple:
        probe = await QtmServer(NAMES, still).start()
        port = probe.port
        await probe.stop()  # nothing listens there now: qtm_rt.connect returns None

        async def late_server() -> QtmServer:
            await asyncio.sleep(0.15)
            return await QtmServer(NAMES, still).start(port)

        task = asyncio.ensure_future(late_server())
        samples, source = await collect(None, config(port), 2)
        await (await task).stop()
        return samples, source

    samples, source = asyncio.run(main())
    assert source.reconnects >= 2 and source.connects == 1
    assert samples[0].pose == pytest.approx(EXPECTED, abs=1e-6)
