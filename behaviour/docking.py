"""The trolley as a dock: its staging and dock poses, its rear-plane fits, docked or not, the grasp.

In the spirit of opennav_docking's ``ChargingDock`` plugin: the dock knows where the robot stands
before it docks (the staging pose), where it stands docked, how its pose is refined from sensor
fits while the robot approaches (``DockFits``: each fit carried through odometry heading drift),
when the robot counts as docked, and where the grasp bar is from there.
"""

from __future__ import annotations

import math
import re
from collections import Counter
from dataclasses import dataclass, replace

import numpy as np

from trolleybot.behaviour.dock_fits import DockFits
from trolleybot.behaviour.executive_config import ExecutiveConfig
from trolleybot.control.collision import SweepChecker, line_to
from trolleybot.frames import Pose2
from trolleybot.perception.localise import TrolleyPose
from trolleybot.perception.pipeline import Percept
from trolleybot.planning.poses import dock_pose, staging_pose
from trolleybot.planning.world_model import WorldModel
from trolleybot.settings import PlanningConfig, RobotConfig, TrolleyConfig


@dataclass(frozen=True)
class GraspReach:
    """Where the grasp bar is from the robot: ``ahead_m`` and ``across_m`` in base_link, the
    gripper's ``reach_m`` and ``lift_m`` to it, and whether the gripper can take it."""

    ahead_m: float
    across_m: float
    reach_m: float
    lift_m: float
    feasible: bool


_NUMBER = re.compile(r"[-+]?\d+(\.\d+)?")  # left out of a reason, so that frames of one kind count together


