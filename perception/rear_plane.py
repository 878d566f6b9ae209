"""`refine_rear_plane(depth, detection, pose)`: the trolley's rear panel in the depth image
(and `refine_on_cue(depth, pose)`: the same where the trolley is expected but not detected).

At docking range the keypoint pose is good to a few centimetres; the rear panel (a flat board
across the back of the trolley, ``config/trolley.yaml``) gives distance and yaw to millimetres and
tenths of a degree. From the keypoint pose we predict where the panel is in the image, take the
depth pixels inside that region (shrunk, so pose error does not pull in the background), lift them
to base_link and fit a vertical plane with RANSAC. The plane's normal gives the yaw, its offset
the distance along the trolley's axis; the lateral position comes from the panel's visible edges
when the whole width is seen, and stays the keypoint estimate otherwise.

The refined pose is used only when the fit is good (enough points, high inlier ratio, a yaw close
to the keypoint yaw, or to the yaw the caller expects of the trolley) and the grasp bar stands
where the fit puts it; the result always says which estimate was used and why.

The grasp-bar test is what tells the panel from a panel-like face at the trolley's front: a
suitcase on the deck of a loaded trolley shows a flat vertical face about the panel's size, and a
keypoint yaw half a turn off puts the fit region on it. Below the panel, the rear has the grasp
bar a few centimetres nearer the camera than the panel's face, with open space or luggage set
back behind it; a suitcase's face goes on down, flush, to the deck. So a fit is refused when,
in the band between the bar's lower edge and the panel's lower edge, few depth points lie where
the bar's surface would be (:data:`NO_GRASP_BAR`). The test is made only when that band is in the
image and not mostly hidden by something nearer (close in, docking, it leaves the image first).

The module is over 400 lines: the fit, its passes and the tests that accept or refuse it (the
grasp bar's among them) share the trolley-frame region geometry (``_to_base``, ``_panel_uv``,
``_lift``); a module of the tests alone would have to export it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace

import cv2
import numpy as np

from trolleybot.camera_model import PinholeCamera
from trolleybot.perception.detector import Detection, ImageError
from trolleybot.perception.localise import TrolleyPose, default_trolley
from trolleybot.settings import TrolleyConfig


@dataclass(frozen=True)
class RearPlaneConfig:
    """RANSAC and acceptance settings."""

    max_range_m: float = 2.0  # beyond this depth noise and pixel footprint make the fit not worth it
    shrink_height: float = 0.2  # fraction of the panel height cut off top and bottom of the region
    widen: float = 1.3  # the region spans this times the panel width, so the fit sees its side edges
    max_points: int = 3000
    iterations: int = 150
    inlier_m: float = 0.012  # point-to-plane distance of an inlier
    min_points: int = 150
    min_inlier_ratio: float = 0.6
    max_tilt_deg: float = 12.0  # the panel is vertical: a fitted normal tilted more is not it
    max_yaw_change_deg: float = 25.0  # disagreement with the keypoint yaw beyond which we distrust a partial fit
    # a vertical plane spanning the panel's width, facing the camera, is the panel: trust it
    # over a keypoint yaw this far off (the network's yaw is off by 25-40 deg now and then)
    max_yaw_change_full_width_deg: float = 60.0
    full_width_fraction: float = 0.9  # inliers spanning at least this much of the panel width fix the lateral position
    # the panel is one face: inliers split across it by a gap wider than this, where the depth
    # shows what lies beyond the plane (or nothing), are faces side by side in one plane (a row
    # of trolleys' panels, 0.23 m apart), and the fit keeps the one with the most inliers. A gap
    # where something stands in front of the plane (a person, a post) hides the panel and
    # splits nothing; a tube in front of the panel hides ~3 cm of it.
    max_face_gap_m: float = 0.06
    occluder_m: float = 0.05  # "in front": nearer the camera than the plane by this much
    occluder_min_points: int = 20  # and at least this many depth points of the gap
    passes: int = 3  # fits, each on the region predicted from the previous fit's pose
    # the depth must agree with the image about how far the trolley is: a fitted range this far
    # from the keypoint pose's (the larger of the two bounds) is depth of something else
    max_range_gap_m: float = 0.6
    max_range_gap_fraction: float = 0.5
    converged_m: float = 0.005  # stop iterating once a pass moves the pose less than this
    # the grasp-bar test (module docstring): a band from the bar's lower edge to 1 cm under the
    # panel, this fraction of the panel's half width each side of its centre
    bar_band_half_width: float = 0.8
    bar_band_min_points: int = 40  # visible depth points in the band below which the bar is not judged
    bar_min_fraction: float = 0.15  # of the band's visible points on the bar's surface (seen from the rear: 0.4-0.6)
    seed: int = 0


@dataclass(frozen=True)
class RearPlaneResult:
    """Outcome of a refinement.

    Attributes
    ----------
    pose : the refined pose when ``used``, else the input pose
    used : whether the plane fit replaced the keypoint estimate
    reason : why not, when not used (empty when used)
    inlier_ratio : inliers / points fitted (0 when no fit)
    points : depth points fitted
    lateral_from_plane : whether the lateral position came from the panel's edges
    """

    pose: TrolleyPose
    used: bool
    reason: str
    inlier_ratio: float
    points: int
    lateral_from_plane: bool = False
    plane_pose: TrolleyPose | None = field(default=None, repr=False)  # a refused plane's own pose (internal)


def check_depth(depth: np.ndarray, camera: PinholeCamera) -> None:
    """Raise ``ImageError`` unless ``depth`` is a float ``(H, W)`` map of the camera's size."""
    if not isinstance(depth, np.ndarray) or depth.dtype.kind != "f":
        raise ImageError(f"depth must be a float array in metres, got {getattr(depth, 'dtype', type(depth).__name__)}")
    if depth.ndim != 2:
        raise ImageError(f"depth must be (H, W), got shape {depth.shape}")
    if depth.shape != (camera.height, camera.width):
        raise ImageError(f"depth is {depth.shape[1]}x{depth.shape[0]} but the camera is {camera.width}x{camera.height}")


