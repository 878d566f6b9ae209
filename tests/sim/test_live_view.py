"""The live view: a Foxglove WebSocket client connects, subscribes to every channel and receives
each one from a twin frame, its detections, ground truth and the executive's telemetry."""

from __future__ import annotations

import time

import numpy as np
import pytest

pytest.importorskip("foxglove", reason="the live extra: pip install 'trolleybot[live]'")
pytest.importorskip("websockets.sync.client")

import foxglove_client  # noqa: E402 - tests/foxglove_client.py

from trolleybot.behaviour.executive import MissionExecutive  # noqa: E402
from trolleybot.frames import Pose2  # noqa: E402
from trolleybot.perception.detector import Detection  # noqa: E402
from trolleybot.perception.pipeline import Percept  # noqa: E402
from trolleybot.settings import load_mission, load_planning, load_scene  # noqa: E402
from trolleybot.sim.missions.live import CHANNELS, LiveView, LiveViewError  # noqa: E402

pytestmark = [pytest.mark.sim]


def _detection() -> Detection:
    kps = np.array([[300.0, 260.0], [340.0, 262.0], [300.0, 330.0], [340.0, 332.0], [290.0, 200.0], [350.0, 200.0]])
    return Detection(np.array([280.0, 190.0, 360.0, 340.0]), 0.9, kps, np.full(6, 0.95), np.full(360, 1 / 360), 10.0, 5.0, "observation")


def test_a_foxglove_client_receives_every_channel(twin):
    scene = load_scene("one_trolley")
    obs = twin.reset(0, scene)
    start = Pose2(scene.robot_start.xy_m[0], scene.robot_start.xy_m[1], scene.robot_start.yaw)
    ex = MissionExecutive(scene, start, twin.robot_cfg, twin.trolley_cfg, load_planning(), 1.0 / load_mission().timing.control_rate_hz)
    ex.abort(0.1, "stopped by the test")  # one state change for /mission/state
    percept = Percept(obs.t, (), (_detection(),), np.zeros((0, 2)))
    with LiveView(scene, twin.robot_cfg, twin.trolley_cfg, twin.camera_model.optical2base, port=0) as view:
        assert view.port > 0
        with foxglove_client.connect(view.url) as ws:
            channels = foxglove_client.advertised(ws, CHANNELS, timeout_s=5)
            assert set(CHANNELS) <= set(channels), sorted(channels)
            subs = foxglove_client.subscribe(ws, [channels[topic]["id"] for topic in CHANNELS])
            time.sleep(0.3)  # the server takes the subscription in
            view.publish(obs.t, obs.image.rgb, percept, twin.truth(), ex.telemetry(), ex.pose_in_map(obs.odom))
            got = foxglove_client.messages(ws, time.monotonic() + 10, want=set(subs))
    topics = {CHANNELS[k - 1] for k in got}
    assert topics == set(CHANNELS), f"nothing on {sorted(set(CHANNELS) - topics)}"
    assert channels["/camera/image"]["schemaName"] == "foxglove.RawImage"
    assert channels["/scene"]["schemaName"] == "foxglove.SceneUpdate"
    assert len(got[CHANNELS.index("/camera/image") + 1][0]) > 640 * 480 * 3  # the whole frame


def test_a_port_in_use_is_a_live_view_error(twin):
    scene = load_scene("one_trolley")
    twin.reset(0, scene)
    first = LiveView(scene, twin.robot_cfg, twin.trolley_cfg, twin.camera_model.optical2base, port=0)
    try:
        with pytest.raises(LiveViewError, match=f"cannot serve the live view on 127.0.0.1:{first.port}"):
            LiveView(scene, twin.robot_cfg, twin.trolley_cfg, twin.camera_model.optical2base, port=first.port)
    finally:
        first.close()
