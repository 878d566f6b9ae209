"""What the robot believes about the hall: trolleys, things depth sees, and where odometry stands.

``WorldModel`` holds the map given by the scene (hall, furniture, corral), the trolley tracker, the
obstacle memory of depth points the map does not explain (people, mostly), the map <- odom
correction (the start pose, moved by each accepted map match) and the trolleys delivered and
given up. The executive's tasks read it; only its percept intake and the map match write it.

Frames: ``odom`` is base_link at the start; ``map`` is the scene's. Points are ``(N, 2)`` arrays.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from trolleybot.config import ConfigError, quantity
from trolleybot.frames import Pose2
from trolleybot.perception.pipeline import Percept
from trolleybot.perception.tracker import Track, Tracker, TrackerConfig
from trolleybot.planning.footprint import held_trolley_points, points_in_box, trolley_offset_when_held
from trolleybot.planning.obstacle_memory import ObstacleMemory, ObstacleMemoryConfig
from trolleybot.planning.relocalise import RelocaliseConfig, match_scan
from trolleybot.planning.seen_through import rays_through_box
from trolleybot.planning.world import Disc, Rect, WorldMap, trolley_obstacle
from trolleybot.settings import PlanningConfig, RobotConfig, SceneConfig, TrolleyConfig


@dataclass(frozen=True)
class WorldModelConfig:
    """The ``world`` section of ``config/executive.yaml``, where each value's reason is."""

    min_score: float = quantity("", ge=0, le=1)  # detections below this do not reach the tracker
    min_track_score: float = quantity("", ge=0, le=1)  # a trolley to collect: mean detection score
    min_wall_clearance_m: float = quantity("m", ge=0)  # a trolley centre closer to the map is a false pose
    unseen_s: float = quantity("s", gt=0)  # a track in plain view, undetected this long, is dropped
    unseen_range_m: tuple[float, float] = quantity("m", ge=0)  # "plain view": range from the camera
    unseen_bearing_deg: float = quantity("deg", gt=0, le=90)  # and bearing
    # a track undetected for unseen_s is dropped at any range when depth sees through its box:
    # seen_through_min_rays rays cross it and end seen_through_beyond_m past it, and no more
    # than seen_through_max_inside of that many end inside it
    seen_through_min_rays: int = quantity("", ge=1)
    seen_through_beyond_m: float = quantity("m", ge=0)
    seen_through_max_inside: float = quantity("", ge=0)
    tracker: TrackerConfig
    trolley_inflate_m: tuple[float, float] = quantity("m", ge=0)  # tracked trolleys grow by 2 sigma within these
    map_explained_m: float = quantity("m", ge=0)  # depth points this close to map structure are the map
    body_depth_m: float = quantity("m", ge=0)  # a person's body behind the front depth sees
    memory: ObstacleMemoryConfig
    depth_cell_radius_m: float = quantity("m", gt=0)  # a remembered depth cell is a disc this wide in the planning map
    trolley_points_margin_m: float = quantity("m", ge=0)  # depth points this far around a trolley's box are the trolley's
    held_points_margin_m: float = quantity("m", ge=0)  # and around the held trolley's box
    held_track_match_m: float = quantity("m", gt=0)  # a track this close to the held trolley's spot is that trolley
    held_forget_m: float = quantity("m", ge=0)  # grasped: remembered points this close to the trolley leave with it
    max_give_ups: int = quantity("", ge=1)  # a trolley given up this often is not taken again
    give_up_match_m: float = quantity("m", gt=0)  # a trolley this close to one given up is that trolley
    scan_point_stride: int = quantity("", ge=1)  # keep every n-th depth point of a scan frame
    scan_trolley_clear_m: float = quantity("m", ge=0)  # scan points this close to a trolley are not map
    relocalise: RelocaliseConfig
    target_match_m: float = quantity("m", gt=0)  # a track this close to the target's estimate is the target
    corral_margin_m: float = quantity("m", ge=0)  # trolleys this close to the corral count as delivered
    corral_track_match_m: float = quantity("m", ge=0)  # a corral track this close to a filled slot is that trolley

    def __post_init__(self) -> None:
        for key in ("unseen_range_m", "trolley_inflate_m"):
            lo, hi = getattr(self, key)
            if lo > hi:
                raise ConfigError("the first bound must not exceed the second", key=key, value=[lo, hi])