def panel_corners(trolley: TrolleyConfig, shrink_height: float, widen: float) -> np.ndarray:
    """Corners ``(4, 3)`` in the trolley frame of the region searched for the rear face: the face's
    height less ``shrink_height`` top and bottom, ``widen`` times its width."""
    x = trolley.panel_rear_face_x_m()
    hw = trolley.panel_half_width_m * widen
    z0, z1 = trolley.panel_z_range_m
    dz = (z1 - z0) * shrink_height
    return np.array([[x, -hw, z0 + dz], [x, hw, z0 + dz], [x, hw, z1 - dz], [x, -hw, z1 - dz]])


def _to_base(pose: TrolleyPose, pts: np.ndarray) -> np.ndarray:
    c, s = math.cos(pose.yaw_rad), math.sin(pose.yaw_rad)
    out = pts.copy()
    out[:, 0] = pose.x_m + c * pts[:, 0] - s * pts[:, 1]
    out[:, 1] = pose.y_m + s * pts[:, 0] + c * pts[:, 1]
    return out


def _region_uv(pose: TrolleyPose, corners: np.ndarray, camera: PinholeCamera) -> np.ndarray | None:
    """Pixels ``(4, 2)`` of a region's ``corners (4, 3)`` (trolley frame) of a trolley at ``pose``
    (base_link); None when a corner is behind the camera."""
    base = _to_base(pose, corners)
    uv, in_front = camera.project((camera.base2optical @ np.c_[base, np.ones(4)].T).T[:, :3])
    return uv if in_front.all() else None


