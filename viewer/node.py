"""The ROS graph, live in Foxglove: a node that relays topics to foxglove-sdk's WebSocket server.

``trolleybot ros launch --live`` starts it beside the other nodes (alone:
``python -m trolleybot.viewer.node --ros-args -p port:=8765``); then, in Foxglove, "Open
connection", ``ws://127.0.0.1:8765``. Every topic of the graph whose type has a definition
(:mod:`trolleybot.viewer.definitions`) is advertised as it appears, with its ``ros2msg`` schema,
and relayed as the CDR bytes DDS carried: nothing is decoded and encoded again, so a camera frame
costs one copy, and Foxglove's ROS panels (Image, 3D with TF, markers and paths, Raw Messages)
work as they do on a bag. What the graph has, the view has: ``camera/color/image_raw``, ``/tf``
and ``/tf_static`` (map -> odom -> base_link -> camera), ``trolleybot/mission/markers`` (tracked
trolleys and their rear planes), ``trolleybot/mission/plan``, ``trolleybot/mission/obstacles``,
``trolleybot/mission/state``, and so on. Needs the ``live`` extra.
"""

from __future__ import annotations

import importlib
import threading
import time
from collections import deque

from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy

from trolleybot.node import spin
from trolleybot.viewer.definitions import MessageDefinitions, SchemaError


def subscriber_qos(publishers) -> QoSProfile:
    """A QoS that matches every publisher in ``publishers`` (rclpy ``TopicEndpointInfo``).

    Best effort if any publisher is (a reliable reader matches no best-effort writer); transient
    local only if all are (so ``/tf_static`` and the latched mission state reach a late viewer).
    """
    profiles = [p.qos_profile for p in publishers]
    best_effort = any(q.reliability == ReliabilityPolicy.BEST_EFFORT for q in profiles)
    latched = bool(profiles) and all(q.durability == DurabilityPolicy.TRANSIENT_LOCAL for q in profiles)
    return QoSProfile(
        depth=max(10, *(q.depth for q in profiles)) if latched else 10,
        reliability=ReliabilityPolicy.BEST_EFFORT if best_effort else ReliabilityPolicy.RELIABLE,
        durability=DurabilityPolicy.TRANSIENT_LOCAL if latched else DurabilityPolicy.VOLATILE,
    )


def message_class(type_name: str):
    """The rclpy message class of ``pkg/msg/Name``."""
    pkg, _, name = type_name.split("/")
    return getattr(importlib.import_module(f"{pkg}.msg"), name)


def _listener(on_subscribe):
    from foxglove.websocket import ServerListener

    class Listener(ServerListener):
        def on_subscribe(self, client, channel) -> None:
            on_subscribe(channel.topic)

    return Listener()


class LiveView(Node):
    """Relays the graph's topics to Foxglove clients; looks for new ones every discovery period.

    A latched topic (every publisher transient local: ``/tf_static``, the mission state) is
    replayed to each client as it subscribes, as DDS replays it to a late reader: a viewer that
    connects mid-mission still places the camera and sees the current state.
    """

    def __init__(self, **node_kwargs) -> None:
        super().__init__("live_view", **node_kwargs)  # node_kwargs: rclpy Node's, parameter_overrides say
        self.declare_parameter("host", "127.0.0.1")
        self.declare_parameter("port", 8765)  # 0: any free port (logged)
        self.declare_parameter("topics", [""])  # the topics to relay; [""]: every topic in the graph
        self.declare_parameter("discovery_period_s", 1.0)  # how often the graph is looked at, s
        try:
            import foxglove
        except ImportError as e:
            raise RuntimeError(f"the live view needs foxglove-sdk: pip install 'trolleybot[live]' ({e})") from e
        self.fox = foxglove.Context()  # not self.context: rclpy Node has that property
        host, port = str(self.get_parameter("host").value), int(self.get_parameter("port").value)
        try:
            self.server = foxglove.start_server(name="trolleybot", host=host, port=port, context=self.fox, server_listener=_listener(self._replay))
        except Exception as e:  # noqa: BLE001 - the SDK raises its own error types for a bind failure
            raise RuntimeError(f"cannot serve the live view on {host}:{port}: {e}") from e
        self.port = self.server.port
        self.wanted = {t for t in self.get_parameter("topics").value if t}
        self.definitions = MessageDefinitions()
        self.relayed: dict[str, str] = {}  # topic -> message type
        self._skipped: set[tuple[str, str]] = set()
        self._keep = []  # subscriptions live as long as the node
        self._channels = {}
        self._latched: dict[str, deque] = {}  # topic -> its last messages, as its writers keep them
        self._lock = threading.Lock()
        self.get_logger().info(f"Foxglove live view on ws://{host}:{self.port}: {', '.join(sorted(self.wanted)) or 'every topic'}")
        self.discover()
        self.create_timer(float(self.get_parameter("discovery_period_s").value), self.discover)

    def discover(self) -> None:
        """Advertise and subscribe to the topics with a publisher that have appeared since the last look."""
        from foxglove import Channel, Schema

        for topic, types in self.get_topic_names_and_types():
            if topic in self.relayed or (self.wanted and topic not in self.wanted) or len(types) != 1 or (topic, types[0]) in self._skipped:
                continue
            publishers = self.get_publishers_info_by_topic(topic)
            if not publishers:
                continue
            try:
                text = self.definitions.schema(types[0])
                cls = message_class(types[0])
            except (SchemaError, ImportError, AttributeError) as e:
                self._skipped.add((topic, types[0]))
                self.get_logger().warning(f"not relaying {topic}: {e}")
                continue
            qos = subscriber_qos(publishers)
            channel = Channel(topic, schema=Schema(name=types[0], encoding="ros2msg", data=text.encode()), message_encoding="cdr", context=self.fox)
            with self._lock:
                self._channels[topic] = channel
                if qos.durability == DurabilityPolicy.TRANSIENT_LOCAL:
                    self._latched[topic] = deque(maxlen=qos.depth)
            sub = self.create_subscription(cls, topic, lambda data, topic=topic: self._relay(topic, data), qos, raw=True)
            self._keep.append(sub)
            self.relayed[topic] = types[0]

    def _relay(self, topic: str, data: bytes) -> None:
        with self._lock:
            if topic in self._latched:
                self._latched[topic].append(data)
        self._channels[topic].log(data, log_time=time.time_ns())

    def _replay(self, topic: str) -> None:
        """A client subscribed to ``topic``: send a latched topic's kept messages again."""
        with self._lock:
            kept = list(self._latched.get(topic, ()))
            channel = self._channels.get(topic)
        for data in kept:
            channel.log(data, log_time=time.time_ns())

    def destroy_node(self) -> None:
        self.server.stop()
        super().destroy_node()


def main(args=None) -> None:
    spin(LiveView, args)


if __name__ == "__main__":
    main()
