"""A ``Percept`` as flat records, for the ROS boundary (no ROS here).

The perception node publishes each frame's trolleys as a ``trolleybot_interfaces/TrolleyArray``
(config/ros/interfaces: pose with covariance, score, method, rear-plane outcome per trolley) and
its depth obstacles as a plain x, y, z ``sensor_msgs/PointCloud2``; the behaviour node turns
them back into a ``Percept``. The packing lives here, through numpy records of
:data:`TROLLEY_FIELDS` (:func:`trolley_fields` gives a message's plain values,
:func:`records_from_trolley_msgs` reads messages back by attribute), so it is tested without ROS
and both nodes are left to message plumbing.

The rear-plane refusal reason travels as a code into :data:`REAR_REASONS` (its numbers are
dropped); a reason outside the table arrives as ``"other"``.
"""

from __future__ import annotations

import numpy as np

from trolleybot.perception.localise import TrolleyPose
from trolleybot.perception.pipeline import Percept
from trolleybot.perception.rear_plane import FACING_AWAY, NO_DEPTH, NO_GRASP_BAR, RearPlaneResult

METHODS = ("umcp", "epnp", "rear_plane", "rear_plane_cue")  # the last: ``Percept.cue_fit``, sent as the last trolley
# refusal reasons of ``refine_rear_plane``, told apart by a phrase of each: (phrase, what arrives)
_REASONS = (
    ("beyond", "the trolley is beyond the rear-plane range"),
    (FACING_AWAY, FACING_AWAY),
    ("behind the camera", "the panel is behind the camera"),
    ("valid depth pixels", "too few valid depth pixels on the predicted panel"),
    ("no vertical plane", "no vertical plane among the depth points"),
    ("inlier ratio", "inlier ratio too low"),
    ("keypoint yaw", "plane yaw differs from the keypoint yaw"),
    ("valid depth in the detection", NO_DEPTH),
    ("depth puts the trolley", "depth disagrees with the image about the trolley's range"),
    (NO_GRASP_BAR, NO_GRASP_BAR),
)
REAR_REASONS = ("",) + tuple(r for _, r in _REASONS) + ("other",)

TROLLEY_FIELDS = np.dtype(
    [
        ("x", "<f4"),  # first three as x, y, z so viewers place the points: z carries the yaw
        ("y", "<f4"),
        ("yaw", "<f4"),
        ("cov_xx", "<f4"),
        ("cov_xy", "<f4"),
        ("cov_yy", "<f4"),
        ("cov_xyaw", "<f4"),
        ("cov_yyaw", "<f4"),
        ("cov_yawyaw", "<f4"),
        ("score", "<f4"),
        ("method", "<f4"),
        ("keypoints_used", "<f4"),
        ("rear_tried", "<f4"),
        ("rear_used", "<f4"),
        ("rear_lateral", "<f4"),
        ("rear_reason", "<f4"),
        ("rear_inlier_ratio", "<f4"),
    ]
)
OBSTACLE_FIELDS = np.dtype([("x", "<f4"), ("y", "<f4"), ("z", "<f4")])


def _reason_code(reason: str) -> int:
    if not reason:
        return 0
    return next((k for k, (phrase, _) in enumerate(_REASONS, start=1) if phrase in reason), len(REAR_REASONS) - 1)


def trolleys_to_records(percept: Percept) -> np.ndarray:
    """``(N,)`` records of :data:`TROLLEY_FIELDS`, one per pose of ``percept`` (base_link), and
    last its ``cue_fit`` if any (method ``rear_plane_cue``)."""
    poses = list(percept.poses)
    rear = [percept.rear_plane[i] if i < len(percept.rear_plane) else None for i in range(len(poses))]
    if percept.cue_fit is not None:
        poses.append(percept.cue_fit.pose)
        rear.append(percept.cue_fit)
    out = np.zeros(len(poses), TROLLEY_FIELDS)
    for i, p in enumerate(poses):
        c = p.covariance
        out[i] = (p.x_m, p.y_m, p.yaw_rad, c[0, 0], c[0, 1], c[1, 1], c[0, 2], c[1, 2], c[2, 2], p.score, METHODS.index(p.method), p.keypoints_used, 0, 0, 0, 0, 0)
        if rear[i] is not None:
            r = rear[i]
            out[i]["rear_tried"], out[i]["rear_used"], out[i]["rear_lateral"] = 1, float(r.used), float(r.lateral_from_plane)
            out[i]["rear_reason"], out[i]["rear_inlier_ratio"] = _reason_code(r.reason), r.inlier_ratio
    return out


def obstacles_to_records(percept: Percept) -> np.ndarray:
    out = np.zeros(len(percept.obstacles), OBSTACLE_FIELDS)
    if len(percept.obstacles):
        out["x"], out["y"] = percept.obstacles[:, 0], percept.obstacles[:, 1]
    return out


class WireError(ValueError):
    """Records that are not a percept (fields missing, values not finite, codes out of range)."""