def _panel_uv(pose: TrolleyPose, camera: PinholeCamera, trolley: TrolleyConfig, shrink_height: float, widen: float) -> np.ndarray | None:
    """Pixels ``(4, 2)`` of the panel region's corners (``panel_corners``) of a trolley at
    ``pose`` (base_link); None when a corner is behind the camera."""
    return _region_uv(pose, panel_corners(trolley, shrink_height, widen), camera)


def _fit_plane(points: np.ndarray, cfg: RearPlaneConfig) -> tuple[np.ndarray, np.ndarray] | None:
    """RANSAC for a near-vertical plane through ``points (N, 3)``; returns its unit normal and the
    inlier mask, or None."""
    rng = np.random.default_rng(cfg.seed)
    best = None
    best_count = 0
    n_pts = len(points)
    max_nz = math.sin(math.radians(cfg.max_tilt_deg))
    for _ in range(cfg.iterations):
        a, b, c = points[rng.choice(n_pts, 3, replace=False)]
        n = np.cross(b - a, c - a)
        norm = np.linalg.norm(n)
        if norm < 1e-9:
            continue
        n = n / norm
        if abs(n[2]) > max_nz:
            continue
        inl = np.abs(points @ n - n @ a) < cfg.inlier_m
        count = int(inl.sum())
        if count > best_count:
            best_count, best = count, inl
    if best is None:
        return None
    # least squares on the inliers (smallest singular vector), then once more with the refit
    for _ in range(2):
        p = points[best]
        centroid = p.mean(0)
        _, _, vt = np.linalg.svd(p - centroid, full_matrices=False)
        n = vt[-1]
        best = np.abs((points - centroid) @ n) < cfg.inlier_m
    return n, best


FACING_AWAY = "the rear panel does not face the camera"
NO_DEPTH = "no valid depth in the detection's box"
NO_GRASP_BAR = "no grasp bar below the fitted face"  # a reason starting so says: most likely the trolley's front


def _one_face(pts: np.ndarray, inl: np.ndarray, n2: np.ndarray, d2: float, along: np.ndarray, cfg: RearPlaneConfig) -> np.ndarray:
    """The positions across the panel (m, along ``along``) of the inliers of the face with the most.

    ``pts (N, 3)`` base_link, ``inl (N,)`` the plane's inliers, ``n2`` its normal (pointing away
    from the camera) and ``d2`` its offset on the floor plane. The inliers split where they leave
    a gap wider than ``max_face_gap_m`` across the panel unless the gap's depth stands in front
    of the plane (``occluder_min_points``, most of its points, ``occluder_m`` nearer): a
    neighbour's coplanar panel beside this one is not part of it, and an object in front only
    hides some of it.
    """
    s_all = pts[:, :2] @ along
    s = np.sort(s_all[inl])
    cuts = []
    for k in np.flatnonzero(np.diff(s) > cfg.max_face_gap_m):
        in_gap = (s_all > s[k]) & (s_all < s[k + 1])
        offset = pts[in_gap, :2] @ n2 - d2  # negative: nearer the camera than the plane
        front = int(np.sum(offset < -cfg.occluder_m))
        if front < cfg.occluder_min_points or front < 0.5 * len(offset):
            cuts.append(k + 1)
    return max(np.split(s, cuts), key=len) if cuts else s


def _lift(depth: np.ndarray, rows: np.ndarray, cols: np.ndarray, camera: PinholeCamera) -> np.ndarray:
    """Points ``(N, 3)`` in base_link of the depth pixels at ``rows, cols`` (the caller picks the valid ones)."""
    z = depth[rows, cols]
    K = camera.K
    opt = np.column_stack(((cols - K[0, 2]) / K[0, 0] * z, (rows - K[1, 2]) / K[1, 1] * z, z))
    return (camera.optical2base[:3, :3] @ opt.T).T + camera.optical2base[:3, 3]


