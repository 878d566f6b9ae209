"""A minimal Foxglove WebSocket client for the live-view tests (``websockets``' sync client)."""

from __future__ import annotations

import json
import struct
import time

SUBPROTOCOLS = ["foxglove.sdk.v1", "foxglove.websocket.v1"]


def connect(url: str):
    from websockets.sync.client import connect as ws_connect

    return ws_connect(url, subprotocols=SUBPROTOCOLS, open_timeout=10, max_size=None)


def advertised(ws, topics, timeout_s: float = 10.0) -> dict[str, dict]:
    """The channels advertised until every topic in ``topics`` is (or the timeout): topic -> channel."""
    channels: dict[str, dict] = {}
    deadline = time.monotonic() + timeout_s
    while not set(topics) <= set(channels) and time.monotonic() < deadline:
        try:
            m = ws.recv(timeout=0.2)
        except TimeoutError:
            continue
        if isinstance(m, str):
            op = json.loads(m)
            if op.get("op") == "advertise":
                channels.update({c["topic"]: c for c in op["channels"]})
    return channels


def subscribe(ws, channel_ids: list[int]) -> dict[int, int]:
    """Subscribe to ``channel_ids``; returns subscription id -> channel id."""
    subs = {k: cid for k, cid in enumerate(channel_ids, start=1)}
    ws.send(json.dumps({"op": "subscribe", "subscriptions": [{"id": k, "channelId": cid} for k, cid in subs.items()]}))
    return subs


def messages(ws, until: float, want: set[int] | None = None) -> dict[int, list[bytes]]:
    """Message payloads per subscription id until ``until`` (monotonic s), or until every
    subscription in ``want`` has one."""
    got: dict[int, list[bytes]] = {}
    while time.monotonic() < until and not (want is not None and want <= set(got)):
        try:
            m = ws.recv(timeout=0.2)
        except TimeoutError:
            continue
        if isinstance(m, bytes) and m[0] == 0x01:  # message data: opcode, subscription id, log time, payload
            sub, _log_time = struct.unpack_from("<IQ", m, 1)
            got.setdefault(sub, []).append(m[13:])
    return got
