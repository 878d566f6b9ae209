"""A mission recorded as a ROS 2 bag (MCAP storage), written with ``rosbags``.

The bag opens in Foxglove and in ``ros2 bag`` (Jazzy). Topics and frames follow DESIGN.md §4:

| topic | type | frame |
| --- | --- | --- |
| ``/odom`` | nav_msgs/Odometry | odom -> base_link (wheel odometry) |
| ``/cmd_vel`` | geometry_msgs/TwistStamped | base_link |
| ``/camera/color/image_raw/compressed`` | sensor_msgs/CompressedImage (JPEG) | camera_color_optical_frame |
| ``/trolleybot/trolleys`` | geometry_msgs/PoseArray (confirmed tracks) | odom |
| ``/trolleybot/mission/event`` | std_msgs/String (JSON of each transition) | - |
| ``/sim/ground_truth/base_link`` | geometry_msgs/PoseStamped (twin ground truth, for analysis) | map |

Camera frames are recorded at ``image_every``-th frame to keep the bag small.
"""

from __future__ import annotations

import json
import math
import shutil
from pathlib import Path

import cv2
import numpy as np

from trolleybot.frames import Pose2


class BagError(RuntimeError):
    """The bag could not be written (the message names the path and the cause)."""


def _stamp(ts, t: float):
    sec = int(math.floor(t))
    return ts.types["builtin_interfaces/msg/Time"](sec=sec, nanosec=int(round((t - sec) * 1e9)) % 1_000_000_000)


class MissionBag:
    """Writes the mission's topics to ``path`` (a bag folder; replaced if it exists)."""

    TOPICS = {
        "/odom": "nav_msgs/msg/Odometry",
        "/cmd_vel": "geometry_msgs/msg/TwistStamped",
        "/camera/color/image_raw/compressed": "sensor_msgs/msg/CompressedImage",
        "/trolleybot/trolleys": "geometry_msgs/msg/PoseArray",
        "/trolleybot/mission/event": "std_msgs/msg/String",
        "/sim/ground_truth/base_link": "geometry_msgs/msg/PoseStamped",
    }

    def __init__(self, path: Path, image_every: int = 2, jpeg_quality: int = 80) -> None:
        try:
            from rosbags.rosbag2 import StoragePlugin, Writer
            from rosbags.typesys import Stores, get_typestore
        except ImportError as e:  # a dependency of the package: a broken install
            raise BagError(f"rosbags is not importable ({e}); reinstall trolleybot") from e
        self.path = Path(path)
        if self.path.exists():
            shutil.rmtree(self.path)
        self.ts = get_typestore(Stores.ROS2_JAZZY)
        self.image_every = max(1, image_every)
        self.jpeg_quality = jpeg_quality
        self._frames = 0
        try:
            self.writer = Writer(self.path, version=9, storage_plugin=StoragePlugin.MCAP)
            self.writer.open()
        except Exception as e:  # noqa: BLE001 - name the path whatever went wrong
            raise BagError(f"cannot open the bag {self.path}: {e}") from e
        self.conn = {topic: self.writer.add_connection(topic, msgtype, typestore=self.ts) for topic, msgtype in self.TOPICS.items()}

    def close(self) -> None:
        self.writer.close()

    def __enter__(self) -> MissionBag:
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    def _write(self, topic: str, t: float, msg) -> None:
        self.writer.write(self.conn[topic], int(round(t * 1e9)), self.ts.serialize_cdr(msg, self.TOPICS[topic]))

    def _header(self, t: float, frame: str):
        return self.ts.types["std_msgs/msg/Header"](stamp=_stamp(self.ts, t), frame_id=frame)

    def _pose(self, p: Pose2):
        T = self.ts.types
        return T["geometry_msgs/msg/Pose"](
            position=T["geometry_msgs/msg/Point"](x=p.x, y=p.y, z=0.0),
            orientation=T["geometry_msgs/msg/Quaternion"](x=0.0, y=0.0, z=math.sin(p.yaw / 2), w=math.cos(p.yaw / 2)),
        )

    def _twist(self, v: float, omega: float):
        T = self.ts.types
        return T["geometry_msgs/msg/Twist"](linear=T["geometry_msgs/msg/Vector3"](x=v, y=0.0, z=0.0), angular=T["geometry_msgs/msg/Vector3"](x=0.0, y=0.0, z=omega))

    def odom(self, t: float, pose: Pose2, twist: tuple[float, float]) -> None:
        T = self.ts.types
        msg = T["nav_msgs/msg/Odometry"](
            header=self._header(t, "odom"),
            child_frame_id="base_link",
            pose=T["geometry_msgs/msg/PoseWithCovariance"](pose=self._pose(pose), covariance=np.zeros(36)),
            twist=T["geometry_msgs/msg/TwistWithCovariance"](twist=self._twist(*twist), covariance=np.zeros(36)),
        )
        self._write("/odom", t, msg)

    def cmd_vel(self, t: float, v: float, omega: float) -> None:
        self._write("/cmd_vel", t, self.ts.types["geometry_msgs/msg/TwistStamped"](header=self._header(t, "base_link"), twist=self._twist(v, omega)))

    def image(self, t: float, rgb: np.ndarray) -> None:
        self._frames += 1
        if (self._frames - 1) % self.image_every:
            return
        ok, jpg = cv2.imencode(".jpg", cv2.cvtColor(rgb, cv2.COLOR_RGB2BGR), [cv2.IMWRITE_JPEG_QUALITY, self.jpeg_quality])
        if not ok:
            raise BagError(f"JPEG encoding failed for the frame at t={t:.2f} s")
        msg = self.ts.types["sensor_msgs/msg/CompressedImage"](header=self._header(t, "camera_color_optical_frame"), format="jpeg", data=jpg.reshape(-1))
        self._write("/camera/color/image_raw/compressed", t, msg)

    def trolleys(self, t: float, poses: list[Pose2]) -> None:
        msg = self.ts.types["geometry_msgs/msg/PoseArray"](header=self._header(t, "odom"), poses=[self._pose(p) for p in poses])
        self._write("/trolleybot/trolleys", t, msg)

    def event(self, t: float, record: dict) -> None:
        self._write("/trolleybot/mission/event", t, self.ts.types["std_msgs/msg/String"](data=json.dumps(record)))

    def ground_truth(self, t: float, pose: Pose2) -> None:
        self._write("/sim/ground_truth/base_link", t, self.ts.types["geometry_msgs/msg/PoseStamped"](header=self._header(t, "map"), pose=self._pose(pose)))