def trolley_fields(record: np.void) -> dict:
    """The fields of a ``trolleybot_interfaces/Trolley`` message for one record of
    :data:`TROLLEY_FIELDS`: plain values, so the node only builds the message. ``covariance``
    is the 6x6 row-major of ``geometry_msgs/PoseWithCovariance`` (x, y, z, roll, pitch, yaw)."""
    r = record
    cov = np.zeros((6, 6))
    cov[np.ix_([0, 1, 5], [0, 1, 5])] = [[r["cov_xx"], r["cov_xy"], r["cov_xyaw"]], [r["cov_xy"], r["cov_yy"], r["cov_yyaw"]], [r["cov_xyaw"], r["cov_yyaw"], r["cov_yawyaw"]]]
    return {
        "x": float(r["x"]),
        "y": float(r["y"]),
        "yaw": float(r["yaw"]),
        "covariance": [float(v) for v in cov.ravel()],
        "score": float(r["score"]),
        "method": int(r["method"]),
        "keypoints_used": int(r["keypoints_used"]),
        "rear_tried": bool(r["rear_tried"]),
        "rear_used": bool(r["rear_used"]),
        "rear_lateral_from_plane": bool(r["rear_lateral"]),
        "rear_inlier_ratio": float(r["rear_inlier_ratio"]),
        "rear_reason": REAR_REASONS[int(r["rear_reason"])],
    }


def records_from_trolley_msgs(trolleys) -> np.ndarray:
    """``(N,)`` records of :data:`TROLLEY_FIELDS` from ``trolleybot_interfaces/Trolley`` messages
    (read by attribute: any objects of that shape). The yaw is read off the pose's quaternion
    (a rotation about z); a reason outside :data:`REAR_REASONS` arrives as ``"other"``.

    Raises ``WireError`` for a message that is not a trolley (fields missing, a covariance that
    is not 36 numbers); values are checked by :func:`percept_from_records`."""
    out = np.zeros(len(trolleys), TROLLEY_FIELDS)
    for i, m in enumerate(trolleys):
        try:
            p, q, cov = m.pose.pose.position, m.pose.pose.orientation, [float(v) for v in m.pose.covariance]
            if len(cov) != 36:
                raise WireError(f"trolley {i}: covariance holds {len(cov)} numbers, not 36")
            c = np.reshape(cov, (6, 6))
            yaw = 2.0 * np.arctan2(float(q.z), float(q.w))
            reason = m.rear_reason if m.rear_reason in REAR_REASONS else "other"
            out[i] = (p.x, p.y, np.arctan2(np.sin(yaw), np.cos(yaw)), c[0, 0], c[0, 1], c[1, 1], c[0, 5], c[1, 5], c[5, 5], m.score, m.method, m.keypoints_used,
                      m.rear_tried, m.rear_used, m.rear_lateral_from_plane, REAR_REASONS.index(reason), m.rear_inlier_ratio)  # fmt: skip
        except (AttributeError, TypeError, ValueError) as e:
            if isinstance(e, WireError):
                raise
            raise WireError(f"trolley {i} is not a trolleybot_interfaces/Trolley: {e}") from e
    return out


def _checked(records, dtype: np.dtype, what: str) -> np.ndarray:
    if not isinstance(records, np.ndarray) or records.dtype.names is None or records.ndim != 1:
        raise WireError(f"{what}: expected a 1-D array of records with fields {list(dtype.names)}, got {getattr(records, 'dtype', type(records).__name__)}")
    missing = [n for n in dtype.names if n not in records.dtype.names]
    if missing:
        raise WireError(f"{what}: records lack the fields {missing}")
    for name in dtype.names:
        col = records[name]
        if col.dtype.kind not in "fiu" or not np.all(np.isfinite(col.astype(np.float64))):
            raise WireError(f"{what}: field '{name}' holds values that are not finite numbers")
    return records


def percept_from_records(t: float, trolleys: np.ndarray | None, obstacles: np.ndarray | None) -> Percept:
    """The ``Percept`` of one frame at ``t`` s: ``trolleys`` None means the network did not run.

    Raises ``WireError`` (a ``ValueError``) for records that are not a percept: the receiving node
    logs it, counts it and skips the message."""
    if not isinstance(t, (int, float)) or not np.isfinite(t):
        raise WireError(f"percept time {t!r} is not a finite number")
    if trolleys is not None:
        trolleys = _checked(trolleys, TROLLEY_FIELDS, "trolleys")
        for name, table in (("method", METHODS), ("rear_reason", REAR_REASONS)):
            codes = trolleys[name]
            if np.any((codes < 0) | (codes >= len(table)) | (codes != np.round(codes))):
                raise WireError(f"trolleys: field '{name}' holds codes outside 0..{len(table) - 1}")
    if obstacles is not None:
        obstacles = _checked(obstacles, OBSTACLE_FIELDS, "obstacles")
    poses, rear, cue_fit = [], [], None
    for r in trolleys if trolleys is not None else ():
        cov = np.array([[r["cov_xx"], r["cov_xy"], r["cov_xyaw"]], [r["cov_xy"], r["cov_yy"], r["cov_yyaw"]], [r["cov_xyaw"], r["cov_yyaw"], r["cov_yawyaw"]]], float)
        pose = TrolleyPose(float(r["x"]), float(r["y"]), float(r["yaw"]), cov, METHODS[int(r["method"])], int(r["keypoints_used"]), float(r["score"]))
        fit = RearPlaneResult(pose, bool(r["rear_used"]), REAR_REASONS[int(r["rear_reason"])], float(r["rear_inlier_ratio"]), 0, bool(r["rear_lateral"])) if r["rear_tried"] else None
        if pose.method == "rear_plane_cue":
            if fit is None or not fit.used:
                raise WireError("trolleys: a cued panel fit (method rear_plane_cue) that is not a used rear-plane fit")
            cue_fit = fit
            continue
        poses.append(pose)
        rear.append(fit)
    pts = np.column_stack((obstacles["x"], obstacles["y"])).astype(float) if obstacles is not None and len(obstacles) else np.zeros((0, 2))
    return Percept(t, tuple(poses), (), pts, tuple(rear), trolleys is not None, cue_fit=cue_fit)
