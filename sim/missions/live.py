"""A twin mission, live in Foxglove: the foxglove-sdk WebSocket server, one channel per view.

``trolleybot mission --live`` serves, while the mission runs (open Foxglove, "Open connection",
``ws://127.0.0.1:8765``):

=========================  ==========================  ============================================
channel                    schema                      what
=========================  ==========================  ============================================
``/camera/image``          foxglove.RawImage rgb8      the camera frame the robot saw
``/camera/detections``     foxglove.ImageAnnotations   the network's boxes and keypoints on it
``/scene``                 foxglove.SceneUpdate        hall, pillars, benches, corral (once, and to
                                                       each new client), trolleys, people and the
                                                       robot at their true poses, the plan
``/robot/true_pose``       foxglove.PoseInFrame        the twin's ground truth (map)
``/robot/estimated_pose``  foxglove.PoseInFrame        where the executive believes it is (map)
``/mission/state``         foxglove.Log                each state change with its event and detail
``/tf``                    foxglove.FrameTransforms    map -> base_link (true) -> camera optical
=========================  ==========================  ============================================

Ground truth here is for the viewer only: the mission never reads it. Times are sim time.
Needs the ``live`` extra (``pip install 'trolleybot[live]'``).
"""

from __future__ import annotations

import math

import numpy as np

from trolleybot.frames import Pose2, quaternion_from_rotation, quaternion_from_yaw
from trolleybot.scene_layout import fixed_bodies
from trolleybot.settings import RobotConfig, SceneConfig, TrolleyConfig

CHANNELS = ("/camera/image", "/camera/detections", "/scene", "/robot/true_pose", "/robot/estimated_pose", "/mission/state", "/tf")


class LiveViewError(RuntimeError):
    """The live view cannot start: foxglove-sdk missing, or the port taken."""


def _ts(t: float):
    from foxglove.schemas import Timestamp

    sec = math.floor(t)
    return Timestamp(int(sec), int(round((t - sec) * 1e9)) % 1_000_000_000)