def grasp_bar_check(depth: np.ndarray, pose: TrolleyPose, camera: PinholeCamera, trolley: TrolleyConfig, cfg: RearPlaneConfig) -> str:
    """Why the grasp bar is not where a panel fit at ``pose`` (base_link) puts it; empty when it
    is there, or when the band below the panel cannot tell (out of the image, hidden, no depth).

    Depth points of the band (module docstring) are measured along the trolley's axis from the
    fitted face: the bar's surface lies ``face_x - (bar_x - tube_radius)`` nearer the camera;
    points more than 3 cm nearer still are something in front (a leg), left out.
    """
    face_x = trolley.panel_rear_face_x_m()
    bar_x, _, bar_z = trolley.grasp_feature_m
    r = trolley.tube_radius_m
    z0, z1 = bar_z - 2 * r, trolley.panel_z_range_m[0] - 0.01
    hw = cfg.bar_band_half_width * trolley.panel_half_width_m
    if z1 <= z0:
        return ""  # a build whose panel comes down over its bar: nothing to see between them
    uv = _region_uv(pose, np.array([[face_x, -hw, z0], [face_x, hw, z0], [face_x, hw, z1], [face_x, -hw, z1]]), camera)
    if uv is None or (uv < 1).any() or (uv[:, 0] > camera.width - 2).any() or (uv[:, 1] > camera.height - 2).any():
        return ""
    # the band is a few thousand pixels: fill a mask of its bounding box, not of the whole image
    corner = np.round(uv).astype(np.int32)
    lo = corner.min(0)
    mask = np.zeros(tuple(corner.max(0)[::-1] - lo[::-1] + 1), np.uint8)
    cv2.fillConvexPoly(mask, corner - lo, 1)
    rows, cols = np.nonzero(mask)
    rows, cols = rows + lo[1], cols + lo[0]
    z = depth[rows, cols]
    good = np.isfinite(z) & (z > 0.05)
    pts = _lift(depth, rows[good], cols[good], camera)
    axis = np.array([math.cos(pose.yaw_rad), math.sin(pose.yaw_rad)])
    along = (pts[:, :2] - (pose.xy + face_x * axis)) @ axis  # + into the trolley, from the face
    bar_surface = (bar_x - r) - face_x
    visible = along[along >= bar_surface - 0.03]
    if len(visible) < max(cfg.bar_band_min_points, 0.5 * len(along)):
        return ""
    on_bar = float(np.mean((visible < -cfg.inlier_m) & (visible >= bar_surface - 0.03)))
    flush = float(np.mean(np.abs(visible) <= cfg.inlier_m))
    # a face's noise spills into the bar's depths (a fifth of its points at 1.7 m): more face
    # than bar is a face
    if on_bar >= cfg.bar_min_fraction and flush < on_bar:
        return ""
    return f"{NO_GRASP_BAR} ({on_bar:.0%} of the band on the bar, {flush:.0%} flush with the face)"


def refine_rear_plane(
    depth: np.ndarray,
    detection: Detection,
    pose: TrolleyPose,
    camera: PinholeCamera,
    trolley: TrolleyConfig | None = None,
    cfg: RearPlaneConfig = RearPlaneConfig(),
    prior_yaw: float | None = None,
) -> RearPlaneResult:
    """Refine ``pose`` (base_link) on the rear panel seen in ``depth (H, W)`` metres (NaN = no return).

    The panel region comes from the pose; a keypoint pose 20-30 cm off puts it partly beside
    the panel, so the fit is repeated on the region of its own result (up to ``cfg.passes``
    times) until it moves less than ``cfg.converged_m``. The keypoint yaw stays the reference
    for the plausibility check on every pass. Depth is taken only inside the detection's box.

    ``prior_yaw`` (rad, base_link): the yaw the caller expects of this trolley, a second
    reference; the fit's yaw need agree with only one of the two. Close in, with the trolley cut
    by the image's edges, the network's yaw goes 40-50 deg off, while the executive's estimate
    of the trolley it docks to (an average of sightings from farther away) does not; a partial
    fit, the panel running out of the image, would be refused on the keypoint yaw alone.
    """
    check_depth(depth, camera)
    return _refine(depth, np.asarray(detection.box, np.float64), pose, camera, trolley or default_trolley(), cfg, flip=True, prior_yaw=prior_yaw)