class WorldModel:
    """The executive's belief about the world.

    Parameters
    ----------
    scene : the map (hall, furniture, corral); its trolleys and people are not read
    start : the robot's start pose in the map (map <- odom until a map match corrects it)
    robot, trolley, planning : the camera mount, the trolley's size, and the dock gap that places a
        held trolley on the robot
    """

    def __init__(self, scene: SceneConfig, start: Pose2, robot: RobotConfig, trolley: TrolleyConfig, planning: PlanningConfig, cfg: WorldModelConfig) -> None:
        self.scene, self.start, self.robot_cfg, self.trolley_cfg, self.cfg = scene, start, robot, trolley, cfg
        self.held_x_m = trolley_offset_when_held(robot, trolley, planning.dock_gap_m)  # held trolley centre ahead of base_link
        self.static_map = WorldMap(scene)
        self.tracker = Tracker(cfg.tracker)
        self.memory = ObstacleMemory(cfg.memory)
        self.delivered: list[Pose2] = []  # corral slots filled, map
        self.given_up: list[Pose2] = []  # trolleys given up, map
        self.obstacles_map = np.zeros((0, 2))  # the newest frame's depth obstacles, map
        self.obstacles_t = -math.inf
        self.last_percept_t = -math.inf
        self.relocalisations: list[dict] = []  # each map match: time, accepted, detail
        self._scan_points: list[np.ndarray] = []  # depth points of the scan under way, odom

    # -- frames -----------------------------------------------------------------------------

    def pose_in_map(self, odom: Pose2) -> Pose2:
        return self.start.compose(odom)

    def track_pose(self, track: Track) -> Pose2:
        return self.start.compose(track.pose)

    # -- intake -----------------------------------------------------------------------------

    def take_depth(self, percept: Percept, odom: Pose2, pose: Pose2, held_at: Pose2 | None, scanning: bool) -> None:
        """The frame's depth obstacles: the newest set, the memory, and the scan's points.

        ``pose`` is the robot in the map now, ``held_at`` the same while it holds a trolley
        (its points are not obstacles), else None."""
        self.last_percept_t = percept.t
        self.obstacles_map = pose.transform_points(percept.obstacles) if len(percept.obstacles) else np.zeros((0, 2))
        self.obstacles_t = percept.t
        self._remember(percept, odom, pose, held_at)
        if scanning and len(percept.obstacles):
            self._scan_points.append(odom.transform_points(percept.obstacles[:: self.cfg.scan_point_stride]))

    def _remember(self, percept: Percept, odom: Pose2, pose: Pose2, held_at: Pose2 | None) -> None:
        """Keep the frame's depth points that the map does not explain (nor the held trolley).

        Depth sees the near surface only; a person is a body ``body_depth_m`` deep behind it. Each
        point is kept with a second one that far on along its ray, so a path planned past
        someone seen face on keeps clear of their side too.
        """
        cam = self.robot_cfg.camera_mount
        base = percept.obstacles
        if len(base):
            ray = base - (cam.x_m, cam.y_m)
            ray /= np.maximum(np.hypot(ray[:, 0], ray[:, 1]), 1e-6)[:, None]
            base = np.vstack((base, base + self.cfg.body_depth_m * ray))
        pts = pose.transform_points(base) if len(base) else np.zeros((0, 2))
        keep = self.static_map.clearance(pts) > self.cfg.map_explained_m if len(pts) else np.zeros(0, bool)
        if held_at is not None and len(pts):
            keep &= ~self._held(pts, held_at)
        self.memory.add(percept.t, odom.transform_points(base[keep]) if len(pts) else pts, odom.compose(Pose2(cam.x_m, cam.y_m, 0.0)))

    def plausible(self, percept: Percept, pose: Pose2) -> list[int]:
        """Indices of the percept's trolley poses that score ``min_score`` and stand inside the
        hall, clear of walls and furniture, seen from the robot at ``pose`` (map)."""
        keep = []
        for k, p in enumerate(percept.poses):
            if p.score < self.cfg.min_score:
                continue
            xy = pose.transform_points(np.array([[p.x_m, p.y_m]]))
            if self.static_map.clearance(xy)[0] > self.cfg.min_wall_clearance_m:
                keep.append(k)
        return keep

    def track(self, t: float, percept: Percept, keep: list[int], odom: Pose2) -> None:
        """Update the tracker with the kept poses, then drop tracks that were not detected for a
        while and that the frame shows empty: in plain view (the trolley was moved, or never was
        one; a person in front of it only delays its return), or, at any range, where depth sees
        through the track's box (:meth:`_seen_through`)."""
        self.tracker.update(t, [percept.poses[k] for k in keep], odom)
        cam = self.robot_cfg.camera_mount
        lo, hi = self.cfg.unseen_range_m
        gone = []
        for tr in self.tracker.confirmed():
            if t - tr.last_t <= self.cfg.unseen_s:
                continue
            q = odom.inverse().transform_points(tr.mean[None, :2])[0] - (cam.x_m, cam.y_m)
            bearing = abs(math.degrees(math.atan2(q[1], q[0])))
            if (lo <= math.hypot(*q) <= hi and bearing <= self.cfg.unseen_bearing_deg) or self._seen_through(tr, percept, odom):
                gone.append(tr.id)
        if gone:
            self.tracker.forget(gone)

    def _seen_through(self, tr: Track, percept: Percept, odom: Pose2) -> bool:
        """Whether the frame's depth sees through the box of track ``tr``: a track left by a bad
        detection beside a trolley, near the robot (nearer than "plain view", where the network
        does not see a whole trolley) lay over the staging poses and was never dropped
        (paper_grid/dir075_d07.5_yaw210: 480 rays through it per frame, none ending in it; the
        target's own box beside it: none through, 2000 in)."""
        cam = self.robot_cfg.camera_mount
        here = odom.inverse().compose(Pose2(float(tr.mean[0]), float(tr.mean[1]), float(tr.mean[2])))
        half = (self.trolley_cfg.length_m / 2, self.trolley_cfg.width_m / 2)
        inside, through = rays_through_box(percept.obstacles, np.array([cam.x_m, cam.y_m]), np.array([here.x, here.y]), here.yaw, half, self.cfg.seen_through_beyond_m)
        return through >= self.cfg.seen_through_min_rays and inside <= self.cfg.seen_through_max_inside * through

    def forget_trolley(self, at: Pose2) -> None:
        """The trolley at ``at`` (map) leaves with the robot: its tracks and depth points go too."""
        here = self.start.inverse().compose(at)
        self.tracker.forget_near(np.array([here.x, here.y]), self.cfg.target_match_m)
        self.memory.forget_near(np.array([[here.x, here.y]]), self.cfg.held_forget_m)

    # -- trolleys ---------------------------------------------------------------------------

    def candidates(self) -> list[tuple[int, Pose2]]:
        """Confirmed tracks worth collecting: ``(track id, pose in the map)``; not in the corral,
        scored ``min_track_score``, not given up ``max_give_ups`` times."""
        out = []
        for tr in self.tracker.confirmed():
            p = self.track_pose(tr)
            if self.in_corral(p) or tr.score < self.cfg.min_track_score:
                continue
            if self.give_ups(p) >= self.cfg.max_give_ups:
                continue
            out.append((tr.id, p))
        return out

    def give_ups(self, p: Pose2) -> int:
        """How often the trolley at ``p`` (map) was given up."""
        return sum(math.hypot(p.x - g.x, p.y - g.y) < self.cfg.give_up_match_m for g in self.given_up)

    def other_trolleys(self, target_id: int | None) -> list[tuple[Track, Pose2]]:
        """Confirmed tracks other than the target's, with their poses (map), less the trolleys
        this robot left in the corral (their slot poses are known exactly: nothing to look at)."""
        out = []
        for tr in self.tracker.confirmed():
            if tr.id == target_id:
                continue
            p = self.track_pose(tr)
            if self.left_in_corral(p):
                continue
            out.append((tr, p))
        return out

    def left_in_corral(self, p: Pose2) -> bool:
        """Whether a trolley seen at ``p`` (map) is one this robot delivered to the corral."""
        return self.in_corral(p) and any(math.hypot(p.x - d.x, p.y - d.y) < self.cfg.corral_track_match_m for d in self.delivered)

    def in_corral(self, p: Pose2) -> bool:
        c = self.scene.corral
        q = Pose2(c.pose.xy_m[0], c.pose.xy_m[1], c.pose.yaw).inverse().compose(p)
        m = self.cfg.corral_margin_m
        return -m <= q.x <= c.depth_m + m and abs(q.y) <= c.width_m / 2 + m

    def target_track(self, target_id: int | None, target: Pose2 | None, newer_than: int | None = None) -> Track | None:
        """The target's track: by id (or the track it was merged into), else the confirmed track
        nearest its estimate ``target`` (map) within ``target_match_m`` among those with an id
        above ``newer_than``.

        Tracks restart (the target unseen for the tracker's ``max_age_s``, docking close in), so
        a trolley's id may change while the robot drives to it; but a track that stood beside
        the target's is another trolley however near (a row of trolleys 0.75 m apart): the
        caller passes the highest id seen while the target's own track was there."""
        near, best = None, self.cfg.target_match_m
        for tr in self.tracker.confirmed():
            if target_id is not None and (tr.id == target_id or target_id in tr.absorbed):
                return tr
            if target is not None and (newer_than is None or tr.id > newer_than):
                p = self.track_pose(tr)
                d = math.hypot(p.x - target.x, p.y - target.y)
                if d < best:
                    near, best = tr, d
        return near

    def trolley_obstacles(self, target_id: int | None, with_target: bool, held_at: Pose2 | None, clear_of: np.ndarray | None = None, clear_m: float = 0.0) -> tuple[list[Rect | Disc], list[Pose2]]:
        """Tracked and delivered trolleys as obstacles (grown by their uncertainty), and their poses.

        The target is left out unless ``with_target`` (its pose is still returned: its depth
        points are the trolley's); so is the trolley held by the robot at ``held_at``.
        ``clear_of`` (N, 2) (map) are points no trolley can cover: the robot's own footprint where
        it stands. A track's growth stops ``clear_m`` short of them (see :func:`_growth_clear_of`).
        """
        obstacles: list[Rect | Disc] = []
        rects = []
        held = held_at.compose(Pose2(self.held_x_m, 0.0, 0.0)) if held_at is not None else None
        for tr in self.tracker.confirmed():
            p = self.track_pose(tr)
            if tr.id == target_id and not with_target:
                rects.append(p)
                continue
            if held is not None and math.hypot(p.x - held.x, p.y - held.y) < self.cfg.held_track_match_m:
                continue  # the trolley in the gripper (its track may have a new id by now)
            if self.left_in_corral(p):
                continue  # one we left there: its slot pose (below) is exact, a far view of it is not
            rects.append(p)
            # a trolley is where the track says within its uncertainty: keep clear of all of it
            sigma = math.sqrt(float(np.linalg.eigvalsh(tr.covariance[:2, :2]).max()))
            grow = float(np.clip(2.0 * sigma, self.cfg.trolley_inflate_m[0], self.cfg.trolley_inflate_m[1]))
            if clear_of is not None and len(clear_of):
                grow = _growth_clear_of(p, self.trolley_cfg.length_m, self.trolley_cfg.width_m, grow, clear_of, clear_m)
            label = f"tracked trolley {tr.id} at ({p.x:.2f}, {p.y:.2f}) +- {grow:.2f} m"
            obstacles.append(Rect(p, self.trolley_cfg.length_m + 2 * grow, self.trolley_cfg.width_m + 2 * grow, label))
        for k, d in enumerate(self.delivered):
            rects.append(d)
            obstacles.append(trolley_obstacle(d, self.trolley_cfg, f"the trolley delivered to slot {k + 1}"))
        return obstacles, rects

    # -- depth points -----------------------------------------------------------------------

    def _held(self, pts: np.ndarray, robot_pose: Pose2) -> np.ndarray:
        """Mask of map points on the trolley held by the robot at ``robot_pose``."""
        return held_trolley_points(pts, robot_pose, self.held_x_m, self.trolley_cfg, self.cfg.held_points_margin_m)

    def remembered_points(self) -> np.ndarray:
        """The obstacle memory's points in the map ``(M, 2)``."""
        return self.start.transform_points(self.memory.points()) if len(self.memory) else np.zeros((0, 2))

    def unexplained(self, pts: np.ndarray, rects: list[Pose2], held_at: Pose2 | None) -> np.ndarray:
        """Depth points (map) that are neither on a trolley at ``rects`` nor on the one held at ``held_at``."""
        if not len(pts):
            return pts
        free = np.ones(len(pts), bool)
        hx, hy = self.trolley_cfg.length_m / 2 + self.cfg.trolley_points_margin_m, self.trolley_cfg.width_m / 2 + self.cfg.trolley_points_margin_m
        for p in rects:
            free &= ~points_in_box(p.inverse().transform_points(pts), -hx, hx, hy)
        if held_at is not None:
            free &= ~self._held(pts, held_at)
        return pts[free]

    def people_points(self, target_id: int | None, held_at: Pose2 | None, also: list[Pose2] = ()) -> np.ndarray:
        """The remembered depth points (map) on none of the trolleys (tracked, delivered, held,
        or at ``also``): people, mostly."""
        return self.unexplained(self.remembered_points(), self.trolley_obstacles(target_id, True, held_at)[1] + list(also), held_at)

    def planning_map(self, target_id: int | None, with_target: bool, held_at: Pose2 | None, clear_of: np.ndarray | None = None, clear_m: float = 0.0) -> WorldMap:
        """The map plus trolleys from the tracker and the remembered depth obstacles (one disc
        per memory cell); ``clear_of`` and ``clear_m`` as in :meth:`trolley_obstacles`."""
        obstacles, rects = self.trolley_obstacles(target_id, with_target, held_at, clear_of, clear_m)
        pts = self.unexplained(self.remembered_points(), rects, held_at)
        cell = self.cfg.memory.cell_m
        cells = np.unique(np.round(pts / cell).astype(int), axis=0) * cell if len(pts) else np.zeros((0, 2))
        obstacles += [Disc((float(x), float(y)), self.cfg.depth_cell_radius_m, f"depth points at ({x:.2f}, {y:.2f})") for x, y in cells]
        return WorldMap(self.scene, obstacles)

    # -- the map match ----------------------------------------------------------------------

    def start_scan(self) -> None:
        """Forget the points of any scan under way: a new turn starts."""
        self._scan_points = []

    def relocalise(self, t: float) -> Pose2 | None:
        """Match the scan's depth points (trolleys left out: they are not in the map) to the map
        and take the new map <- odom. Returns the correction that carries poses kept in the map
        over to it (identity when the match was refused), or None when there was no scan."""
        if not self._scan_points:
            return None
        pts = np.vstack(self._scan_points)
        self._scan_points = []
        movable = [self.track_pose(tr) for tr in self.tracker.tracks] + list(self.delivered)
        keep = np.ones(len(pts), bool)
        in_map = self.start.transform_points(pts)
        for p in movable:
            keep &= np.hypot(in_map[:, 0] - p.x, in_map[:, 1] - p.y) > self.cfg.scan_trolley_clear_m
        result = match_scan(self.static_map, pts[keep], self.start, self.cfg.relocalise)
        self.relocalisations.append({"t": round(t, 2), "accepted": result.accepted, "detail": result.describe()})
        fix = result.map_from_odom.compose(self.start.inverse())
        self.start = result.map_from_odom
        return fix


def _growth_clear_of(pose: Pose2, length_m: float, width_m: float, grow_m: float, points: np.ndarray, clear_m: float) -> float:
    """The largest growth (m), at most ``grow_m``, of the trolley box at ``pose`` that stays more
    than ``clear_m`` from ``points`` (N, 2), all in the map.

    The growth stands for where the trolley may be, not where it is; the robot standing at
    ``points`` untouched says it is not there. Without this cut a start inside only the grown part
    of a box (the robot beside a trolley whose estimate is loose, ``+- 0.45 m`` at most) left every
    plan "start occupied". Where the points come within ``clear_m`` of the box itself, no growth
    clears them and the full one is kept: the estimate is off, and the robot steps away
    (``behaviour/tasks/wait.py``).
    """

    def clears(g: float) -> bool:
        return bool(Rect(pose, length_m + 2 * g, width_m + 2 * g).distance(points).min() > clear_m)

    if clears(grow_m) or not clears(0.0):
        return grow_m
    lo, hi = 0.0, grow_m  # clears(lo), not clears(hi)
    for _ in range(12):  # to grow_m / 4096: well under a millimetre
        mid = (lo + hi) / 2
        lo, hi = (mid, hi) if clears(mid) else (lo, mid)
    return lo
