"""Is the way clear? Depth points against the robot's footprint swept along poses.

Beside the controller, as Nav2 puts ``isTrajectoryCollisionFree`` beside its docking controller:
the executive asks before and while it drives. The footprint is the base, or, holding a trolley,
the base and the trolley ahead of it (``planning/footprint.py`` places it).
"""

from __future__ import annotations

import numpy as np

from trolleybot.frames import Pose2
from trolleybot.planning.footprint import held_trolley_points, points_in_box, trolley_offset_when_held
from trolleybot.planning.profile import Trajectory
from trolleybot.settings import PlanningConfig, RobotConfig, TrolleyConfig


class SweepChecker:
    """Footprint sweeps against depth points (map frame throughout).

    Parameters
    ----------
    robot, trolley, planning : the robot's base, the trolley's size and the dock gap that places a
        held trolley
    """

    def __init__(self, robot: RobotConfig, trolley: TrolleyConfig, planning: PlanningConfig) -> None:
        self.robot, self.trolley = robot, trolley
        self.held_x_m = trolley_offset_when_held(robot, trolley, planning.dock_gap_m)  # held trolley centre ahead of base_link

    def held_points(self, pts: np.ndarray, pose: Pose2, margin_m: float) -> np.ndarray:
        """Mask ``(N,)`` of map points ``(N, 2)`` on the trolley held by the robot at ``pose``,
        its box grown by ``margin_m``."""
        return held_trolley_points(pts, pose, self.held_x_m, self.trolley, margin_m)

    def sweep_hit(self, pts: np.ndarray, poses: np.ndarray, margin_m: float, carrying: bool) -> np.ndarray | None:
        """Of the points ``(N, 2)`` inside the footprint (with the held trolley when ``carrying``)
        grown by ``margin_m`` at the first of ``poses (K, 3)`` where any are, the one nearest that
        pose; None if all are clear. The nearest, not the first in ``pts``' order: the point then
        stands still while what it belongs to does (the dock's wait tells a person standing in
        the way from one passing by it)."""
        b = self.robot.base
        x_lo, x_hi, hw = -b.length_m / 2 - margin_m, b.length_m / 2 + margin_m, b.width_m / 2 + margin_m
        if carrying:
            x_hi = self.held_x_m + self.trolley.length_m / 2 + margin_m
            hw = max(hw, self.trolley.width_m / 2 + margin_m)
        if not len(pts):
            return None
        for x, y, yaw in poses:
            inside = points_in_box(Pose2(float(x), float(y), float(yaw)).inverse().transform_points(pts), x_lo, x_hi, hw)
            if np.any(inside):
                hits = pts[inside]
                return hits[np.argmin(np.hypot(hits[:, 0] - x, hits[:, 1] - y))]
        return None

    def path_ahead_hit(self, pts: np.ndarray, pose: Pose2, trajectory: Trajectory, t_rel_s: float, lookahead_m: float, margin_m: float, carrying: bool) -> np.ndarray | None:
        """The first point of ``pts (N, 2)`` on the footprint swept from ``pose`` along the rest of
        ``trajectory`` (from ``t_rel_s`` into it, every 4th pose, over ``lookahead_m``); None if clear."""
        k0 = int(np.searchsorted(trajectory.t, t_rel_s))
        if k0 >= len(trajectory.t):
            return None
        ahead = trajectory.poses[k0:]
        travelled = np.concatenate(([0.0], np.cumsum(np.hypot(*np.diff(ahead[:, :2], axis=0).T))))
        ahead = ahead[travelled <= lookahead_m][::4]
        return self.sweep_hit(pts, np.vstack((pose.as_array()[None], ahead)), margin_m, carrying)


def straight_line(pose: Pose2, along_m: float) -> np.ndarray:
    """Poses ``(11, 3)`` from ``pose`` along its heading over ``along_m`` (negative: back), same heading."""
    return np.array([pose.compose(Pose2(along_m * k / 10, 0.0, 0.0)).as_array() for k in range(11)])


def line_to(pose: Pose2, goal: Pose2) -> np.ndarray:
    """Poses ``(11, 3)`` on the straight segment from ``pose`` to ``goal``, all at the goal's heading."""
    return np.array([[pose.x + (goal.x - pose.x) * k / 10, pose.y + (goal.y - pose.y) * k / 10, goal.yaw] for k in range(11)])
