"""The ROS graph's live view: a Foxglove client connects to the relay node and receives each ROS
topic as its ROS 2 schema and the CDR bytes DDS carried, latched topics replayed to it."""

from __future__ import annotations

import os
import threading
import time

import numpy as np
import pytest
import ros_domain  # tests/ros_domain.py

pytest.importorskip("foxglove", reason="the live extra: pip install 'trolleybot[live]'")
pytest.importorskip("websockets.sync.client")
rclpy = pytest.importorskip("rclpy")
pytest.importorskip("trolleybot_interfaces", reason="build the interfaces first: bash tools/build_ros_interfaces.sh")

import foxglove_client  # noqa: E402 - tests/foxglove_client.py

from trolleybot.viewer.definitions import MessageDefinitions, SchemaError  # noqa: E402

pytestmark = [pytest.mark.ros]

TOPICS = ("/camera/color/image_raw", "/tf_static", "/trolleybot/perception/trolleys", "/trolleybot/mission/state")


def test_schemas_come_from_the_type_store_and_the_installed_interfaces(tmp_path):
    defs = MessageDefinitions()
    image = defs.schema("sensor_msgs/msg/Image")
    assert image.startswith("std_msgs/Header header") and "MSG: std_msgs/Header" in image and "MSG: builtin_interfaces/Time" in image
    trolleys = defs.schema("trolleybot_interfaces/msg/TrolleyArray")
    assert "MSG: trolleybot_interfaces/Trolley" in trolleys and "MSG: geometry_msgs/PoseWithCovariance" in trolleys
    with pytest.raises(SchemaError, match="not a message type"):
        defs.schema("trolleybot_interfaces/action/CollectTrolleys")
    with pytest.raises(SchemaError, match="no share/no_such_msgs/msg under"):
        MessageDefinitions([tmp_path]).schema("no_such_msgs/msg/Thing")


def test_a_foxglove_client_receives_the_graphs_topics_as_ros_messages():
    from rclpy.executors import MultiThreadedExecutor
    from rclpy.parameter import Parameter
    from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy, qos_profile_sensor_data
    from rosbags.typesys import Stores, get_typestore
    from sensor_msgs.msg import Image
    from std_msgs.msg import String
    from tf2_msgs.msg import TFMessage
    from trolleybot_interfaces.msg import Trolley, TrolleyArray

    from trolleybot.node import TF_STATIC_QOS, tf_message, transform
    from trolleybot.viewer.node import LiveView

    os.environ["ROS_DOMAIN_ID"] = str(ros_domain.next_domain())
    rclpy.init()
    executor = MultiThreadedExecutor()
    try:
        source = rclpy.create_node("source")
        pub_image = source.create_publisher(Image, "camera/color/image_raw", qos_profile_sensor_data)  # best effort
        pub_static = source.create_publisher(TFMessage, "/tf_static", TF_STATIC_QOS)
        pub_trolleys = source.create_publisher(TrolleyArray, "trolleybot/perception/trolleys", 10)
        pub_state = source.create_publisher(String, "trolleybot/mission/state", QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.TRANSIENT_LOCAL))
        optical = np.eye(4)
        optical[:3, 3] = (0.1, 0.0, 0.57)
        pub_static.publish(tf_message(transform("base_link", "camera_color_optical_frame", optical, source.get_clock().now().to_msg())))
        pub_state.publish(String(data="search"))
        pub_state.publish(String(data="approach"))  # depth 1: only this one is kept for late readers
        view = LiveView(parameter_overrides=[Parameter("port", value=0), Parameter("discovery_period_s", value=0.2)])
        executor.add_node(source)
        executor.add_node(view)
        threading.Thread(target=executor.spin, daemon=True).start()
        with foxglove_client.connect(f"ws://127.0.0.1:{view.port}") as ws:
            channels = foxglove_client.advertised(ws, TOPICS, timeout_s=15)
            assert set(TOPICS) <= set(channels), sorted(channels)
            assert all(channels[t]["encoding"] == "cdr" and channels[t]["schemaEncoding"] == "ros2msg" for t in TOPICS)
            assert channels["/tf_static"]["schemaName"] == "tf2_msgs/msg/TFMessage"
            subs = foxglove_client.subscribe(ws, [channels[t]["id"] for t in TOPICS])
            time.sleep(0.5)  # the server takes the subscription in
            image = Image(height=480, width=640, encoding="rgb8", step=640 * 3, data=bytes(range(256)) * 3600)
            image.header.frame_id = "camera_color_optical_frame"
            trolley = Trolley(track_id=7, method=Trolley.METHOD_REAR_PLANE)
            trolley.pose.pose.position.x = 3.25
            got: dict[int, list[bytes]] = {}
            deadline = time.monotonic() + 15
            while set(got) != set(subs) and time.monotonic() < deadline:
                pub_image.publish(image)
                pub_trolleys.publish(TrolleyArray(trolleys=[trolley]))
                for k, v in foxglove_client.messages(ws, time.monotonic() + 0.3).items():
                    got.setdefault(k, []).extend(v)
        by_topic = {TOPICS[k - 1]: v for k, v in got.items()}
        assert set(by_topic) == set(TOPICS), f"nothing on {sorted(set(TOPICS) - set(by_topic))}"
        store = get_typestore(Stores.ROS2_JAZZY)
        store.register(view.definitions.store.fielddefs)  # trolleybot_interfaces, read by the relay
        frame = store.deserialize_cdr(by_topic["/camera/color/image_raw"][0], "sensor_msgs/msg/Image")
        assert (frame.width, frame.height, frame.header.frame_id) == (640, 480, "camera_color_optical_frame")
        assert bytes(frame.data) == bytes(image.data)  # the whole frame, byte for byte
        static = store.deserialize_cdr(by_topic["/tf_static"][0], "tf2_msgs/msg/TFMessage")
        assert static.transforms[0].child_frame_id == "camera_color_optical_frame" and np.isclose(static.transforms[0].transform.translation.z, 0.57)
        arr = store.deserialize_cdr(by_topic["/trolleybot/perception/trolleys"][0], "trolleybot_interfaces/msg/TrolleyArray")
        assert arr.trolleys[0].track_id == 7 and arr.trolleys[0].pose.pose.position.x == 3.25
        # published before the relay or the client existed: replayed to the client as DDS replays it
        assert [store.deserialize_cdr(m, "std_msgs/msg/String").data for m in by_topic["/trolleybot/mission/state"]] == ["approach"]
    finally:
        executor.shutdown()
        rclpy.try_shutdown()
