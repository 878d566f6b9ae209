"""People in the hall: kinematic bodies that stand or walk a closed loop of waypoints.

A walking person keeps to their loop but, like people do, stops rather than walk into the robot
(or the trolley it holds), steps back when the robot comes at them, and goes on once the way is
clear. A person who stands (no loop) does not move: a robot that drives into them collides.
"""

from __future__ import annotations

import math

import numpy as np
from pybullet_utils.bullet_client import BulletClient

from trolleybot.frames import Pose2, rotation_z, transform_from
from trolleybot.settings import PersonConfig
from trolleybot.sim.twin.bullet import set_base_frame, static_body

BODY_RADIUS_M = 0.22  # shoulders, for collision and planning
YIELD_GAP_M = 0.35  # a person stops when their next step would come this close to a blocker


class SimPerson:
    """A person moved kinematically along its waypoints at constant speed.

    The body is static (mass 0) and placed every control step: people push nothing, but they
    occlude the camera and register contacts, which the twin counts as collisions.
    """

    def __init__(self, client: BulletClient, cfg: PersonConfig, rng: np.random.Generator):
        self.client = client
        self.cfg = cfg
        h = cfg.height_m
        skin = tuple(float(v) for v in (rng.uniform(0.45, 0.9), rng.uniform(0.35, 0.7), rng.uniform(0.25, 0.55))) + (1.0,)
        trousers = tuple(float(v) for v in rng.uniform(0.05, 0.4, 3)) + (1.0,)
        leg_h = 0.47 * h
        torso_h = 0.33 * h
        head_r = 0.065 * h
        eye = np.eye(4)

        def at(x, y, z):
            t = eye.copy()
            t[:3, 3] = (x, y, z)
            return t

        parts = [
            ("cylinder", (0.07, leg_h), at(0, 0.09, leg_h / 2), trousers),
            ("cylinder", (0.07, leg_h), at(0, -0.09, leg_h / 2), trousers),
            ("box", (0.22, 0.40, torso_h), at(0, 0, leg_h + torso_h / 2), cfg.shirt_rgba),
            ("cylinder", (0.045, 0.6 * torso_h), at(0, 0.245, leg_h + 0.55 * torso_h), cfg.shirt_rgba),
            ("cylinder", (0.045, 0.6 * torso_h), at(0, -0.245, leg_h + 0.55 * torso_h), cfg.shirt_rgba),
            ("sphere", (head_r,), at(0, 0, h - head_r), skin),
        ]
        self.body = static_body(client, parts)
        self.hold: Pose2 | None = None  # a pose that overrides walking (tests, dataset staging)
        self.walked_m = 0.0  # distance along the loop so far
        self.points = np.array(cfg.waypoints_m, dtype=float)
        if len(self.points) > 1:
            loop = np.vstack([self.points, self.points[:1]])
            seg = np.linalg.norm(np.diff(loop, axis=0), axis=1)
            self._loop, self._cum = loop, np.concatenate([[0.0], np.cumsum(seg)])
        self.place()

    def advance(self, dt: float, blockers: list[tuple[float, float, float]] = ()) -> None:
        """Walk ``dt`` s on, unless the step would close in on a blocker ``(x, y, radius)`` (m)."""
        if self.hold is not None or len(self.points) == 1 or self.cfg.speed_m_s == 0:
            return
        here = self.pose()
        step = self.cfg.speed_m_s * dt
        ahead = self._pose_at_distance(self.walked_m + step)
        back = self._pose_at_distance(self.walked_m - step)

        def closes_in(p: Pose2, gap: float) -> bool:
            return any(
                math.hypot(p.x - bx, p.y - by) < BODY_RADIUS_M + r + gap and math.hypot(p.x - bx, p.y - by) < math.hypot(here.x - bx, here.y - by)
                for bx, by, r in blockers
            )

        crowded = any(math.hypot(here.x - bx, here.y - by) < BODY_RADIUS_M + r + YIELD_GAP_M / 2 for bx, by, r in blockers)
        if crowded and not closes_in(back, YIELD_GAP_M):
            self.walked_m -= step  # something comes at us: step back along the way we came
        elif not closes_in(ahead, YIELD_GAP_M):
            self.walked_m += step

    def pose(self) -> Pose2:
        """Pose (world) now, facing the walking direction (or the held pose)."""
        if self.hold is not None:
            return self.hold
        return self._pose_at_distance(self.walked_m)

    def _pose_at_distance(self, walked_m: float) -> Pose2:
        if len(self.points) == 1 or self.cfg.speed_m_s == 0:
            p = self.points[0]
            if len(self.points) > 1:
                d = self.points[1] - p
                return Pose2(float(p[0]), float(p[1]), math.atan2(d[1], d[0]))
            return Pose2(float(p[0]), float(p[1]), 0.0)
        total = self._cum[-1]
        s = walked_m % total
        i = int(np.searchsorted(self._cum, s, side="right") - 1)
        i = min(i, len(self._loop) - 2)
        a, b = self._loop[i], self._loop[i + 1]
        frac = (s - self._cum[i]) / max(self._cum[i + 1] - self._cum[i], 1e-9)
        p = a + frac * (b - a)
        return Pose2(float(p[0]), float(p[1]), math.atan2(b[1] - a[1], b[0] - a[0]))

    def place(self) -> None:
        pose = self.pose()
        set_base_frame(self.client, self.body, transform_from(rotation_z(pose.yaw), np.array([pose.x, pose.y, 0.0])))
