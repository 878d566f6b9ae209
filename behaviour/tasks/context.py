"""What the tasks share: ``MissionContext``, the blackboard, and ``Task``, the shape of a state's work.

Every field the tasks read or write is declared here, with its frame and unit, as py_trees'
blackboard and Nav2's BT ports declare theirs: a task's needs are visible without reading it.
The executive (``executive.py``) builds the context, updates it from the robot and perception,
and steps the task of the machine's state.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from enum import Enum

import numpy as np

from trolleybot.behaviour.docking import TrolleyDock
from trolleybot.behaviour.executive_config import ExecutiveConfig, RobotCommand, RobotState
from trolleybot.behaviour.state_machine import MissionMachine
from trolleybot.control.collision import SweepChecker
from trolleybot.control.controller import MotionController
from trolleybot.frames import Pose2, wrap_angle
from trolleybot.planning.planner import Planner
from trolleybot.planning.profile import Trajectory, time_parameterise
from trolleybot.planning.world import WorldMap
from trolleybot.planning.world_model import WorldModel
from trolleybot.settings import PlanningConfig, RobotConfig, SceneConfig, TrolleyConfig

Event = tuple[str, str]  # (event name for the state machine, detail in words)
Outcome = tuple[RobotCommand, Event | None]


@dataclass(frozen=True)
class TrolleyOutcome:
    """What became of one trolley the mission went for: ``delivered`` (``slot``: the corral
    slot it was released in, map) or ``given_up`` (``cause``: the event that used up the last
    retry; ``reason``: the machine's words)."""

    track_id: int
    outcome: str
    reason: str = ""
    slot: Pose2 | None = None
    cause: str = ""


class EndSeen(Enum):
    """What a refine without rear-plane fits saw of the trolley's end it was planned for; it
    orders the staging poses tried next (``Plan._plan_to_staging``)."""

    REAR = "rear"  # the target, its keypoints naming this end (a panel-like face hidden in part): this end's other distances first
    NOTHING = "nothing"  # the target not detected (too near, or at an angle): this end from its farthest distance next, then the other end
    DOUBT = "doubt"  # keypoints naming the other end: the other end at the same distance next
    FRONT = "front"  # the trolley's front: its panel facing away, or a face with no grasp bar below it: the other end first


@dataclass
class MissionContext:
    """The blackboard of one mission (map frame for every pose unless said otherwise).

    Settings and components are set once; the rest is what the tasks hand each other.
    """

    # -- settings -----------------------------------------------------------------------------
    scene: SceneConfig
    robot_cfg: RobotConfig
    trolley_cfg: TrolleyConfig
    plan_cfg: PlanningConfig
    cfg: ExecutiveConfig
    dt: float  # control period, s
    # -- components ---------------------------------------------------------------------------
    machine: MissionMachine
    world: WorldModel
    dock: TrolleyDock
    checker: SweepChecker
    controller: MotionController
    slots: list[Pose2]  # corral slots in the order they are filled
    wanted: int | None = None  # trolleys to deliver before the mission ends; None: every one found
    # -- the robot now (the executive writes these each step) ---------------------------------
    pose: Pose2 = Pose2(0.0, 0.0, 0.0)  # base_link in the map
    odometry_m: float = 0.0  # signed path length driven by odometry, forward positive (the fits' arc length)
    joints: tuple[float, float, float] = (0.0, 0.0, 0.0)  # manipulator targets last sent (lift, reach, gripper), m
    # -- the target -----------------------------------------------------------------------------
    target_id: int | None = None  # its track
    # (the target's track id, the highest track id there when it was last found, or when a
    # track that left the target was let go, with None): a track to take for the target if its
    # own is gone must be newer (see ``target_track``)
    target_peers: tuple[int | None, int] = (None, -1)
    target: Pose2 | None = None  # best estimate of the trolley's pose
    restages: int = 0  # staging poses planned again by refine from a refined pose (max_restages)
    staged_for: tuple[Pose2, float] | None = None  # the plan's (trolley hypothesis, staging distance m) behind it
    # the same, where refine got no rear-plane fit, and what it saw of that end there
    blind_stagings: list[tuple[Pose2, float, EndSeen]] = field(default_factory=list)
    # trolley poses refine took from rear-plane fits, until a grasp: each says its trolley's rear
    # is at that end, whichever task takes the trolley for the target later (a search finds it
    # again by keypoints, whose yaw may name either end)
    panel_ends: list[Pose2] = field(default_factory=list)
    staging_scanned: bool = False  # the target's staging scan is done
    retry: bool = False  # a dock or grasp failed: back off and dock again
    slots_used: int = 0
    outcomes: list[TrolleyOutcome] = field(default_factory=list)  # one per trolley delivered or given up
    # -- the path -------------------------------------------------------------------------------
    plan_goal: Pose2 | None = None
    trajectory: Trajectory | None = None
    follow_t0: float = 0.0  # s, when the controller started tracking ``trajectory``
    last_pose: Pose2 = Pose2(0.0, 0.0, 0.0)  # the robot when last planning or following
    last_t: float = 0.0  # s, and when
    # -- search and recovery --------------------------------------------------------------------
    viewpoint: Pose2 | None = None  # where the next search looks from
    viewpoints_used: list[Pose2] = field(default_factory=list)
    scan_spots: list[Pose2] = field(default_factory=list)  # where each full turn was made (map)
    look_at: np.ndarray | None = None  # a remembered point blocking the goal, to turn to
    # tracked trolleys that took a staging pose and were looked at once before the plan took the
    # trolley's other end for it (``Plan._unchecked_tracks_near``)
    tracks_looked_at: set[int] = field(default_factory=set)
    step_away_from: Pose2 | None = None  # a trolley estimate whose box takes in the robot

    @property
    def carrying(self) -> bool:
        return self.machine.carrying

    def held_at(self) -> Pose2 | None:
        """The robot pose that places the held trolley (the last planned or followed), or None."""
        return self.last_pose if self.machine.carrying else None

    def halt(self) -> RobotCommand:
        self.controller.stop()
        return RobotCommand(0.0, 0.0, None)

    def follow(self, trajectory: Trajectory, goal: Pose2, t: float) -> None:
        """Track ``trajectory`` (ending at ``goal``) from ``t``."""
        self.trajectory, self.plan_goal = trajectory, goal
        self.controller.follow(trajectory, t)
        self.follow_t0 = t

    def follow_line(self, line: np.ndarray, t: float) -> None:
        """Track the straight ``line (K, 3)`` at back-off limits."""
        self.follow(time_parameterise(line, self.cfg.back_off_limits, self.dt), Pose2(*line[-1]), t)

    @property
    def staging_m(self) -> float | None:
        """Robot front to trolley rear at the planned staging pose, m (None: planning.yaml's)."""
        return None if self.staged_for is None else self.staged_for[1]

    def sight(self, x: float, y: float, pose: Pose2 | None = None) -> tuple[float, float]:
        """``(range m, bearing rad)`` of the map point ``(x, y)`` from the camera of the robot at
        ``pose`` (map; default: the robot now), the bearing from the camera's axis, left positive."""
        pose = self.pose if pose is None else pose
        mount = self.robot_cfg.camera_mount
        cam = pose.compose(Pose2(mount.x_m, mount.y_m, 0.0))
        return math.hypot(x - cam.x, y - cam.y), float(wrap_angle(math.atan2(y - cam.y, x - cam.x) - pose.yaw))

    def look_turn(self, x: float, y: float) -> RobotCommand | None:
        """The turn in place (proportional, ``look_gain_per_s``, at most ``scan_rate_rad_s``)
        that puts the map point ``(x, y)`` (m) on the camera's axis, or None once it is within
        ``look_aligned_deg``; callers bound how long they turn."""
        _, err = self.sight(x, y)
        if abs(err) <= math.radians(self.cfg.look_aligned_deg):
            return None
        rate = self.cfg.scan_rate_rad_s
        return RobotCommand(0.0, float(np.clip(self.cfg.look_gain_per_s * err, -rate, rate)))

    def mark_blind(self, seen: EndSeen) -> None:
        """Refine got no rear-plane fit from the planned staging pose: plan the next elsewhere;
        ``seen``: what it saw of this end there (see ``Plan._plan_to_staging``)."""
        if self.staged_for is not None:
            self.blind_stagings.append((*self.staged_for, seen))

    def is_blind(self, trolley: Pose2, distance_m: float | None = None, either_end: bool = False, seen: EndSeen | None = None) -> bool:
        """Whether refine got no fit from ``distance_m`` (None: any distance) behind this trolley
        hypothesis before: the same trolley (estimates within ``same_trolley_m``), the same view
        of it (yaws within ``same_view_deg``; ``either_end``: any yaw) and the same distance;
        ``seen``: only where it saw that of the end.

        The view, not the end (90 deg): a staging pose planned for an estimate 30 deg or more
        off stood 0.72 m or more beside this one (the robot 1.4 m from the trolley's centre at
        0.8 m), and what refine did not see from there says little about this end from here."""
        view = math.radians(self.cfg.same_view_deg)
        return any(
            math.hypot(t.x - trolley.x, t.y - trolley.y) < self.cfg.same_trolley_m
            and (either_end or abs(float(wrap_angle(t.yaw - trolley.yaw))) <= view)
            and (distance_m is None or math.isclose(d, distance_m, abs_tol=1e-3))
            and (seen is None or kind is seen)
            for t, d, kind in self.blind_stagings
        )

    def note_panel(self) -> None:
        """``target`` now comes from rear-plane fits: its end is the trolley's rear."""
        self.panel_ends.append(self.target)

    def panel_end(self, trolley: Pose2) -> Pose2 | None:
        """The pose rear-plane fits last gave this trolley (map), or None: a record within
        ``same_trolley_m`` of ``trolley`` with no other tracked trolley (one beyond
        ``refine_match_m`` of it) nearer to the record, so a row neighbour 0.75 m away keeps its own."""
        others = [self.world.track_pose(tr) for tr in self.world.tracker.confirmed()]
        others = [o for o in others if math.hypot(o.x - trolley.x, o.y - trolley.y) >= self.cfg.refine_match_m]
        for p in reversed(self.panel_ends):
            d = math.hypot(p.x - trolley.x, p.y - trolley.y)
            if d < self.cfg.same_trolley_m and all(math.hypot(o.x - p.x, o.y - p.y) >= d for o in others):
                return p
        return None

    def rear_from_panel(self, trolley: Pose2) -> bool:
        """Whether rear-plane fits put this trolley hypothesis's rear where it says (see ``panel_end``)."""
        p = self.panel_end(trolley)
        return p is not None and same_end(p, trolley)

    def oriented(self, trolley: Pose2) -> Pose2:
        """``trolley``, half a turn round when rear-plane fits put its rear at the other end."""
        return trolley if self.panel_end(trolley) is None or self.rear_from_panel(trolley) else flipped(trolley)

    def keep_end(self, seen: Pose2, method: str) -> Pose2:
        """``seen`` (map) of the target, half a turn round when it takes the other end for the rear
        than ``target`` does: keypoint yaws flip now and then (front and rear look alike from afar,
        and a half-hidden trolley's from frame to frame), so the hypothesis planned for stays. A
        rear-plane fit (``method``) settles the end, unless refine found no panel at the end it names."""
        if self.target is None or same_end(seen, self.target):
            return seen
        if method == "rear_plane" and not self.is_blind(seen):
            return seen
        return flipped(seen)

    def planner(self, world: WorldMap) -> Planner:
        return Planner(world, self.plan_cfg)

    @property
    def track_clear_m(self) -> float:
        """How far a track's growth stays from the robot (m): the planning margin, and a cell of
        the map's distance field, whose grid reads distances up to a cell short."""
        return self.plan_cfg.clearance_margin_m + self.world.static_map.cfg.resolution_m

    def people_points(self, also: list[Pose2] = ()) -> np.ndarray:
        return self.world.people_points(self.target_id, self.held_at(), also)

    def target_track(self):
        """The target's track (see ``WorldModel.target_track``); its id becomes the target's.

        Another track is taken for the target only if it started after the last time the
        target's own was found: the tracks beside it then are other trolleys."""
        seen_id, newest = self.target_peers
        tr = self.world.target_track(self.target_id, self.target, newest if seen_id == self.target_id else None)
        if tr is not None:
            self.target_id = tr.id
            self.target_peers = (tr.id, self._newest_track_id())
        return tr

    def let_go_of_target_track(self) -> None:
        """The target's track no longer follows it: let it go, and every track there now (any of
        them may be a neighbour's); a track started later, near the estimate, is taken next."""
        self.target_id, self.target_peers = None, (None, self._newest_track_id())

    def _newest_track_id(self) -> int:
        return max((t.id for t in self.world.tracker.tracks), default=-1)

    def relocalise(self, t: float) -> None:
        """Match the scan just done to the map; poses kept in the map move with the correction."""
        fix = self.world.relocalise(t)
        if fix is None:
            return
        if self.target is not None:
            self.target = fix.compose(self.target)
        if self.plan_goal is not None and not self.machine.carrying:
            self.plan_goal = fix.compose(self.plan_goal)

    def path_blocked(self, pose: Pose2) -> bool:
        """Whether the newest depth obstacles (fresh within ``obstacle_max_age_s``) lie on the
        path ahead (within ``block_lookahead_m``), the held trolley's own points left out."""
        w = self.world
        if self.last_t - w.obstacles_t > self.cfg.obstacle_max_age_s or not len(w.obstacles_map):
            return False
        pts = w.obstacles_map
        if self.machine.carrying:
            pts = pts[~self.checker.held_points(pts, pose, self.cfg.world.held_points_margin_m)]
        if not len(pts):
            return False
        hit = self.checker.path_ahead_hit(pts, pose, self.trajectory, self.last_t - self.follow_t0, self.cfg.block_lookahead_m, self.cfg.block_margin_m, self.machine.carrying)
        return hit is not None


def flipped(trolley: Pose2) -> Pose2:
    """The same trolley facing the other way: its front taken for its rear."""
    return Pose2(trolley.x, trolley.y, float(wrap_angle(trolley.yaw + math.pi)))


def same_end(a: Pose2, b: Pose2) -> bool:
    """Whether two poses of a trolley take the same end for its rear (yaws within 90 deg)."""
    return abs(float(wrap_angle(a.yaw - b.yaw))) <= math.pi / 2


class Arrival:
    """When a tracked path counts as driven: at its goal within ``arrive_tolerance_m`` once the
    reference has ended, or ``extra_s`` after it ended wherever the robot is."""

    def __init__(self) -> None:
        self.ended_t: float | None = None  # s, when the reference ended

    def reset(self) -> None:
        self.ended_t = None

    def check(self, ctx: MissionContext, robot: RobotState, pose: Pose2, tolerance_m: float, extra_s: float) -> float | None:
        """Distance (m) to ``ctx.plan_goal`` once arrived; None while still on the way."""
        if not ctx.controller.tracking_done(robot.t):
            return None
        if self.ended_t is None:
            self.ended_t = robot.t
        err = math.hypot(pose.x - ctx.plan_goal.x, pose.y - ctx.plan_goal.y)
        return err if err < tolerance_m or robot.t - self.ended_t > extra_s else None


class Task:
    """One state's work. ``enter`` runs on the first step in the state (a re-entry counts);
    ``step`` gives this period's command and at most one event for the state machine.

    ``phase`` (an Enum of the task's own, or None) says where in its work the task is; the
    executive reads it to schedule the network and the map match.
    """

    phase: Enum | None = None

    def enter(self, ctx: MissionContext, robot: RobotState) -> None:
        pass

    def step(self, ctx: MissionContext, robot: RobotState) -> Outcome:
        raise NotImplementedError


class Scan:
    """A turn in place while looking: still first, then a full circle."""

    def __init__(self, t0: float) -> None:
        self.t0 = t0
        self.last_yaw: float | None = None
        self.turned = 0.0

    def advance(self, yaw: float) -> bool:
        """Count the turn since the last call (heading ``yaw``, rad); True once a full circle is done."""
        if self.last_yaw is not None:
            self.turned += abs(float(wrap_angle(yaw - self.last_yaw)))
        self.last_yaw = yaw
        return self.turned >= 2 * math.pi