class TrolleyDock:
    """The target trolley as a dock, and what has been seen of its rear panel.

    Attributes
    ----------
    fits : rear-plane fits of the target (map), with the robot pose and odometry path length of each
    seen_t, seen_pose : the target's last detection (s, map), in refine and dock
    fit_t : when the last fit was taken (s), in refine and dock
    rear_reason : why the last detection gave no usable rear-plane fit
    outcomes : the frames' rear-plane outcomes for the target since ``start_refine``, counted by
        kind (the reasons with their numbers left out; ``fit`` for a fit taken): what a refine
        without fits reports, so that a run on a worker says why
    """

    def __init__(self, robot: RobotConfig, trolley: TrolleyConfig, planning: PlanningConfig, cfg: ExecutiveConfig, checker: SweepChecker) -> None:
        self.robot_cfg, self.trolley_cfg, self.plan_cfg, self.cfg, self.checker = robot, trolley, planning, cfg, checker
        self.fits = DockFits(cfg.dock_drift)
        self.seen_t, self.seen_pose, self.rear_reason = -math.inf, Pose2(0.0, 0.0, 0.0), ""
        self.fit_t = -math.inf
        self.outcomes: Counter[str] = Counter()

    def staging_pose(self, trolley: Pose2, distance_m: float | None = None) -> Pose2:
        """Where the robot stands before it docks to the trolley at ``trolley`` (map): its front
        ``distance_m`` behind the trolley's rear (default: planning.yaml's staging distance)."""
        cfg = self.plan_cfg if distance_m is None else replace(self.plan_cfg, staging_distance_m=distance_m)
        return staging_pose(trolley, self.robot_cfg, self.trolley_cfg, cfg)

    def dock_pose(self, trolley: Pose2) -> Pose2:
        return dock_pose(trolley, self.robot_cfg, self.trolley_cfg, self.plan_cfg)

    def start_refine(self, target: Pose2) -> None:
        """A new refine at the staging pose: no fits yet, the target as last estimated."""
        self.fits.clear()
        self.seen_t, self.seen_pose, self.rear_reason = -math.inf, target, "no fit tried"
        self.fit_t = -math.inf
        self.outcomes = Counter()

    def outcomes_text(self) -> str:
        """The counted outcomes, most frequent first ("fit x3, inlier ratio # below # x12")."""
        return ", ".join(f"{kind} x{n}" for kind, n in self.outcomes.most_common()) or "no detection of the target"

    def take_fits(self, t: float, percept: Percept, keep: list[int], pose: Pose2, target: Pose2, odometry_m: float) -> None:
        """The detection of the target among ``keep``, the one nearest ``target`` (map) within
        ``target_match_m`` (another within reach is a trolley beside it: a row stands 0.75 m
        apart): the last sighting, and its rear-plane fit if both panel edges were seen and it
        was taken from far enough for depth, with the robot's ``pose`` and odometry path length
        ``odometry_m``; where no detection gave such a fit, the percept's ``cue_fit`` (the panel
        fitted where the target was expected) stands in."""
        added = False
        near = []
        for k in keep:
            p = percept.poses[k]
            in_map = pose.compose(Pose2(p.x_m, p.y_m, p.yaw_rad))
            d = math.hypot(in_map.x - target.x, in_map.y - target.y)
            if d < self.cfg.world.target_match_m:
                near.append((d, k, in_map))
        if near:
            _, k, in_map = min(near, key=lambda n: n[0])
            self.seen_t, self.seen_pose = t, in_map
            fit = percept.rear_plane[k] if k < len(percept.rear_plane) else None
            if fit is not None and fit.used and fit.lateral_from_plane:
                added = self._add_fit(percept.poses[k], in_map, pose, target, odometry_m)
                self.outcomes["fit" if added else "fit not taken (too close, or off the target)"] += 1
                if added:
                    self.fit_t = t
            elif fit is not None:
                self.rear_reason = fit.reason or "the panel's edges were not both seen"
                self.outcomes[_NUMBER.sub("#", self.rear_reason)] += 1
        cued = percept.cue_fit
        if not added and cued is not None and cued.lateral_from_plane:
            # no detection gave the panel (close in, the handle is out of view): the fit made
            # where the target was expected counts as a sighting and a fit alike
            p = cued.pose
            in_map = pose.compose(Pose2(p.x_m, p.y_m, p.yaw_rad))
            if self._add_fit(p, in_map, pose, target, odometry_m):
                self.seen_t, self.seen_pose, self.fit_t = t, in_map, t
                self.outcomes["fit where the target was expected"] += 1

    def _add_fit(self, p: TrolleyPose, in_map: Pose2, pose: Pose2, target: Pose2, odometry_m: float) -> bool:
        """Add the fit ``p`` (base_link; ``in_map`` in the map) if it is of the target and was
        taken from far enough for depth; whether it was."""
        if math.hypot(in_map.x - target.x, in_map.y - target.y) > self.cfg.refine_match_m:
            return False
        cam_x = self.robot_cfg.camera_mount.x_m
        if math.hypot(p.x_m - cam_x, p.y_m) + self.trolley_cfg.panel_rear_face_x_m() < self.cfg.dock_refresh_min_m:
            return False
        self.fits.add(in_map, pose, odometry_m)
        return True

    def docked(self, err: Pose2) -> bool:
        """Whether the robot's error ``err`` in the dock pose's frame is within the dock tolerances."""
        c = self.cfg
        return abs(err.x) <= c.dock_tolerance_m and abs(err.y) <= c.dock_tolerance_m and abs(math.degrees(err.yaw)) <= c.dock_tolerance_deg

    def grasp_reach(self, pose: Pose2, target: Pose2) -> GraspReach:
        """The grasp bar of the trolley at ``target`` seen from the robot at ``pose`` (both map)."""
        m = self.robot_cfg.manipulator
        bar = pose.inverse().compose(target).transform_points(np.array([self.trolley_cfg.grasp_feature_m[:2]]))[0]
        reach = bar[0] - self.robot_cfg.base.length_m / 2  # the fingertips' distance ahead of the front face
        feasible = abs(bar[1]) <= self.cfg.grasp_lateral_max_m and m.reach_range_m[0] <= reach <= m.reach_range_m[1]
        return GraspReach(float(bar[0]), float(bar[1]), float(reach), self.trolley_cfg.grasp_feature_m[2], bool(feasible))

    def way_hit(self, pose: Pose2, target: Pose2, points: np.ndarray, world: WorldModel, held_at: Pose2 | None, also: tuple[Pose2, ...] = ()) -> np.ndarray | None:
        """The point ``(2,)`` (map) of ``points`` (map; those on the map and on the trolleys are
        dropped: people, mostly) that blocks the straight drive from ``pose`` to the dock pose of
        ``target`` (the nearest on the first blocked pose of it), or None when the way is clear.
        ``also``: more poses of trolleys whose points to drop (the target where it was last
        seen, when that is not where ``target`` puts it)."""
        goal = self.dock_pose(target)
        _, rects = world.trolley_obstacles(None, True, held_at)
        pts = points[world.static_map.clearance(points) > self.cfg.world.map_explained_m] if len(points) else points
        pts = world.unexplained(pts, rects + [target, *also], held_at)
        return self.checker.sweep_hit(pts, line_to(pose, goal), self.cfg.dock_margin_m, held_at is not None)
