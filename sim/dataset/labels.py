"""Keypoint labels from a render: pixels and per-keypoint visibility of each trolley."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from trolleybot.camera_model import PinholeCamera
from trolleybot.frames import transform_points
from trolleybot.sim.twin.camera import RenderTruth
from trolleybot.sim.twin.trolley import TrolleyTruth

# COCO keypoint visibility: 0 not labelled (here: out of frame), 1 labelled but hidden, 2 visible.
OUT_OF_FRAME, OCCLUDED, VISIBLE = 0, 1, 2


@dataclass(frozen=True)
class KeypointLabels:
    """Keypoints of one trolley in one frame.

    Attributes
    ----------
    uv
        ``(6, 2)`` pixel coordinates (px), OpenCV convention; NaN behind the camera.
    visibility
        ``(6,)`` int: 0 out of frame (or behind the camera), 1 occluded, 2 visible.
    occluder
        ``(6,)`` int body id seen at the keypoint's pixel where occluded (the trolley's own id
        for self-occlusion), -1 otherwise.
    depth
        ``(6,)`` depth of each keypoint along the optical axis (m).
    """

    trolley: int
    uv: np.ndarray
    visibility: np.ndarray
    occluder: np.ndarray
    depth: np.ndarray


def keypoint_labels(
    camera: PinholeCamera,
    render: RenderTruth,
    trolley: TrolleyTruth,
    tolerance_m: np.ndarray,
    window_px: int = 2,
) -> KeypointLabels:
    """Project a trolley's keypoints and decide each one's visibility from the noise-free depth.

    A keypoint in frame is visible when, somewhere within ``window_px`` of its pixel, the camera
    sees the trolley itself at a depth within ``tolerance_m[i]`` of the keypoint (see
    :meth:`TrolleyBuild.keypoint_tolerances`): its own surface there, not something in front of it, and not a
    background seen past a tube too thin to rasterise at that range. Otherwise it is occluded, by
    whatever body the centre pixel shows (the trolley itself for self-occlusion).
    """
    p = transform_points(render.world2optical, trolley.keypoints_in_world)
    uv, in_front = camera.project(p)
    in_frame = camera.in_image(uv) & in_front
    h, w = render.depth.shape
    vis = np.full(6, OUT_OF_FRAME, dtype=np.int64)
    occluder = np.full(6, -1, dtype=np.int64)
    for i in np.flatnonzero(in_frame):
        col, row = int(round(uv[i, 0])), int(round(uv[i, 1]))
        r0, r1 = max(0, row - window_px), min(h, row + window_px + 1)
        c0, c1 = max(0, col - window_px), min(w, col + window_px + 1)
        own = render.segmentation[r0:r1, c0:c1] == trolley.body
        near = np.abs(p[i, 2] - render.depth[r0:r1, c0:c1]) <= tolerance_m[i]
        if (own & near).any():
            vis[i] = VISIBLE
        else:
            vis[i] = OCCLUDED
            occluder[i] = int(render.segmentation[min(max(row, 0), h - 1), min(max(col, 0), w - 1)])
    return KeypointLabels(trolley.index, uv, vis, occluder, p[:, 2].copy())