def refine_on_cue(
    depth: np.ndarray,
    cue: TrolleyPose,
    camera: PinholeCamera,
    trolley: TrolleyConfig | None = None,
    cfg: RearPlaneConfig = RearPlaneConfig(),
) -> RearPlaneResult:
    """Fit the rear panel of a trolley expected at ``cue`` (base_link), with no detection.

    Docking, the camera comes so close that the trolley's handle and wheels leave the image and
    the network stops finding it, while the panel still fills the middle of the view for another
    half metre. The executive knows where its target stands (from the earlier fits); the fit is
    made on the region that pose predicts, as :func:`refine_rear_plane` makes it on a detection's,
    with the same acceptance tests (the cue's yaw is the reference). The depth searched is the
    image box of the panel region, so nothing beside the expected trolley enters the fit.
    """
    check_depth(depth, camera)
    trolley = trolley or default_trolley()
    box = panel_box(cue, camera, trolley, cfg)
    if box is None:
        return RearPlaneResult(cue, False, "the expected panel is not in the image", 0.0, 0)
    result = _refine(depth, box, cue, camera, trolley, cfg, flip=False)
    return replace(result, pose=replace(result.pose, method="rear_plane_cue")) if result.used else result


def panel_box(pose: TrolleyPose, camera: PinholeCamera, trolley: TrolleyConfig, cfg: RearPlaneConfig) -> np.ndarray | None:
    """The image box ``(4,)`` xyxy (pixels, clipped to the image) of the panel region of a trolley
    at ``pose`` (base_link): the whole panel height, ``cfg.widen`` times its width; None when a
    corner is behind the camera or the box misses the image."""
    uv = _panel_uv(pose, camera, trolley, 0.0, cfg.widen)
    if uv is None:
        return None
    x0, y0 = np.clip(uv.min(0), 0, (camera.width, camera.height))
    x1, y1 = np.clip(uv.max(0), 0, (camera.width, camera.height))
    if x1 - x0 < 1 or y1 - y0 < 1:
        return None
    return np.array([x0, y0, x1, y1], np.float64)


