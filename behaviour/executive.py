"""The mission executive: does the work of each state and reports events to the state machine.

One ``MissionExecutive.step(robot, percept)`` per control period: it takes what the robot
senses (odometry, joints, the grasp switch) and, on camera frames, what perception made of them
(``Percept``, base_link), and returns the command to send. It never sees ground truth: the only
thing it is told about the world is the scene's map (hall, furniture, corral) and the robot's
start pose in it, from which odometry carries on (map -> odom is fixed).

Per state (``state_machine.py`` holds the transitions and recovery rules):

- observe / search: stand, then turn a full circle while the tracker collects trolleys; match
  the circle's depth points to the map to correct odometry drift (``planning/relocalise.py``);
  take the nearest trolley not already in the corral. A circle that found none but saw something
  the map does not explain (a person, mostly) looks again from a step aside before it concludes
  that none is left (``planning/viewpoints.py``): search drives there first;
- plan: an OMPL path to the staging pose behind the target (or, holding a trolley, to a free
  corral slot), time-parameterised by Ruckig, around the map, the tracked trolleys and the depth
  obstacles of the last seconds (``planning/obstacle_memory.py``: what stood beside the robot is
  out of view when it plans);
- approach / transport: MPC path tracking; stop when depth shows something on the path ahead,
  re-plan when the target's estimate has moved;
- refine: stand at the staging pose and average rear-plane fits of the target;
- dock: MPC docking onto the refined pose, refreshed by rear-plane fits while the panel is far
  enough for depth, each fit carried through the odometry heading drift the fits show
  (``dock_fits.py``) to the end of the dock;
- grasp: reach to the grasp bar (Ruckig joint moves) and close; the grasp switch says whether it
  holds;
- release, back off: open, retract, reverse to the staging distance.

Any exception inside a step stops the robot (zero twist, manipulator held) and aborts the mission
with the reason: nothing is left moving.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np

from trolleybot.behaviour.dock_fits import DockDriftConfig, DockFits
from trolleybot.behaviour.state_machine import MachineConfig, MissionMachine, State
from trolleybot.config import ConfigError, config_path, load, quantity
from trolleybot.control.controller import MotionController
from trolleybot.control.manipulator import JointMove, plan_move
from trolleybot.frames import Pose2, wrap_angle
from trolleybot.perception.localise import TrolleyPose
from trolleybot.perception.pipeline import Percept
from trolleybot.perception.tracker import Tracker, TrackerConfig
from trolleybot.planning.footprint import robot_footprint, transport_footprint, trolley_offset_when_held
from trolleybot.planning.obstacle_memory import ObstacleMemory, ObstacleMemoryConfig
from trolleybot.planning.planner import GoalOccupied, Planner, PlanningError, StartOccupied
from trolleybot.planning.poses import corral_entry, corral_slots, dock_pose, release_pose, staging_pose
from trolleybot.planning.profile import ProfileLimits, Trajectory, time_parameterise
from trolleybot.planning.relocalise import RelocaliseConfig, match_scan
from trolleybot.planning.viewpoints import ViewpointConfig, occluders, viewpoints
from trolleybot.planning.world import Disc, Rect, WorldMap, trolley_obstacle
from trolleybot.settings import PlanningConfig, RobotConfig, SceneConfig, TrolleyConfig


@dataclass(frozen=True)
class RobotState:
    """What the robot senses now.

    Attributes
    ----------
    t : s
    odom : base_link in odom (odom = base_link at the start)
    twist : (v m/s, omega rad/s) measured
    joints : (lift, reach, gripper) m, measured
    grasp : the grasp switch: ``open``, ``closing``, ``holding`` or ``refused``
    """

    t: float
    odom: Pose2
    twist: tuple[float, float]
    joints: tuple[float, float, float]
    grasp: str


@dataclass(frozen=True)
class RobotCommand:
    """Twist in base_link (m/s, rad/s) and manipulator position targets (m; None keeps them)."""

    v: float = 0.0
    omega: float = 0.0
    joints: tuple[float, float, float] | None = None


@dataclass(frozen=True)
class ExecutiveConfig:
    """How the executive does each state (``config/executive.yaml``, where each value's reason is).

    The nested configs are the components' own: the tracker, the obstacle memory, the viewpoint
    search, the map match and the state machine's recovery limits.
    """

    observe_still_s: float = quantity("s", ge=0)  # stand and look before turning
    coarse_network_period_s: float = quantity("s", ge=0)  # network period while scanning and approaching
    scan_rate_rad_s: float = quantity("rad/s", gt=0)  # turning in place while scanning
    min_score: float = quantity("", ge=0, le=1)  # detections below this do not reach the tracker
    min_track_score: float = quantity("", ge=0, le=1)  # a trolley to collect: mean detection score
    min_wall_clearance_m: float = quantity("m", ge=0)  # a trolley centre closer to the map is a false pose
    unseen_s: float = quantity("s", gt=0)  # a track in plain view, undetected this long, is dropped
    unseen_range_m: tuple[float, float] = quantity("m", ge=0)  # "plain view": range from the camera
    unseen_bearing_deg: float = quantity("deg", gt=0, le=90)  # and bearing
    tracker: TrackerConfig
    approach_limits: ProfileLimits
    transport_limits: ProfileLimits
    transport_turning_radius_m: float = quantity("m", gt=0)
    back_off_limits: ProfileLimits
    replan_shift_m: float = quantity("m", gt=0)  # the target's staging pose moved this much: plan again
    replan_turn_deg: float = quantity("deg", gt=0)
    replan_min_distance_m: float = quantity("m", ge=0)  # closer than this the dock corrects instead
    arrive_tolerance_m: float = quantity("m", gt=0)  # end of a tracked path: close enough to the goal
    arrive_extra_s: float = quantity("s", ge=0)  # after the reference ends, time to catch up with it
    trolley_inflate_m: tuple[float, float] = quantity("m", ge=0)  # tracked trolleys grow by 2 sigma within these
    block_lookahead_m: float = quantity("m", gt=0)  # path ahead checked against depth obstacles
    block_margin_m: float = quantity("m", ge=0)  # around the footprint
    obstacle_max_age_s: float = quantity("s", gt=0)  # depth points older than this are not trusted
    map_explained_m: float = quantity("m", ge=0)  # depth points this close to map structure are the map
    body_depth_m: float = quantity("m", ge=0)  # a person's body behind the front depth sees
    memory: ObstacleMemoryConfig
    dock_margin_m: float = quantity("m", ge=0)  # staging -> dock drive clear of depth points by this
    dock_way_wait_s: float = quantity("s", ge=0)  # that drive blocked: wait this long, then plan again
    make_room_m: float = quantity("m", ge=0)  # after that wait, back up this far; also the step away from a trolley estimate over the robot
    look_turn_s: float = quantity("s", ge=0)  # no path: turn this long at most to face the blocker
    wait_s: float = quantity("s", ge=0)  # in wait, before planning again
    staging_fallbacks_m: tuple[float, ...] = quantity("m", gt=0)  # staging distances tried when the configured one is occupied
    viewpoint: ViewpointConfig
    max_viewpoints: int = quantity("", ge=0)  # looks from aside before "no trolley left"
    max_give_ups: int = quantity("", ge=1)  # a trolley given up this often is not taken again
    refine_samples: int = quantity("", ge=1)  # rear-plane fits averaged at the staging pose
    scan_at_staging: bool  # a full turn matched to the map at the staging pose before the first dock
    scan_point_stride: int = quantity("", ge=1)  # keep every n-th depth point of a scan frame
    scan_trolley_clear_m: float = quantity("m", ge=0)  # scan points this close to a trolley are not map
    relocalise: RelocaliseConfig
    refine_restage_s: float = quantity("s", gt=0)  # no fit this long: plan a new staging pose
    restage_lateral_m: float = quantity("m", gt=0)  # the robot this far off the refined axis: stage again
    restage_yaw_deg: float = quantity("deg", gt=0)
    max_restages: int = quantity("", ge=0)  # per trolley
    refine_match_m: float = quantity("m", gt=0)  # a fit belongs to the target within this distance
    target_match_m: float = quantity("m", gt=0)  # a track this close to the target's estimate is the target
    dock_refresh_min_m: float = quantity("m", ge=0)  # camera to panel: closer, depth is too near to fit
    dock_tolerance_m: float = quantity("m", gt=0)  # odometry against the refined dock pose, to grasp
    dock_tolerance_deg: float = quantity("deg", gt=0)
    dock_settle_s: float = quantity("s", ge=0)
    dock_drift: DockDriftConfig  # the dock target carried through odometry drift (dock_fits.py)
    grasp_lateral_max_m: float = quantity("m", gt=0)  # grasp bar off the gripper axis beyond this: do not try
    grasp_settle_s: float = quantity("s", ge=0)  # after closing, time for the switch to say holding
    back_off_m: float = quantity("m", ge=0)  # from the dock gap back to the staging distance
    corral_margin_m: float = quantity("m", ge=0)  # trolleys this close to the corral count as delivered
    corral_track_match_m: float = quantity("m", ge=0)  # a corral track this close to a filled slot is that trolley
    machine: MachineConfig

    def __post_init__(self) -> None:
        for key in ("unseen_range_m", "trolley_inflate_m"):
            lo, hi = getattr(self, key)
            if lo > hi:
                raise ConfigError("the first bound must not exceed the second", key=key, value=[lo, hi])


def load_executive(path: str | Path | None = None) -> ExecutiveConfig:
    """``config/executive.yaml`` (or ``path``)."""
    return load(ExecutiveConfig, path or config_path("executive.yaml"))


@dataclass
class _Scan:
    """A turn in place while looking: still first, then a full circle."""

    t0: float
    last_yaw: float | None = None
    turned: float = 0.0

    def advance(self, yaw: float) -> bool:
        """Count the turn since the last call (heading ``yaw``, rad); True once a full circle is done."""
        if self.last_yaw is not None:
            self.turned += abs(float(wrap_angle(yaw - self.last_yaw)))
        self.last_yaw = yaw
        return self.turned >= 2 * math.pi


def _reverse_line(pose: Pose2, distance_m: float) -> np.ndarray:
    """Poses ``(11, 3)`` (map) straight back from ``pose`` over ``distance_m``, same heading."""
    return _straight_line(pose, -distance_m)


def _straight_line(pose: Pose2, along_m: float) -> np.ndarray:
    """Poses ``(11, 3)`` (map) from ``pose`` along its heading over ``along_m`` (negative: back)."""
    return np.array([pose.compose(Pose2(along_m * k / 10, 0.0, 0.0)).as_array() for k in range(11)])


class MissionExecutive:
    """Runs one mission: collect every trolley it finds and bring it to the corral.

    Parameters
    ----------
    scene : the map (hall, furniture, corral); its trolleys and people are not read
    start : the robot's start pose in the map
    control_dt_s : the control period, s
    cfg : default ``config/executive.yaml``
    """

    def __init__(self, scene: SceneConfig, start: Pose2, robot: RobotConfig, trolley: TrolleyConfig, planning: PlanningConfig, control_dt_s: float, cfg: ExecutiveConfig | None = None) -> None:
        self.scene, self.start, self.dt = scene, start, control_dt_s
        self.robot_cfg, self.trolley_cfg, self.plan_cfg, self.cfg = robot, trolley, planning, cfg or load_executive()
        self.machine = MissionMachine(self.cfg.machine)
        self.tracker = Tracker(self.cfg.tracker)
        self._static_map = WorldMap(scene)
        self.controller = MotionController()
        self.slots = corral_slots(scene, trolley, planning)
        self.slots_used = 0
        self.delivered: list[Pose2] = []  # corral slots filled, map
        self.given_up: list[Pose2] = []
        self.target_id: int | None = None
        self.target: Pose2 | None = None  # trolley pose, map (best estimate)
        self.plan_goal: Pose2 | None = None
        self.trajectory: Trajectory | None = None
        self.dock_fits = DockFits(self.cfg.dock_drift)  # rear-plane fits of the target, where each was taken
        self._odometry_m = 0.0  # signed path length driven by odometry, forward positive (the fits' arc length)
        self._last_odom: Pose2 | None = None
        self.obstacles_map = np.zeros((0, 2))
        self.obstacles_t = -math.inf
        self.memory = ObstacleMemory(self.cfg.memory)
        self._viewpoint: Pose2 | None = None  # where the next search looks from (map)
        self._viewpoints_used: list[Pose2] = []
        self._given_up_seen = 0  # the machine's give-ups already recorded in given_up
        self.last_percept_t = -math.inf
        self.last_error = ""
        self._state_seen: tuple[State, int] | None = None
        self._scan: _Scan | None = None
        self._move: tuple[JointMove, float] | None = None
        self._phase = ""
        self._phase_t = 0.0
        self._settled = 0.0
        self._retry = False
        self._restages = 0  # staging poses planned again from a refined trolley pose
        self._staging_scanned = False  # the current target's staging scan is done
        self._target_from_panel = False  # the target's pose comes from rear-plane fits: its rear is known
        self._arrive_t: float | None = None
        self._blocked_since: float | None = None  # the dock's way blocked since (refine, dock)
        self._look_at: np.ndarray | None = None  # a remembered point blocking the goal (map), to look at
        self._step_away_from: Pose2 | None = None  # a trolley estimate over the robot's start (map)
        self._grasp_open = self._open_target = (0.0, 0.0, 0.0)
        self._seen_t, self._seen_pose, self._rear_reason = -math.inf, start, ""  # the target, as seen in refine
        self._net_t = -math.inf  # last frame the network ran on
        self._scan_points: list[np.ndarray] = []  # depth points of the current scan, odom
        self.relocalisations: list[dict] = []  # joint targets of the current grasp / opening move
        self._last_pose, self._last_t, self._follow_t0 = start, 0.0, 0.0
        self._joints = (robot.manipulator.lift_range_m[0], robot.manipulator.reach_range_m[0], robot.manipulator.gripper_open_m)

    # -- public -----------------------------------------------------------------------------

    @property
    def state(self) -> State:
        return self.machine.state

    @property
    def done(self) -> bool:
        return self.machine.done

    def pose_in_map(self, odom: Pose2) -> Pose2:
        return self.start.compose(odom)

    def wants_frames(self) -> bool:
        """Whether camera frames are of use now. Holding a trolley on the move, the trolley's
        rear panel, 7 cm from the lens, fills the whole image: there is nothing to see."""
        return not (self.machine.carrying and self.state == State.TRANSPORT)

    def wants_network(self, t: float) -> bool:
        """Whether the frame at ``t`` should go through the network.

        Refine and dock use every frame; scanning and approaching track trolleys at
        ``coarse_network_period_s``; holding a trolley, nothing is detected (depth obstacles only).
        """
        mode = self.network_mode()
        if mode == "off":
            return False
        return mode == "every_frame" or t - self._net_t >= self.cfg.coarse_network_period_s - 1e-6

    def network_mode(self) -> str:
        """The network's duty now, for a perception process of its own (the ROS node):
        ``"every_frame"`` (refine, dock), ``"coarse"`` (every ``coarse_network_period_s``) or
        ``"off"`` (holding, grasping, releasing, backing off: nothing to detect).
        :meth:`wants_network` applies it frame by frame in the twin."""
        if self.machine.carrying or self.state not in (State.OBSERVE, State.SEARCH, State.PLAN, State.APPROACH, State.WAIT, State.REFINE, State.DOCK):
            return "off"
        if self.state in (State.REFINE, State.DOCK) and self._phase != "scan":
            return "every_frame"
        return "coarse"

    def step(self, robot: RobotState, percept: Percept | None) -> RobotCommand:
        """The command for this control period; a failure stops the robot and aborts."""
        if self.done:
            return RobotCommand(0.0, 0.0, None)
        try:
            if self._last_odom is not None:
                # signed: a wheel's scale error turns the robot the other way when it backs up
                step = self._last_odom.inverse().compose(robot.odom)
                self._odometry_m += step.x
            self._last_odom = robot.odom
            pose = self.pose_in_map(robot.odom)
            if percept is not None:
                self._take_in(percept, robot, pose)
            if self.machine.tick(robot.t) in (State.DONE, State.ABORTED):
                return self._halt()
            cmd = self._dispatch(robot, pose)
            if self.machine.given_up > self._given_up_seen:
                # the machine gave the target up: do not take it again, look for another
                self._given_up_seen = self.machine.given_up
                if self.target is not None:
                    self.given_up.append(self.target)
                self.target_id = self.target = None
            return cmd
        except Exception as e:  # noqa: BLE001 - the control path: whatever failed, stop and say why
            self.last_error = f"{type(e).__name__}: {e}"
            self.machine.abort(robot.t, f"executive failed in {self.state.value}: {self.last_error}")
            return self._halt()

    # -- perception -------------------------------------------------------------------------

    def _take_in(self, percept: Percept, robot: RobotState, pose: Pose2) -> None:
        self.last_percept_t = percept.t
        self.obstacles_map = pose.transform_points(percept.obstacles) if len(percept.obstacles) else np.zeros((0, 2))
        self.obstacles_t = percept.t
        self._remember(percept, robot, pose)
        if self._scanning() and len(percept.obstacles):
            self._scan_points.append(robot.odom.transform_points(percept.obstacles[:: self.cfg.scan_point_stride]))
        if not percept.network:
            return
        self._net_t = percept.t
        keep = [k for k, p in enumerate(percept.poses) if p.score >= self.cfg.min_score and self._plausible(p, pose)]
        poses = [percept.poses[k] for k in keep]
        if self.target is not None and self.state == State.REFINE and self._phase == "scan":
            return  # turning: the trolley is mostly out of view; fits resume once we face it again
        if self.target is not None and self.state in (State.DOCK, State.REFINE):
            # at the trolley: its fits go to the dock estimate, and close-range keypoint poses
            # (wheels out of view) would only start stray tracks
            for k in keep:
                p = percept.poses[k]
                in_map = pose.compose(Pose2(p.x_m, p.y_m, p.yaw_rad))
                if math.hypot(in_map.x - self.target.x, in_map.y - self.target.y) >= self.cfg.target_match_m:
                    continue
                self._seen_t, self._seen_pose = percept.t, in_map
                fit = percept.rear_plane[k] if k < len(percept.rear_plane) else None
                if fit is not None and fit.used and fit.lateral_from_plane:
                    self._collect_fit(p, in_map, pose)
                elif fit is not None:
                    self._rear_reason = fit.reason or "the panel's edges were not both seen"
            return
        self.tracker.update(percept.t, poses, robot.odom)
        self._forget_unseen(percept.t, robot.odom)

    def _remember(self, percept: Percept, robot: RobotState, pose: Pose2) -> None:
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
        keep = self._static_map.clearance(pts) > self.cfg.map_explained_m if len(pts) else np.zeros(0, bool)
        if self.machine.carrying and len(pts):
            keep &= ~self._held_frame_points(pts, pose)
        self.memory.add(percept.t, robot.odom.transform_points(base[keep]) if len(pts) else pts, robot.odom.compose(Pose2(cam.x_m, cam.y_m, 0.0)))

    def _scanning(self) -> bool:
        """Whether the robot is turning in place to match its depth to the map."""
        return (self.state in (State.OBSERVE, State.SEARCH) and self._phase != "go") or (self.state == State.REFINE and self._phase == "scan")

    def _forget_unseen(self, t: float, odom: Pose2) -> None:
        """Drop tracks that stand in plain view but have not been detected for a while: the
        trolley was moved (or never was one). A person in front of it only delays its return."""
        cam = self.robot_cfg.camera_mount
        lo, hi = self.cfg.unseen_range_m
        gone = []
        for tr in self.tracker.confirmed():
            q = odom.inverse().transform_points(tr.mean[None, :2])[0] - (cam.x_m, cam.y_m)
            bearing = abs(math.degrees(math.atan2(q[1], q[0])))
            if lo <= math.hypot(*q) <= hi and bearing <= self.cfg.unseen_bearing_deg and t - tr.last_t > self.cfg.unseen_s:
                gone.append(tr.id)
        if gone:
            self.tracker.forget(gone)

    def _plausible(self, p: TrolleyPose, pose: Pose2) -> bool:
        """A trolley stands inside the hall, clear of walls and furniture. (Holding one, the
        network does not run: see ``wants_network``.)"""
        xy = pose.transform_points(np.array([[p.x_m, p.y_m]]))
        return bool(self._static_map.clearance(xy)[0] > self.cfg.min_wall_clearance_m)

    def _collect_fit(self, p: TrolleyPose, in_map: Pose2, pose: Pose2) -> None:
        """Keep a rear-plane fit of the target (both panel edges seen) taken from far enough for
        depth, with the robot's map ``pose`` and odometry path length at the time."""
        cam_x = self.robot_cfg.camera_mount.x_m
        face = -self.trolley_cfg.panel_rear_face_x_m()
        if math.hypot(in_map.x - self.target.x, in_map.y - self.target.y) > self.cfg.refine_match_m:
            return
        if math.hypot(p.x_m - cam_x, p.y_m) - face < self.cfg.dock_refresh_min_m:
            return
        self.dock_fits.add(in_map, pose, self._odometry_m)

    def _track_pose(self, track) -> Pose2:
        return self.start.compose(track.pose)

    def _candidates(self) -> list[tuple[int, Pose2]]:
        out = []
        for tr in self.tracker.confirmed():
            p = self._track_pose(tr)
            if self._in_corral(p) or tr.score < self.cfg.min_track_score:
                continue
            if self._give_ups(p) >= self.cfg.max_give_ups:
                continue
            out.append((tr.id, p))
        return out

    def _give_ups(self, p: Pose2) -> int:
        """How often the trolley at ``p`` (map) was given up."""
        return sum(math.hypot(p.x - g.x, p.y - g.y) < 0.6 for g in self.given_up)

    def _in_corral(self, p: Pose2) -> bool:
        c = self.scene.corral
        q = Pose2(c.pose.xy_m[0], c.pose.xy_m[1], c.pose.yaw).inverse().compose(p)
        m = self.cfg.corral_margin_m
        return -m <= q.x <= c.depth_m + m and abs(q.y) <= c.width_m / 2 + m

    def _target_track(self):
        """The target's track: by id, else the confirmed track nearest its last estimate (tracks
        merge and restart, so the id of a trolley may change while we drive to it)."""
        near, best = None, self.cfg.target_match_m
        for tr in self.tracker.confirmed():
            if tr.id == self.target_id:
                return tr
            if self.target is not None:
                p = self._track_pose(tr)
                d = math.hypot(p.x - self.target.x, p.y - self.target.y)
                if d < best:
                    near, best = tr, d
        if near is not None:
            self.target_id = near.id
        return near

    # -- states -----------------------------------------------------------------------------

    def _entered(self) -> bool:
        """True on the first step in a state (a re-entry into the same state counts)."""
        key = (self.state, len(self.machine.events))
        if key != self._state_seen:
            self._state_seen = key
            self._phase, self._settled, self._arrive_t, self._blocked_since = "", 0.0, None, None
            return True
        return False

    def _dispatch(self, robot: RobotState, pose: Pose2) -> RobotCommand:
        new = self._entered()
        s = self.state
        handler = {
            State.OBSERVE: self._observe,
            State.SEARCH: self._observe,
            State.PLAN: self._plan,
            State.APPROACH: self._follow,
            State.TRANSPORT: self._follow,
            State.WAIT: self._wait,
            State.REFINE: self._refine,
            State.DOCK: self._dock,
            State.GRASP: self._grasp,
            State.RELEASE: self._release,
            State.BACK_OFF: self._back_off,
        }[s]
        return handler(robot, pose, new)

    def _halt(self) -> RobotCommand:
        self.controller.stop()
        return RobotCommand(0.0, 0.0, None)

    def _observe(self, robot: RobotState, pose: Pose2, new: bool) -> RobotCommand:
        """Observe and search: (search only: drive to the viewpoint set by the last scan,) stand,
        turn a full circle, then decide: a trolley found, look again from aside, or none left."""
        if new:
            self._scan, self._scan_points = _Scan(robot.t), []
            self.controller.stop()
            if self.state == State.SEARCH and self._viewpoint is not None:
                self._start_go(robot, pose)
        if self._phase == "go":
            cmd = self._go(robot, pose)
            if cmd is not None:
                return cmd
            self._phase, self._scan, self._scan_points = "", _Scan(robot.t), []
            self.controller.stop()
        if robot.t - self._scan.t0 < self.cfg.observe_still_s:
            return RobotCommand()
        if not self._scan.advance(pose.yaw):
            return RobotCommand(0.0, self.cfg.scan_rate_rad_s)
        self._relocalise(robot.t)
        found = self._candidates()
        if found:
            # the nearest, a trolley given up before (a person stood in the way) only when no other is left
            tid, p = min(found, key=lambda c: (self._give_ups(c[1]), math.hypot(c[1].x - pose.x, c[1].y - pose.y)))
            self.target_id, self.target = tid, p
            self._restages, self._staging_scanned, self._target_from_panel = 0, False, False
            self._viewpoint, self._viewpoints_used = None, []
            self.machine.handle(robot.t, "trolley_found", f"track {tid} at ({p.x:.2f}, {p.y:.2f}) m, yaw {math.degrees(p.yaw):.0f} deg")
            return RobotCommand()
        view = self._next_viewpoint(pose)
        self._viewpoint = view[0] if view is not None else None
        if self.target is not None:  # searching for a target we lost: the machine counts the tries
            where = f"; next look from ({view[0].x:.2f}, {view[0].y:.2f}) m" if view is not None else ""
            self.machine.handle(robot.t, "nothing_seen", f"full turn without a trolley{where}")
        elif view is not None and len(self._viewpoints_used) < self.cfg.max_viewpoints:
            v, occ = view
            self._viewpoints_used.append(v)
            self.machine.handle(robot.t, "view_blocked", f"something {occ.range_m:.1f} m away at ({occ.centre[0]:.2f}, {occ.centre[1]:.2f}) m may hide a trolley: look from ({v.x:.2f}, {v.y:.2f}) m")
        else:
            self._viewpoint = None
            self.machine.handle(robot.t, "none_left", f"{len(self.delivered)} delivered, {len(self._viewpoints_used)} looks from aside")
        return RobotCommand()

    def _next_viewpoint(self, pose: Pose2):
        """A viewpoint behind the nearest occluder of the scan just done, or None."""
        pts = self._remembered_people(also=self.given_up)
        if not len(pts):
            return None
        found = viewpoints(pose, occluders(pts, pose, self.cfg.viewpoint), self._static_map, pts, self._viewpoints_used, self.cfg.viewpoint)
        return found[0] if found else None

    def _start_go(self, robot: RobotState, pose: Pose2) -> None:
        """Plan a path to the viewpoint and follow it (phase ``go``); if none, scan from here."""
        goal, self._viewpoint = self._viewpoint, None
        try:
            path = Planner(self._world(with_target=True), self.plan_cfg).plan(pose, goal, robot_footprint(self.robot_cfg))
        except PlanningError:
            return  # the place to look from is out of reach: look from here
        self.trajectory, self.plan_goal = time_parameterise(path.poses, self.cfg.approach_limits, self.dt), goal
        self._start_follow(robot.t)
        self._last_pose, self._last_t = pose, robot.t
        self._phase = "go"

    def _go(self, robot: RobotState, pose: Pose2) -> RobotCommand | None:
        """A step towards the viewpoint; None once there, blocked, or a trolley came into view."""
        self._last_pose, self._last_t = pose, robot.t
        if self._blocked(pose, robot.t - self._follow_t0) or self._candidates():
            return None
        cmd = self.controller.step(robot.t, (pose.x, pose.y, pose.yaw), robot.twist)
        if self._arrived(robot, pose) is not None:
            return None
        return RobotCommand(cmd.v, cmd.omega)

    def _arrived(self, robot: RobotState, pose: Pose2) -> float | None:
        """Distance (m) to the tracked path's goal once the robot has got there (or the reference
        ended ``arrive_extra_s`` ago); None while still on the way."""
        if not self.controller.tracking_done(robot.t):
            return None
        if self._arrive_t is None:
            self._arrive_t = robot.t
        err = math.hypot(pose.x - self.plan_goal.x, pose.y - self.plan_goal.y)
        return err if err < self.cfg.arrive_tolerance_m or robot.t - self._arrive_t > self.cfg.arrive_extra_s else None

    def _relocalise(self, t: float) -> None:
        """Match the scan's depth points to the map; correct map <- odom when the match is good."""
        if not self._scan_points:
            return
        pts = np.vstack(self._scan_points)
        self._scan_points = []
        movable = [self._track_pose(tr) for tr in self.tracker.tracks] + list(self.delivered)
        keep = np.ones(len(pts), bool)
        in_map = self.start.transform_points(pts)
        for p in movable:  # trolleys are not in the map
            keep &= np.hypot(in_map[:, 0] - p.x, in_map[:, 1] - p.y) > self.cfg.scan_trolley_clear_m
        result = match_scan(self._static_map, pts[keep], self.start, self.cfg.relocalise)
        self.relocalisations.append({"t": round(t, 2), "accepted": result.accepted, "detail": result.describe()})
        # poses kept in the map moved with the old map <- odom: carry them over
        fix = result.map_from_odom.compose(self.start.inverse())
        if self.target is not None:
            self.target = fix.compose(self.target)
        if self.plan_goal is not None and not self.machine.carrying:
            self.plan_goal = fix.compose(self.plan_goal)
        self.start = result.map_from_odom

    def _world(self, with_target: bool) -> WorldMap:
        """The map plus trolleys from the tracker and the remembered depth obstacles."""
        obstacles, rects = self._trolley_obstacles(with_target)
        pts = self._unexplained(self._remembered_points(), rects)
        cells = np.unique(np.round(pts / 0.15).astype(int), axis=0) * 0.15 if len(pts) else np.zeros((0, 2))
        obstacles += [Disc((float(x), float(y)), 0.12, f"depth points at ({x:.2f}, {y:.2f})") for x, y in cells]
        return WorldMap(self.scene, obstacles)

    def _remembered_points(self) -> np.ndarray:
        """The obstacle memory's points in the map ``(M, 2)``."""
        return self.start.transform_points(self.memory.points()) if len(self.memory) else np.zeros((0, 2))

    def _remembered_people(self, also: list[Pose2] = ()) -> np.ndarray:
        """The remembered depth points (map) on none of the trolleys (tracked, delivered, held,
        or at ``also``): people, mostly."""
        return self._unexplained(self._remembered_points(), self._trolley_obstacles(with_target=True)[1] + list(also))

    def _unexplained(self, pts: np.ndarray, rects: list[Pose2]) -> np.ndarray:
        """Depth points (map) that are neither on a trolley at ``rects`` nor on the one we hold."""
        if not len(pts):
            return pts
        free = np.ones(len(pts), bool)
        for p in rects:
            q = p.inverse().transform_points(pts)
            free &= ~((np.abs(q[:, 0]) < self.trolley_cfg.length_m / 2 + 0.15) & (np.abs(q[:, 1]) < self.trolley_cfg.width_m / 2 + 0.15))
        if self.machine.carrying:
            free &= ~self._held_frame_points(pts)
        return pts[free]

    def _trolley_obstacles(self, with_target: bool) -> tuple[list[Rect | Disc], list[Pose2]]:
        """Tracked and delivered trolleys as obstacles (grown by their uncertainty), and their poses."""
        obstacles: list[Rect | Disc] = []
        rects = []
        held = None
        if self.machine.carrying:
            x = trolley_offset_when_held(self.robot_cfg, self.trolley_cfg, self.plan_cfg.dock_gap_m)
            held = self._last_pose.compose(Pose2(x, 0.0, 0.0))
        for tr in self.tracker.confirmed():
            p = self._track_pose(tr)
            if tr.id == self.target_id and not with_target:
                rects.append(p)  # not an obstacle, but its depth points are the trolley's
                continue
            if held is not None and math.hypot(p.x - held.x, p.y - held.y) < 0.8:
                continue  # the trolley in the gripper (its track may have a new id by now)
            if self._in_corral(p) and any(math.hypot(p.x - d.x, p.y - d.y) < self.cfg.corral_track_match_m for d in self.delivered):
                continue  # one we left there: its slot pose (below) is exact, a far view of it is not
            rects.append(p)
            # a trolley is where the track says within its uncertainty: keep clear of all of it
            sigma = math.sqrt(float(np.linalg.eigvalsh(tr.covariance[:2, :2]).max()))
            grow = float(np.clip(2.0 * sigma, self.cfg.trolley_inflate_m[0], self.cfg.trolley_inflate_m[1]))
            label = f"tracked trolley {tr.id} at ({p.x:.2f}, {p.y:.2f}) +- {grow:.2f} m"
            obstacles.append(Rect(p, self.trolley_cfg.length_m + 2 * grow, self.trolley_cfg.width_m + 2 * grow, label))
        for k, d in enumerate(self.delivered):
            rects.append(d)
            obstacles.append(trolley_obstacle(d, self.trolley_cfg, f"the trolley delivered to slot {k + 1}"))
        return obstacles, rects

    def _held_frame_points(self, pts: np.ndarray, pose: Pose2 | None = None) -> np.ndarray:
        """Mask of map points on the trolley the robot holds (at ``pose``, default: last known)."""
        pose = pose or self._last_pose
        x = trolley_offset_when_held(self.robot_cfg, self.trolley_cfg, self.plan_cfg.dock_gap_m)
        q = pose.inverse().transform_points(pts)
        return (np.abs(q[:, 0] - x) < self.trolley_cfg.length_m / 2 + 0.05) & (np.abs(q[:, 1]) < self.trolley_cfg.width_m / 2 + 0.05)

    def _plan(self, robot: RobotState, pose: Pose2, new: bool) -> RobotCommand:
        self._last_pose = pose
        try:
            self.trajectory, self.plan_goal = self._make_plan(pose)
        except PlanningError as e:
            self._look_at = self._blocker_near_goal()
            self._step_away_from = self._track_over_robot(pose) if isinstance(e, StartOccupied) else None
            self.machine.handle(robot.t, "no_path", str(e))
            return self._halt()
        self._start_follow(robot.t)
        goal = self.plan_goal
        self.machine.handle(robot.t, "planned", f"{'transport' if self.machine.carrying else 'approach'} to ({goal.x:.2f}, {goal.y:.2f}) m, {self.trajectory.duration_s:.1f} s")
        return RobotCommand()

    def _track_over_robot(self, pose: Pose2) -> Pose2 | None:
        """The tracked trolley (map) whose uncertainty-grown box takes in the robot at ``pose``.

        The robot stands there, so that estimate is off, as keypoint poses from close by often
        are (0.7-1.7 m, or half a turn, with the wheels out of view): plans cannot leave a start
        inside it, and a better view needs distance."""
        if self.machine.carrying:
            return None
        pts = robot_footprint(self.robot_cfg).in_map(pose)
        for ob, p in zip(*self._trolley_obstacles(with_target=True), strict=True):
            if isinstance(ob, Rect) and ob.label.startswith("tracked trolley") and float(ob.distance(pts).min()) <= self.plan_cfg.clearance_margin_m:
                return p
        return None

    def _blocker_near_goal(self) -> np.ndarray | None:
        """The remembered depth point nearest the staging pose (map), within 1.5 m: what to look
        at while waiting, so the memory learns whether they are still there."""
        if self.machine.carrying or self.target is None:
            return None
        goal = staging_pose(self.target, self.robot_cfg, self.trolley_cfg, self.plan_cfg)
        pts = self._remembered_people()
        if not len(pts):
            return None
        d = np.hypot(pts[:, 0] - goal.x, pts[:, 1] - goal.y)
        return pts[int(np.argmin(d))] if d.min() < 1.5 else None

    def _make_plan(self, pose: Pose2) -> tuple[Trajectory, Pose2]:
        dt = self.dt
        if self.machine.carrying:
            if self.slots_used >= len(self.slots):
                raise PlanningError(f"the corral is full ({len(self.slots)} slots)")
            slot = self.slots[self.slots_used]
            goal = release_pose(slot, self.robot_cfg, self.trolley_cfg, self.plan_cfg)
            finish = slot.inverse().compose(corral_entry(self.scene)).x * -1 + 0.5
            planner = Planner(self._world(with_target=False), self.plan_cfg)
            footprint = transport_footprint(self.robot_cfg, self.trolley_cfg, self.plan_cfg.dock_gap_m)
            path = planner.plan(pose, goal, footprint, straight_finish_m=finish, turning_radius_m=self.cfg.transport_turning_radius_m)
            return time_parameterise(path.poses, self.cfg.transport_limits, dt), goal
        planner = Planner(self._world(with_target=True), self.plan_cfg)
        try:
            path, goal = self._plan_to_staging(planner, pose, self.target)
        except GoalOccupied:
            tr = self._target_track()
            if self._target_from_panel or (tr is not None and tr.method == "rear_plane"):
                raise  # the panel was seen: this is the rear, and something stands behind it
            fixed = Planner(WorldMap(self.scene, self._trolley_obstacles(with_target=True)[0]), self.plan_cfg)
            if fixed.is_free(staging_pose(self.target, self.robot_cfg, self.trolley_cfg, self.plan_cfg), robot_footprint(self.robot_cfg)):
                raise  # only depth points (people) are in the way: wait for them; the side is not in doubt
            # the network mistakes a trolley's front for its rear now and then: a staging pose
            # inside furniture says so; the rear panel will tell at the other side
            flipped = Pose2(self.target.x, self.target.y, float(wrap_angle(self.target.yaw + math.pi)))
            path, goal = self._plan_to_staging(planner, pose, flipped)
            self.target = flipped
        return time_parameterise(path.poses, self.cfg.approach_limits, dt), goal

    def _plan_to_staging(self, planner: Planner, pose: Pose2, trolley: Pose2):
        """A path to the first free staging pose behind ``trolley``: the configured distance,
        then ``staging_fallbacks_m`` in order; GoalOccupied for the configured one when none is free."""
        fp = robot_footprint(self.robot_cfg)
        first = staging_pose(trolley, self.robot_cfg, self.trolley_cfg, self.plan_cfg)
        for d in self.cfg.staging_fallbacks_m:
            if planner.is_free(first, fp):
                break
            goal = staging_pose(trolley, self.robot_cfg, self.trolley_cfg, replace(self.plan_cfg, staging_distance_m=d))
            if planner.is_free(goal, fp):
                return planner.plan(pose, goal, fp), goal
        return planner.plan(pose, first, fp), first

    def _start_follow(self, t: float) -> None:
        self.controller.follow(self.trajectory, t)
        self._follow_t0 = t

    def _blocked(self, pose: Pose2, t_rel: float) -> bool:
        """Whether fresh depth obstacles lie on the path ahead (within the lookahead)."""
        if self._last_t - self.obstacles_t > self.cfg.obstacle_max_age_s or not len(self.obstacles_map):
            return False
        tr = self.trajectory
        pts = self.obstacles_map
        if self.machine.carrying:
            pts = pts[~self._held_frame_points(pts, pose)]
        if not len(pts):
            return False
        k0 = int(np.searchsorted(tr.t, t_rel))
        if k0 >= len(tr.t):
            return False
        ahead = tr.poses[k0:]
        travelled = np.concatenate(([0.0], np.cumsum(np.hypot(*np.diff(ahead[:, :2], axis=0).T))))
        ahead = ahead[travelled <= self.cfg.block_lookahead_m][::4]
        return self._sweep_hit(pts, np.vstack((pose.as_array()[None], ahead)), self.cfg.block_margin_m) is not None

    def _sweep_hit(self, pts: np.ndarray, poses: np.ndarray, margin: float) -> np.ndarray | None:
        """The first of the points ``(N, 2)`` (map) inside the footprint (with a held trolley,
        if any) grown by ``margin`` at any of ``poses (K, 3)`` (map); None if all are clear."""
        b = self.robot_cfg.base
        x_lo, x_hi, hw = -b.length_m / 2 - margin, b.length_m / 2 + margin, b.width_m / 2 + margin
        if self.machine.carrying:
            x_hi = trolley_offset_when_held(self.robot_cfg, self.trolley_cfg, self.plan_cfg.dock_gap_m) + self.trolley_cfg.length_m / 2 + margin
            hw = max(hw, self.trolley_cfg.width_m / 2 + margin)
        if not len(pts):
            return None
        for x, y, yaw in poses:
            q = Pose2(float(x), float(y), float(yaw)).inverse().transform_points(pts)
            inside = (q[:, 0] > x_lo) & (q[:, 0] < x_hi) & (np.abs(q[:, 1]) < hw)
            if np.any(inside):
                return pts[np.argmax(inside)]
        return None

    def _way_blocked_for(self, t: float) -> float:
        """Seconds the dock's way has been blocked, this call included (the clock restarts on a clear check)."""
        if self._blocked_since is None:
            self._blocked_since = t
        return t - self._blocked_since

    def _dock_way_blocked(self, pose: Pose2, points: np.ndarray) -> str:
        """Why the straight drive from ``pose`` to the dock pose is not clear of ``points``
        (map; people, mostly: points on the trolleys are dropped), or "" when it is."""
        goal = dock_pose(self.target, self.robot_cfg, self.trolley_cfg, self.plan_cfg)
        _, rects = self._trolley_obstacles(with_target=True)
        pts = points[self._static_map.clearance(points) > self.cfg.map_explained_m] if len(points) else points
        pts = self._unexplained(pts, rects + [self.target])
        line = np.array([[pose.x + (goal.x - pose.x) * k / 10, pose.y + (goal.y - pose.y) * k / 10, goal.yaw] for k in range(11)])
        hit = self._sweep_hit(pts, line, self.cfg.dock_margin_m)
        return "" if hit is None else f"depth points at ({hit[0]:.2f}, {hit[1]:.2f}) m on the way to the dock pose"

    def _follow(self, robot: RobotState, pose: Pose2, new: bool) -> RobotCommand:
        self._last_pose, self._last_t = pose, robot.t
        t_rel = robot.t - self._follow_t0
        if self._blocked(pose, t_rel):
            self.machine.handle(robot.t, "path_blocked", "an obstacle in depth on the path ahead")
            return self._halt()
        if self.state == State.APPROACH:
            tr = self._target_track()
            if tr is not None:
                seen = self._track_pose(tr)
                if tr.method != "rear_plane" and abs(float(wrap_angle(seen.yaw - self.target.yaw))) > math.pi / 2:
                    # keep our front/rear hypothesis (see _make_plan) until the panel says otherwise
                    seen = Pose2(seen.x, seen.y, float(wrap_angle(seen.yaw + math.pi)))
                self.target = seen
                goal = staging_pose(self.target, self.robot_cfg, self.trolley_cfg, self.plan_cfg)
                shift = math.hypot(goal.x - self.plan_goal.x, goal.y - self.plan_goal.y)
                turn = abs(math.degrees(float(wrap_angle(goal.yaw - self.plan_goal.yaw))))
                far = math.hypot(pose.x - self.plan_goal.x, pose.y - self.plan_goal.y) > self.cfg.replan_min_distance_m
                if far and (shift > self.cfg.replan_shift_m or turn > self.cfg.replan_turn_deg):
                    self.machine.handle(robot.t, "target_moved", f"staging pose moved {shift:.2f} m, {turn:.0f} deg")
                    return self._halt()
        cmd = self.controller.step(robot.t, (pose.x, pose.y, pose.yaw), robot.twist)
        err = self._arrived(robot, pose)
        if err is not None:
            self.trajectory = None
            self.machine.handle(robot.t, "arrived", f"{err:.3f} m from the goal")
            return self._halt()
        return RobotCommand(cmd.v, cmd.omega)

    def _wait(self, robot: RobotState, pose: Pose2, new: bool) -> RobotCommand:
        """Stand for ``wait_s``, then plan again. Blocked on the way to the dock, first back up
        ``make_room_m``: a person who stops for the robot there would otherwise wait for it
        while it waits for them. With no path because a trolley estimate takes in the robot's
        start, first step away from it (``_step_away``)."""
        if new:
            self.controller.stop()
            self._phase_t = robot.t
            last = self.machine.events[-1]
            if last.event == "path_blocked" and last.source in (State.REFINE, State.DOCK) and not self.machine.carrying:
                self._drive_if_clear(robot, _reverse_line(pose, self.cfg.make_room_m), self._remembered_people())
            elif last.event == "no_path" and self._step_away_from is not None:
                self._step_away(robot, pose)
            elif last.event == "no_path" and self._look_at is not None:
                self._phase = "look"
        if self._phase == "make_room":
            cmd = self.controller.step(robot.t, (pose.x, pose.y, pose.yaw), robot.twist)
            if not self.controller.tracking_done(robot.t):
                return RobotCommand(cmd.v, cmd.omega)
            self.controller.stop()
            self._phase, self._phase_t = "", robot.t
        if self._phase == "look":
            # turn to face what blocks the goal: out of view, the memory can only time it out
            cam = pose.compose(Pose2(self.robot_cfg.camera_mount.x_m, self.robot_cfg.camera_mount.y_m, 0.0))
            err = float(wrap_angle(math.atan2(self._look_at[1] - cam.y, self._look_at[0] - cam.x) - pose.yaw))
            if abs(err) > math.radians(10.0) and robot.t - self.machine.entered_t < self.cfg.look_turn_s:
                return RobotCommand(0.0, float(np.clip(1.5 * err, -self.cfg.scan_rate_rad_s, self.cfg.scan_rate_rad_s)))
            self._phase, self._phase_t, self._look_at = "", robot.t, None
        if robot.t - self._phase_t >= self.cfg.wait_s:
            self.machine.handle(robot.t, "wait_over")
        return RobotCommand()

    def _step_away(self, robot: RobotState, pose: Pose2) -> None:
        """Drive ``make_room_m`` straight ahead or back, whichever leaves the trolley estimate
        that takes in the robot, when the map and the remembered depth points allow: the view
        from there is farther, and the next plan starts outside that estimate's box."""
        c = self._step_away_from
        ahead = math.cos(pose.yaw) * (pose.x - c.x) + math.sin(pose.yaw) * (pose.y - c.y) >= 0.0
        # every remembered point counts here, the trolley's own too: the estimate is off
        self._drive_if_clear(robot, _straight_line(pose, self.cfg.make_room_m if ahead else -self.cfg.make_room_m), self._remembered_points(), first=1)
        self._step_away_from = None

    def _drive_if_clear(self, robot: RobotState, line: np.ndarray, pts: np.ndarray, first: int = 0) -> None:
        """Follow the straight ``line (K, 3)`` (map) at back-off limits (phase ``make_room``) when
        the depth points ``pts (N, 2)`` clear its poses from ``first`` on and the map its end."""
        if self._sweep_hit(pts, line[first:], self.cfg.block_margin_m) is None and Planner(self._static_map, self.plan_cfg).is_free(Pose2(*line[-1]), robot_footprint(self.robot_cfg)):
            self.trajectory, self.plan_goal = time_parameterise(line, self.cfg.back_off_limits, self.dt), Pose2(*line[-1])
            self._start_follow(robot.t)
            self._phase = "make_room"

    def _refine(self, robot: RobotState, pose: Pose2, new: bool) -> RobotCommand:
        if new:
            self.controller.stop()
            self.dock_fits.clear()
            self._seen_t, self._seen_pose, self._rear_reason = -math.inf, self.target, "no fit tried"
            if self.cfg.scan_at_staging and not self._staging_scanned:
                self._staging_scanned = True
                self._phase, self._scan, self._scan_points = "scan", _Scan(robot.t), []
        if self._phase == "scan":
            if not self._scan.advance(pose.yaw):
                return RobotCommand(0.0, self.cfg.scan_rate_rad_s)
            self._relocalise(robot.t)
            self._phase, self._phase_t = "", robot.t
            self.controller.stop()
            return RobotCommand()
        t_fit = max(self.machine.entered_t, self._phase_t)  # the fits' clock starts once we face the trolley
        if len(self.dock_fits) >= self.cfg.refine_samples:
            self.target = self.dock_fits.estimate(self._odometry_m, (pose.x, pose.y)).target  # standing: the average
            self._target_from_panel = True
            off = staging_pose(self.target, self.robot_cfg, self.trolley_cfg, self.plan_cfg).inverse().compose(pose)
            where = f"trolley at ({self.target.x:.3f}, {self.target.y:.3f}) m, {math.degrees(self.target.yaw):.1f} deg; robot {off.y * 100:+.1f} cm, {math.degrees(off.yaw):+.1f} deg off its axis"
            if (abs(off.y) > self.cfg.restage_lateral_m or abs(math.degrees(off.yaw)) > self.cfg.restage_yaw_deg) and self._restages < self.cfg.max_restages:
                self._restages += 1
                self.machine.handle(robot.t, "target_moved", f"refined: {where}: stage again")
                return RobotCommand()
            if self._way_held(robot, pose):
                return RobotCommand()
            self.machine.handle(robot.t, "refined", f"{len(self.dock_fits)} rear-plane fits, {where}")
            return RobotCommand()
        if robot.t - t_fit > self.cfg.refine_restage_s:
            # someone between the robot and the trolley hides it (a walker stops for the robot
            # there): that is a blocked way, not a lost trolley; make room for them to pass
            if self._way_held(robot, pose):
                return RobotCommand()
            if robot.t - self._seen_t > 1.0:
                self.machine.handle(robot.t, "target_lost", "no detection of the target at the staging pose")
            else:
                self.target = self._seen_pose
                self.machine.handle(robot.t, "target_moved", f"no rear-plane fit from here ({self._rear_reason}): new staging pose from the keypoint estimate")
        return RobotCommand()

    def _way_held(self, robot: RobotState, pose: Pose2) -> bool:
        """Whether refine must hold because remembered points block the drive to the dock pose:
        True while it waits for them (``dock_way_wait_s``) and once it has reported ``path_blocked``."""
        why = self._dock_way_blocked(pose, self._remembered_points())
        if not why:
            self._blocked_since = None
            return False
        if self._way_blocked_for(robot.t) > self.cfg.dock_way_wait_s:
            self.machine.handle(robot.t, "path_blocked", f"{why} for {self.cfg.dock_way_wait_s:.0f} s")
        return True  # someone passing, most likely: wait here for the way to clear

    def _dock(self, robot: RobotState, pose: Pose2, new: bool) -> RobotCommand:
        if new:
            self.controller.stop()
        drift = None
        if len(self.dock_fits):
            # the fits carried to where odometry will stand at the dock pose (one fixed-point step:
            # the dock pose moves by millimetres with the target)
            goal = dock_pose(self.target, self.robot_cfg, self.trolley_cfg, self.plan_cfg)
            drift = self.dock_fits.estimate(self._odometry_m + pose.inverse().compose(goal).x, (goal.x, goal.y))
            self.target = drift.target
        goal = dock_pose(self.target, self.robot_cfg, self.trolley_cfg, self.plan_cfg)
        if robot.t - self.obstacles_t <= self.cfg.obstacle_max_age_s and len(self.obstacles_map):
            why = self._dock_way_blocked(pose, self.obstacles_map)
            if why and self._way_blocked_for(robot.t) > self.cfg.dock_way_wait_s:
                self.machine.handle(robot.t, "path_blocked", f"{why} for {self.cfg.dock_way_wait_s:.0f} s")
                return self._halt()
            if why:
                self._settled = 0.0
                return self._halt()
            self._blocked_since = None
        self.controller.dock((goal.x, goal.y, goal.yaw))
        cmd = self.controller.step(robot.t, (pose.x, pose.y, pose.yaw), robot.twist)
        still = abs(cmd.v) < 0.01 and abs(cmd.omega) < 0.02 and abs(robot.twist[0]) < 0.01
        self._settled = self._settled + self.dt if still else 0.0
        if self._settled >= self.cfg.dock_settle_s:
            err = goal.inverse().compose(pose)
            detail = f"{err.x * 1000:+.1f} mm along, {err.y * 1000:+.1f} mm across, {math.degrees(err.yaw):+.2f} deg (odometry)"
            if drift is not None and drift.turn_rad_per_m:
                detail += f"; odometry heading drift from {drift.fits} fits: {math.degrees(drift.turn_rad_per_m):+.2f} deg/m"
            self.controller.stop()
            ok = abs(err.x) <= self.cfg.dock_tolerance_m and abs(err.y) <= self.cfg.dock_tolerance_m and abs(math.degrees(err.yaw)) <= self.cfg.dock_tolerance_deg
            self.machine.handle(robot.t, "docked" if ok else "dock_out_of_tolerance", detail)
            self._retry = not ok
            return RobotCommand()
        return RobotCommand(cmd.v, cmd.omega)

    # -- manipulator ------------------------------------------------------------------------

    def _joint_command(self, robot: RobotState, target: tuple[float, float, float]) -> tuple[tuple[float, float, float], bool]:
        """Position targets along a Ruckig move to ``target``; True once the move has ended."""
        if self._move is None or self._move[0].target != target:
            self._move = (plan_move(robot.joints, target, self.robot_cfg.manipulator), robot.t)
        move, t0 = self._move
        self._joints = move.at(robot.t - t0)
        return self._joints, robot.t - t0 >= move.duration_s

    def _grasp(self, robot: RobotState, pose: Pose2, new: bool) -> RobotCommand:
        m = self.robot_cfg.manipulator
        if new:
            self._move = None
            bar = pose.inverse().compose(self.target).transform_points(np.array([self.trolley_cfg.grasp_feature_m[:2]]))[0]
            reach = bar[0] - self.robot_cfg.base.length_m / 2 - m.finger_length_m
            lift = self.trolley_cfg.grasp_feature_m[2]
            if abs(bar[1]) > self.cfg.grasp_lateral_max_m or not m.reach_range_m[0] <= reach <= m.reach_range_m[1]:
                self._retry = True
                self.machine.handle(robot.t, "grasp_refused", f"grasp bar at {bar[0]:.3f} m ahead, {bar[1] * 1000:+.1f} mm across: out of the gripper's reach")
                return RobotCommand(joints=self._joints)
            self._grasp_open = (float(np.clip(lift, *m.lift_range_m)), float(reach), m.gripper_open_m)
            self._phase = "reach"
        if self._phase == "reach":
            joints, finished = self._joint_command(robot, self._grasp_open)
            if finished:
                self._phase, self._phase_t = "close", robot.t
            return RobotCommand(joints=joints)
        closed = (self._grasp_open[0], self._grasp_open[1], 0.0)
        joints, finished = self._joint_command(robot, closed)
        if robot.grasp == "holding":
            # the trolley leaves with us: its tracks would otherwise stay where it stood
            here = self.start.inverse().compose(self.target)
            self.tracker.forget_near(np.array([here.x, here.y]), self.cfg.target_match_m)
            self.memory.forget_near(np.array([[here.x, here.y]]), 0.7)
            self.machine.handle(robot.t, "held", f"reach {closed[1] * 1000:.0f} mm")
        elif robot.grasp == "refused" or (finished and robot.t - self._phase_t > self.cfg.grasp_settle_s + self._move[0].duration_s):
            self._retry = True
            self.machine.handle(robot.t, "grasp_refused", "the gripper closed on nothing")
        return RobotCommand(joints=joints)

    def _release(self, robot: RobotState, pose: Pose2, new: bool) -> RobotCommand:
        m = self.robot_cfg.manipulator
        if new:
            self._move = None
            self.controller.stop()
            self._open_target = (float(self._joints[0]), m.reach_range_m[0], m.gripper_open_m)  # fixed for the whole move
        joints, finished = self._joint_command(robot, self._open_target)
        if finished and robot.grasp == "open":
            self.delivered.append(self.slots[self.slots_used])
            self.slots_used += 1
            self.target_id = self.target = None
            self.machine.handle(robot.t, "released", f"slot {self.slots_used} of {len(self.slots)}")
        return RobotCommand(joints=joints)

    def _back_off(self, robot: RobotState, pose: Pose2, new: bool) -> RobotCommand:
        m = self.robot_cfg.manipulator
        if new:
            self._move = None
            self._phase = "retract"
            self.controller.stop()
            self._open_target = (float(self._joints[0]), m.reach_range_m[0], m.gripper_open_m)
        if self._phase == "retract":
            joints, finished = self._joint_command(robot, self._open_target)
            if finished and robot.grasp == "open":
                back = pose.compose(Pose2(-self.cfg.back_off_m, 0.0, 0.0))
                line = _reverse_line(pose, self.cfg.back_off_m)
                self.trajectory, self.plan_goal = time_parameterise(line, self.cfg.back_off_limits, self.dt), back
                self._start_follow(robot.t)
                self._phase = "reverse"
            return RobotCommand(joints=joints)
        cmd = self.controller.step(robot.t, (pose.x, pose.y, pose.yaw), robot.twist)
        if self.controller.tracking_done(robot.t):
            if self._arrive_t is None:
                self._arrive_t = robot.t
            err = math.hypot(pose.x - self.plan_goal.x, pose.y - self.plan_goal.y)
            if err < 0.05 or robot.t - self._arrive_t > 2.0:
                self.controller.stop()
                retry, self._retry = self._retry, False
                self.machine.handle(robot.t, "backed_off_retry" if retry else "backed_off_empty", f"{err:.3f} m from the back-off pose")
                return RobotCommand()
        return RobotCommand(cmd.v, cmd.omega)
