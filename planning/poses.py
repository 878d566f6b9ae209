"""Where the robot goes relative to a trolley and the corral (map frame, metres, radians).

- staging pose: behind the trolley's rear, on its axis, facing it, ``staging_distance_m`` from the
  robot's front to the trolley's rear frame;
- dock pose: the same line at ``dock_gap_m``, where the gripper reaches the grasp bar;
- corral drop-off: where a held trolley is released, slots filled from the back of the corral.
"""

from __future__ import annotations

import numpy as np

from trolleybot.frames import Pose2
from trolleybot.planning.footprint import trolley_offset_when_held
from trolleybot.settings import PlanningConfig, RobotConfig, SceneConfig, TrolleyConfig


def robot_pose_behind(trolley_pose: Pose2, robot: RobotConfig, trolley: TrolleyConfig, gap_m: float) -> Pose2:
    """The robot on the trolley's axis, facing the same way, its front ``gap_m`` behind the rear frame."""
    return trolley_pose.compose(Pose2(-trolley_offset_when_held(robot, trolley, gap_m), 0.0, 0.0))


def staging_pose(trolley_pose: Pose2, robot: RobotConfig, trolley: TrolleyConfig, cfg: PlanningConfig) -> Pose2:
    return robot_pose_behind(trolley_pose, robot, trolley, cfg.staging_distance_m)


def dock_pose(trolley_pose: Pose2, robot: RobotConfig, trolley: TrolleyConfig, cfg: PlanningConfig) -> Pose2:
    return robot_pose_behind(trolley_pose, robot, trolley, cfg.dock_gap_m)


def corral_slots(scene: SceneConfig, trolley: TrolleyConfig, cfg: PlanningConfig) -> list[Pose2]:
    """Trolley poses inside the corral, basket towards its back, back row first.

    Lanes side by side across the corral's width, rows from the back rail to the opening.
    """
    c = scene.corral
    corral = Pose2(c.pose.xy_m[0], c.pose.xy_m[1], c.pose.yaw)
    pitch_y = trolley.width_m + cfg.corral_slot_gap_m
    lanes = max(1, int((c.width_m - cfg.corral_slot_gap_m) // pitch_y))
    pitch_x = trolley.length_m + cfg.corral_slot_gap_m
    rows = max(1, int((c.depth_m - cfg.corral_slot_gap_m) // pitch_x))
    slots = []
    for row in range(rows):
        x = c.depth_m - cfg.corral_slot_gap_m - trolley.length_m / 2 - row * pitch_x
        for lane in range(lanes):
            y = (lane - (lanes - 1) / 2) * pitch_y
            slots.append(corral.compose(Pose2(x, y, 0.0)))
    return slots


def corral_entry(scene: SceneConfig) -> Pose2:
    """The centre of the corral's opening, facing in."""
    c = scene.corral
    return Pose2(c.pose.xy_m[0], c.pose.xy_m[1], c.pose.yaw)


def release_pose(slot: Pose2, robot: RobotConfig, trolley: TrolleyConfig, cfg: PlanningConfig) -> Pose2:
    """Where the robot stands to leave a held trolley at ``slot``."""
    return robot_pose_behind(slot, robot, trolley, cfg.dock_gap_m)



def slot_holding(pose: Pose2, scene: SceneConfig, trolley: TrolleyConfig, cfg: PlanningConfig) -> int | None:
    """The index of the corral slot a trolley at ``pose`` (map) stands in, or None.

    It stands in a slot when its whole footprint is inside the corral and its centre is within
    half a slot pitch of that slot's centre (the slots tile the corral: lanes ``width +
    gap`` apart, rows ``length + gap`` apart). Its heading does not matter: a trolley left
    askew in its slot is still collected."""
    c = scene.corral
    corral = Pose2(c.pose.xy_m[0], c.pose.xy_m[1], c.pose.yaw)
    hl, hw = trolley.length_m / 2, trolley.width_m / 2
    corners = pose.transform_points(np.array([[hl, hw], [hl, -hw], [-hl, hw], [-hl, -hw]]))
    q = corral.inverse().transform_points(corners)
    if not (np.all(q[:, 0] >= 0.0) and np.all(q[:, 0] <= c.depth_m) and np.all(np.abs(q[:, 1]) <= c.width_m / 2)):
        return None
    pitch_x, pitch_y = trolley.length_m + cfg.corral_slot_gap_m, trolley.width_m + cfg.corral_slot_gap_m
    for k, slot in enumerate(corral_slots(scene, trolley, cfg)):
        d = slot.inverse().compose(pose)
        if abs(d.x) <= pitch_x / 2 and abs(d.y) <= pitch_y / 2:
            return k
    return None