def _refine(depth: np.ndarray, box: np.ndarray, pose: TrolleyPose, camera: PinholeCamera, trolley: TrolleyConfig, cfg: RearPlaneConfig, flip: bool, prior_yaw: float | None = None) -> RearPlaneResult:
    """The refinement of :func:`refine_rear_plane` on depth inside ``box`` (xyxy pixels); ``flip``
    tries the half-turned yaw when the panel seems to face away; ``prior_yaw`` as there."""
    x0, y0, x1, y1 = (int(v) for v in np.round(box))
    in_box = depth[max(0, y0) : max(0, y1), max(0, x0) : max(0, x1)]
    if not np.isfinite(in_box).any():
        return RearPlaneResult(pose, False, NO_DEPTH, 0.0, 0)
    keypoint_pose = pose
    result = _refine_once(depth, box, pose, pose, camera, trolley, cfg, prior_yaw)
    if result.plane_pose is not None:
        # a plane far from the keypoint yaw, seen on a region predicted with that (wrong) yaw,
        # rarely spans the whole panel: look again where the plane says the panel is, and take
        # it only if the panel's whole width is there
        again = _refine_once(depth, box, result.plane_pose, pose, camera, trolley, cfg, prior_yaw)
        if again.used and again.lateral_from_plane:
            result = again
    if not result.used and prior_yaw is not None:
        # a keypoint yaw 40-50 deg off can put the region beside the panel, or off the image:
        # look where the expected yaw puts it
        again = _refine_once(depth, box, replace(pose, yaw_rad=prior_yaw), pose, camera, trolley, cfg, prior_yaw)
        if again.used:
            result = again
    if flip and not result.used and result.reason == FACING_AWAY:
        # the network's yaw is sometimes half a turn off (front and rear look alike from afar):
        # a panel that fits with the flipped yaw settles which side we are looking at
        flipped = replace(pose, yaw_rad=math.atan2(-math.sin(pose.yaw_rad), -math.cos(pose.yaw_rad)))
        again = _refine_once(depth, box, flipped, flipped, camera, trolley, cfg, prior_yaw)
        if not again.used:
            return result
        result, pose = again, flipped
    for _ in range(cfg.passes - 1):
        if not result.used:
            break
        again = _refine_once(depth, box, result.pose, pose, camera, trolley, cfg, prior_yaw)
        if not again.used:
            break
        moved = float(np.hypot(again.pose.x_m - result.pose.x_m, again.pose.y_m - result.pose.y_m))
        result = again
        if moved < cfg.converged_m:
            break
    if result.used:
        cam_xy = camera.optical2base[:2, 3]
        seen, expected = float(np.hypot(*(result.pose.xy - cam_xy))), float(np.hypot(*(keypoint_pose.xy - cam_xy)))
        if abs(seen - expected) > max(cfg.max_range_gap_m, cfg.max_range_gap_fraction * expected):
            return RearPlaneResult(keypoint_pose, False, f"depth puts the trolley {seen:.2f} m away but the image {expected:.2f} m", result.inlier_ratio, result.points)
    return result


