"""Top-down plot of a scene with trajectories (matplotlib, headless)."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.patches import Circle, Polygon, Rectangle  # noqa: E402

from trolleybot.frames import Pose2  # noqa: E402
from trolleybot.report import atomic_path
from trolleybot.settings import RobotConfig, SceneConfig, TrolleyConfig  # noqa: E402


def _box(pose: Pose2, length: float, width: float, dx: float = 0.0) -> np.ndarray:
    """``(4, 2)`` corners of a ``length`` x ``width`` box centred ``dx`` ahead of ``pose``."""
    corners = np.array([[-1, -1], [1, -1], [1, 1], [-1, 1]]) * [length / 2, width / 2] + [dx, 0.0]
    return pose.transform_points(corners)


def plot_topdown(
    path: str | Path,
    scene: SceneConfig,
    robot: RobotConfig,
    trolley: TrolleyConfig,
    trolley_poses: list[Pose2],
    robot_path: np.ndarray | None = None,
    odom_path: np.ndarray | None = None,
    people_paths: list[np.ndarray] | None = None,
    title: str = "",
) -> Path:
    """Draw the hall, its furniture, trolleys and trajectories to a PNG.

    Parameters
    ----------
    trolley_poses
        Trolley poses in the map to draw (m, rad).
    robot_path, odom_path
        ``(N, 3)`` robot poses ``[x, y, yaw]`` in the map: ground truth and odometry.
    people_paths
        ``(N, 2)`` positions per person (m).
    """
    sx, sy = scene.hall.size_m
    fig, ax = plt.subplots(figsize=(10, 10 * sy / sx + 0.6), dpi=110)
    ax.add_patch(Rectangle((-sx / 2, -sy / 2), sx, sy, fill=False, lw=3, ec="0.3"))
    for p in scene.pillars:
        ax.add_patch(Circle(p.xy_m, p.radius_m, color="0.55"))
    for b in scene.benches:
        pose = Pose2(b.pose.xy_m[0], b.pose.xy_m[1], b.pose.yaw)
        ax.add_patch(Polygon(_box(pose, *b.size_m), color="0.35"))
    c = scene.corral
    cpose = Pose2(c.pose.xy_m[0], c.pose.xy_m[1], c.pose.yaw)
    rails = cpose.transform_points(np.array([[0, c.width_m / 2], [c.depth_m, c.width_m / 2], [c.depth_m, -c.width_m / 2], [0, -c.width_m / 2]]))
    ax.plot(rails[:, 0], rails[:, 1], color="orange", lw=3, label="corral")
    for i, pose in enumerate(trolley_poses):
        ax.add_patch(Polygon(_box(pose, trolley.length_m, trolley.width_m), fc="tab:blue", ec="k", alpha=0.6))
        nose = pose.transform_points(np.array([[0.0, 0.0], [trolley.length_m / 2, 0.0]]))
        ax.plot(nose[:, 0], nose[:, 1], "k-", lw=1)
        ax.annotate(f"T{i}", (pose.x, pose.y), ha="center", va="center", fontsize=8, color="w")
    for i, p in enumerate(scene.people):
        pts = np.array(p.waypoints_m)
        ax.plot(*pts.T, "o", color="tab:purple", ms=4, label="person waypoints" if i == 0 else None)
    for i, pts in enumerate(people_paths or []):
        ax.plot(pts[:, 0], pts[:, 1], ":", color="tab:purple", lw=1, label="people" if i == 0 else None)
    start = Pose2(scene.robot_start.xy_m[0], scene.robot_start.xy_m[1], scene.robot_start.yaw)
    ax.add_patch(Polygon(_box(start, robot.base.length_m, robot.base.width_m), fc="none", ec="tab:green", ls="--"))
    if robot_path is not None and len(robot_path):
        ax.plot(robot_path[:, 0], robot_path[:, 1], "-", color="tab:green", lw=2, label="robot (ground truth)")
        end = Pose2(*robot_path[-1])
        ax.add_patch(Polygon(_box(end, robot.base.length_m, robot.base.width_m), fc="tab:green", ec="k", alpha=0.7))
    if odom_path is not None and len(odom_path):
        ax.plot(odom_path[:, 0], odom_path[:, 1], "--", color="tab:red", lw=1, label="robot (odometry)")
    ax.set_xlim(-sx / 2 - 0.5, sx / 2 + 0.5)
    ax.set_ylim(-sy / 2 - 0.5, sy / 2 + 0.5)
    ax.set_aspect("equal")
    ax.set_xlabel("map x (m)")
    ax.set_ylabel("map y (m)")
    ax.grid(alpha=0.3)
    ax.legend(loc="upper left", fontsize=8)
    ax.set_title(title or f"scene '{scene.name}'")
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.tight_layout()
    with atomic_path(path) as tmp:
        fig.savefig(tmp)
    plt.close(fig)
    return path


def plot_run(path: str | Path, scene: SceneConfig, twin, gt_path: list, odom_path: list, people_paths: list[list], title: str) -> Path:
    """The top-down plot of a run in ``twin``: where its trolleys stand now, the true and the
    odometry path of the robot (lists of ``[x, y, yaw]``) and each person's path."""
    truth = twin.truth()
    return plot_topdown(
        path,
        scene,
        twin.robot_cfg,
        twin.trolley_cfg,
        [t.pose for t in truth.trolleys],
        np.array(gt_path),
        np.array(odom_path),
        [np.array(p) for p in people_paths if p],
        title=title,
    )