class LiveView:
    """Serves one mission's views to Foxglove clients.

    Parameters
    ----------
    scene, robot, trolley : what to draw (the hall from the scene's config, sizes from the configs)
    camera_optical2base : ``(4, 4)`` the camera's mounting, for the ``/tf`` tree
    port, host : where the server listens (port 0: any free port, see :attr:`port`)
    """

    def __init__(self, scene: SceneConfig, robot: RobotConfig, trolley: TrolleyConfig, camera_optical2base: np.ndarray, port: int = 8765, host: str = "127.0.0.1") -> None:
        try:
            import foxglove
            from foxglove import channels
        except ImportError as e:
            raise LiveViewError(f"the live view needs foxglove-sdk: pip install 'trolleybot[live]' ({e})") from e
        self.scene, self.robot, self.trolley = scene, robot, trolley
        self.optical2base = np.asarray(camera_optical2base, float)
        self.context = foxglove.Context()
        try:
            self.server = foxglove.start_server(name="trolleybot", host=host, port=port, context=self.context)
        except Exception as e:  # noqa: BLE001 - the SDK raises its own error types for a bind failure
            raise LiveViewError(f"cannot serve the live view on {host}:{port}: {e}") from e
        self.port = self.server.port
        c = self.context
        self.image = channels.RawImageChannel("/camera/image", context=c)
        self.detections = channels.ImageAnnotationsChannel("/camera/detections", context=c)
        self.scene_ch = channels.SceneUpdateChannel("/scene", context=c)
        self.true_pose = channels.PoseInFrameChannel("/robot/true_pose", context=c)
        self.estimated = channels.PoseInFrameChannel("/robot/estimated_pose", context=c)
        self.state = channels.LogChannel("/mission/state", context=c)
        self.tf = channels.FrameTransformsChannel("/tf", context=c)
        self._events = 0
        self._hall_t = -math.inf

    @property
    def url(self) -> str:
        return f"ws://127.0.0.1:{self.port}"

    def close(self) -> None:
        self.server.stop()

    def __enter__(self) -> LiveView:
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    # -- one control period -----------------------------------------------------------------

    def publish(self, t: float, rgb: np.ndarray | None, percept, truth, telemetry, estimated: Pose2) -> None:
        """Everything for sim time ``t`` (s): the frame (None when none was rendered) with the
        percept's detections, the twin's ``truth``, the executive's ``telemetry`` and pose."""
        from foxglove.messages import FrameTransform, FrameTransforms, Log, LogLevel, PoseInFrame, Quaternion, Vector3

        ts = _ts(t)
        stamp_ns = int(t * 1e9)
        if rgb is not None:
            self._image(ts, stamp_ns, rgb, percept)
        self.true_pose.log(PoseInFrame(timestamp=ts, frame_id="map", pose=_pose(truth.robot)), log_time=stamp_ns)
        self.estimated.log(PoseInFrame(timestamp=ts, frame_id="map", pose=_pose(estimated)), log_time=stamp_ns)
        q = quaternion_from_yaw(truth.robot.yaw)
        base = FrameTransform(
            timestamp=ts, parent_frame_id="map", child_frame_id="base_link", translation=Vector3(x=truth.robot.x, y=truth.robot.y, z=0.0), rotation=Quaternion(x=q[0], y=q[1], z=q[2], w=q[3])
        )
        qo = quaternion_from_rotation(self.optical2base[:3, :3])
        o = self.optical2base[:3, 3]
        optical = FrameTransform(
            timestamp=ts, parent_frame_id="base_link", child_frame_id="camera_color_optical_frame", translation=Vector3(x=o[0], y=o[1], z=o[2]), rotation=Quaternion(x=qo[0], y=qo[1], z=qo[2], w=qo[3])
        )
        self.tf.log(FrameTransforms(transforms=[base, optical]), log_time=stamp_ns)
        for ev in telemetry.events[self._events :]:
            level = LogLevel.Error if ev.target.value == "aborted" else LogLevel.Info
            self.state.log(Log(timestamp=_ts(ev.t), level=level, name="mission", message=f"{ev.source.value} -> {ev.target.value} {ev.event}: {ev.detail}"), log_time=stamp_ns)
        self._events = len(telemetry.events)
        self._scene(ts, stamp_ns, t, truth, telemetry)

    def _image(self, ts, stamp_ns: int, rgb: np.ndarray, percept) -> None:
        from foxglove.messages import Color, ImageAnnotations, Point2, PointsAnnotation, PointsAnnotationType, RawImage

        h, w = rgb.shape[:2]
        self.image.log(RawImage(timestamp=ts, frame_id="camera_color_optical_frame", width=w, height=h, encoding="rgb8", step=3 * w, data=np.ascontiguousarray(rgb).tobytes()), log_time=stamp_ns)
        points = []
        for det in percept.detections if percept is not None else ():
            x0, y0, x1, y1 = (float(v) for v in det.box)
            box = [Point2(x=x0, y=y0), Point2(x=x1, y=y0), Point2(x=x1, y=y1), Point2(x=x0, y=y1)]
            points.append(PointsAnnotation(timestamp=ts, type=PointsAnnotationType.LineLoop, points=box, outline_color=Color(r=1.0, g=0.55, b=0.1, a=1.0), thickness=2.0))
            kps = [Point2(x=float(u), y=float(v)) for (u, v), c in zip(det.keypoints, det.keypoint_conf, strict=True) if c > 0.5]
            if kps:
                points.append(PointsAnnotation(timestamp=ts, type=PointsAnnotationType.Points, points=kps, outline_color=Color(r=0.2, g=1.0, b=0.3, a=1.0), thickness=6.0))
        self.detections.log(ImageAnnotations(timestamp=ts, points=points), log_time=stamp_ns)

    def _scene(self, ts, stamp_ns: int, t: float, truth, telemetry) -> None:
        from foxglove.messages import Color, CubePrimitive, CylinderPrimitive, LinePrimitive, Point3, SceneEntity, SceneUpdate, Vector3

        entities = []
        if t - self._hall_t >= 1.0:  # the static hall, once a second so that a new client gets it too
            self._hall_t = t
            entities.append(self._hall_entity(ts))
        grey, blue, orange = Color(r=0.3, g=0.32, b=0.36, a=1.0), Color(r=0.2, g=0.45, b=0.9, a=0.9), Color(r=1.0, g=0.55, b=0.1, a=0.9)
        L, W = self.trolley.length_m, self.trolley.width_m
        cubes = [CubePrimitive(pose=_pose(tr.pose, 0.5), size=Vector3(x=L, y=W, z=1.0), color=orange if i == truth.held_trolley else blue) for i, tr in enumerate(truth.trolleys)]
        entities.append(SceneEntity(timestamp=ts, frame_id="map", id="trolleys", cubes=cubes))
        people = [CylinderPrimitive(pose=_pose(p, 0.85), size=Vector3(x=0.45, y=0.45, z=1.7), bottom_scale=1.0, top_scale=1.0, color=Color(r=0.85, g=0.3, b=0.3, a=0.9)) for p in truth.people]
        entities.append(SceneEntity(timestamp=ts, frame_id="map", id="people", cylinders=people))
        b = self.robot.base
        entities.append(
            SceneEntity(timestamp=ts, frame_id="map", id="robot", cubes=[CubePrimitive(pose=_pose(truth.robot, b.height_m / 2), size=Vector3(x=b.length_m, y=b.width_m, z=b.height_m), color=grey)])
        )
        plan = []
        if telemetry.trajectory is not None:
            pts = [Point3(x=float(x), y=float(y), z=0.02) for x, y, _ in telemetry.trajectory.poses[:: max(1, len(telemetry.trajectory.poses) // 300)]]
            plan.append(LinePrimitive(points=pts, thickness=0.05, color=Color(r=0.1, g=0.9, b=0.4, a=1.0)))
        entities.append(SceneEntity(timestamp=ts, frame_id="map", id="plan", lines=plan))
        self.scene_ch.log(SceneUpdate(entities=entities), log_time=stamp_ns)

    def _hall_entity(self, ts):
        from foxglove.messages import Color, CubePrimitive, CylinderPrimitive, SceneEntity, Vector3

        s = self.scene
        hx, hy = s.hall.size_m[0] / 2, s.hall.size_m[1] / 2
        wall = Color(r=0.85, g=0.86, b=0.88, a=0.35)
        colours = {"hall": wall, "pillars": wall, "benches": Color(r=0.5, g=0.4, b=0.3, a=1.0), "corral": Color(r=0.95, g=0.8, b=0.1, a=1.0)}
        cubes = [CubePrimitive(pose=_pose(Pose2(0.0, 0.0, 0.0), -0.005), size=Vector3(x=2 * hx, y=2 * hy, z=0.01), color=Color(r=0.78, g=0.76, b=0.72, a=1.0))]
        cylinders = []
        for body, height in fixed_bodies(s):
            pose, colour = _pose(Pose2(body.xy[0], body.xy[1], body.yaw), height / 2), colours[body.key.split("[")[0]]
            if body.radius is not None:
                cylinders.append(CylinderPrimitive(pose=pose, size=Vector3(x=2 * body.radius, y=2 * body.radius, z=height), bottom_scale=1.0, top_scale=1.0, color=colour))
            else:
                cubes.append(CubePrimitive(pose=pose, size=Vector3(x=2 * body.half[0], y=2 * body.half[1], z=height), color=colour))
        return SceneEntity(timestamp=ts, frame_id="map", id="hall", cubes=cubes, cylinders=cylinders)


def _pose(p: Pose2, z: float = 0.0):
    from foxglove.messages import Pose, Quaternion, Vector3

    q = quaternion_from_yaw(p.yaw)
    return Pose(position=Vector3(x=p.x, y=p.y, z=z), orientation=Quaternion(x=q[0], y=q[1], z=q[2], w=q[3]))