def _refine_once(
    depth: np.ndarray,
    box: np.ndarray,
    pose: TrolleyPose,
    keypoint_pose: TrolleyPose,
    camera: PinholeCamera,
    trolley: TrolleyConfig,
    cfg: RearPlaneConfig,
    prior_yaw: float | None = None,
) -> RearPlaneResult:
    """One fit on the panel region that ``pose`` predicts; declines keep ``keypoint_pose``. The
    fit's yaw is checked against ``keypoint_pose``'s and ``prior_yaw`` (when given): the nearer."""

    def keep(reason: str, ratio: float = 0.0, n: int = 0) -> RearPlaneResult:
        return RearPlaneResult(keypoint_pose, False, reason, ratio, n)

    cam_xy = camera.optical2base[:2, 3]
    rng_m = float(np.hypot(*(pose.xy - cam_xy)))
    if rng_m > cfg.max_range_m:
        return keep(f"trolley at {rng_m:.2f} m, beyond {cfg.max_range_m} m")
    # the panel faces the camera only when we look at the trolley's rear
    heading = np.array([math.cos(pose.yaw_rad), math.sin(pose.yaw_rad)])
    if heading @ (pose.xy - cam_xy) <= 0.2 * rng_m:
        return keep(FACING_AWAY)
    uv = _panel_uv(pose, camera, trolley, cfg.shrink_height, cfg.widen)
    if uv is None:
        return keep("the panel is behind the camera")
    mask = np.zeros(depth.shape, np.uint8)
    cv2.fillConvexPoly(mask, np.round(uv).astype(np.int32), 1)
    x0, y0, x1, y1 = (int(v) for v in np.round(box))
    box_mask = np.zeros_like(mask)
    box_mask[max(0, y0) : max(0, y1), max(0, x0) : max(0, x1)] = 1
    rows, cols = np.nonzero(mask & box_mask)
    z = depth[rows, cols]
    good = np.isfinite(z) & (z > 0.05)
    rows, cols, z = rows[good], cols[good], z[good]
    if len(z) < cfg.min_points:
        return keep(f"only {len(z)} valid depth pixels on the predicted panel", 0.0, len(z))
    if len(z) > cfg.max_points:
        pick = np.random.default_rng(cfg.seed).choice(len(z), cfg.max_points, replace=False)
        rows, cols, z = rows[pick], cols[pick], z[pick]
    pts = _lift(depth, rows, cols, camera)
    fit = _fit_plane(pts, cfg)
    if fit is None:
        return keep("no vertical plane among the depth points", 0.0, len(pts))
    n, inl = fit
    ratio = float(inl.mean())
    if ratio < cfg.min_inlier_ratio or inl.sum() < cfg.min_points:
        return keep(f"inlier ratio {ratio:.2f} below {cfg.min_inlier_ratio}", ratio, len(pts))
    n2 = n[:2] / np.linalg.norm(n[:2])
    if n2 @ heading < 0:  # the trolley's +x points away from the face, the face normal towards it
        n2 = -n2
    d2 = float(pts[inl, :2].mean(0) @ n2)
    yaw = math.atan2(n2[1], n2[0])
    along = np.array([-n2[1], n2[0]])  # across the panel
    s = _one_face(pts, inl, n2, d2, along, cfg)
    lo, hi = np.percentile(s, [1, 99])
    width = 2 * trolley.panel_half_width_m
    # the frame's uprights stand just behind the panel's side edges, so the span may be a little wider
    full_width = bool(cfg.full_width_fraction * width <= hi - lo <= 1.3 * width)
    references = (keypoint_pose.yaw_rad,) if prior_yaw is None else (keypoint_pose.yaw_rad, prior_yaw)
    dyaw = min(math.degrees(abs(math.atan2(math.sin(yaw - ref), math.cos(yaw - ref)))) for ref in references)
    refused = None
    if dyaw > (cfg.max_yaw_change_full_width_deg if full_width else cfg.max_yaw_change_deg):
        also = "" if prior_yaw is None else " and from the expected yaw"
        refused = keep(f"plane yaw differs from the keypoint yaw{also} by {dyaw:.1f} deg", ratio, len(pts))
        if dyaw > cfg.max_yaw_change_full_width_deg:
            return refused
    face_x = trolley.panel_rear_face_x_m()
    # distance: the face lies at the plane; the origin is -face_x along the trolley's axis from it
    centre = pose.xy + (d2 - (pose.xy + face_x * n2) @ n2) * n2
    if refused is not None:
        plane = replace(pose, x_m=float(centre[0]), y_m=float(centre[1]), yaw_rad=yaw)
        return replace(refused, plane_pose=plane)
    lateral = False
    if full_width:
        centre = centre + ((lo + hi) / 2 - centre @ along) * along
        lateral = True
    else:
        # the region caught one side of the panel: an end of the inliers well inside the region
        # is a real edge, so put the next pass's region on the panel that edge implies
        c = float(centre @ along)
        reach = cfg.widen * trolley.panel_half_width_m - 0.03
        if hi < c + reach and lo <= c - reach:
            centre = centre + (hi - trolley.panel_half_width_m - c) * along
        elif lo > c - reach and hi >= c + reach:
            centre = centre + (lo + trolley.panel_half_width_m - c) * along
    cov = keypoint_pose.covariance.copy()
    sigma_n = 0.003 + 0.002 * rng_m  # metres along the normal; the fit averages thousands of points
    rot = np.column_stack((n2, along))
    pos_cov = rot @ np.diag([sigma_n**2, (0.005 if lateral else math.sqrt(keypoint_pose.covariance[:2, :2].max())) ** 2]) @ rot.T
    cov[:2, :2] = pos_cov
    cov[2, 2] = math.radians(0.3) ** 2
    refined = replace(pose, x_m=float(centre[0]), y_m=float(centre[1]), yaw_rad=yaw, covariance=cov, method="rear_plane")
    no_bar = grasp_bar_check(depth, refined, camera, trolley, cfg)
    if no_bar:
        return keep(no_bar, ratio, len(pts))
    return RearPlaneResult(refined, True, "", ratio, len(pts), lateral)
