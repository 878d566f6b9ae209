"""The executive's inputs, outputs and settings: ``RobotState``, ``RobotCommand``, ``ExecutiveConfig``.

``config/executive.yaml`` holds every value with its reason; the tasks (``tasks/``) and the
components they share (``planning/world_model.py``, ``docking.py``) read them from here.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from trolleybot.behaviour.dock_fits import DockDriftConfig
from trolleybot.behaviour.state_machine import MachineConfig
from trolleybot.config import ConfigError, config_path, load, quantity
from trolleybot.control.mpc import check_within, load_control
from trolleybot.frames import Pose2
from trolleybot.planning.profile import ProfileLimits
from trolleybot.planning.viewpoints import ViewpointConfig
from trolleybot.planning.world_model import WorldModelConfig

# What the grasp switch reports. ``in_jaws``: the gripper is open and something breaks the beam
# across its jaws' tips (the grasp bar, reached blind); the jaws are open in both of the first two.
GRASP_STATES = ("open", "in_jaws", "closing", "holding", "refused")
GRIPPER_OPEN = ("open", "in_jaws")


@dataclass(frozen=True)
class RobotState:
    """What the robot senses now.

    Attributes
    ----------
    t : s
    odom : base_link in odom (odom = base_link at the start)
    twist : (v m/s, omega rad/s) measured
    joints : (lift, reach, gripper) m, measured
    grasp : the grasp switch, one of ``GRASP_STATES``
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

    The nested configs are the components' own: the world model (with the tracker, the obstacle
    memory and the map match), the viewpoint search, the dock drift and the state machine's
    recovery limits.
    """

    observe_still_s: float = quantity("s", ge=0)  # stand and look before turning
    coarse_network_period_s: float = quantity("s", ge=0)  # network period while scanning and approaching
    scan_rate_rad_s: float = quantity("rad/s", gt=0)  # turning in place while scanning
    approach_limits: ProfileLimits
    transport_limits: ProfileLimits
    transport_turning_radius_m: float = quantity("m", gt=0)
    back_off_limits: ProfileLimits
    replan_shift_m: float = quantity("m", gt=0)  # the target's staging pose moved this much: plan again
    replan_turn_deg: float = quantity("deg", gt=0)
    replan_min_distance_m: float = quantity("m", ge=0)  # closer than this the dock corrects instead
    track_fresh_s: float = quantity("s", gt=0)  # the target's track measured within this: news for the approach
    keypoint_min_range_m: float = quantity("m", ge=0)  # camera to the target's estimate: closer, the approach keeps its estimate
    keypoint_max_bearing_deg: float = quantity("deg", gt=0, le=180)  # the target's estimate this far off the camera's axis: the approach keeps its estimate
    arrive_tolerance_m: float = quantity("m", gt=0)  # end of a tracked path: close enough to the goal
    arrive_extra_s: float = quantity("s", ge=0)  # after the reference ends, time to catch up with it
    block_lookahead_m: float = quantity("m", gt=0)  # path ahead checked against depth obstacles
    block_margin_m: float = quantity("m", ge=0)  # around the footprint
    obstacle_max_age_s: float = quantity("s", gt=0)  # depth points older than this are not trusted
    blocker_search_m: float = quantity("m", ge=0)  # no path: the remembered point or other track nearest the goal within this is looked at
    look_gain_per_s: float = quantity("1/s", gt=0)  # turn rate per rad of heading error while turning to look
    look_aligned_deg: float = quantity("deg", gt=0)  # facing the blocker within this: done turning
    dock_margin_m: float = quantity("m", ge=0)  # staging -> dock drive clear of depth points by this
    dock_way_wait_s: float = quantity("s", ge=0)  # that drive blocked: wait this long, then plan again
    dock_way_still_s: float = quantity("s", ge=0)  # ... or this long, when what blocks it stands still (waiting for the robot)
    dock_way_still_m: float = quantity("m", ge=0)  # standing still: its nearest point on the way moves less than this
    make_room_m: float = quantity("m", ge=0)  # after that wait, back up this far; also the step away from a trolley estimate over the robot
    look_turn_s: float = quantity("s", ge=0)  # no path: turn this long at most to face the blocker
    make_room_near_m: float = quantity("m", ge=0)  # no path, the blocker this near the robot: then back away from it make_room_m
    wait_s: float = quantity("s", ge=0)  # in wait, before planning again
    staging_fallbacks_m: tuple[float, ...] = quantity("m", gt=0)  # staging distances tried when the configured one is occupied
    same_trolley_m: float = quantity("m", gt=0)  # estimates this close are one trolley (for the staging poses found blind)
    same_view_deg: float = quantity("deg", gt=0, le=90)  # ... and yaws this close see it from the same staging pose
    viewpoint: ViewpointConfig
    max_viewpoints: int = quantity("", ge=0)  # looks from aside before "no trolley left"
    refine_samples: int = quantity("", ge=1)  # rear-plane fits averaged at the staging pose
    scan_at_staging: bool  # a full turn matched to the map at the staging pose before the first dock
    refine_restage_s: float = quantity("s", gt=0)  # no fit this long (since the last one): plan a new staging pose
    restage_lateral_m: float = quantity("m", gt=0)  # the robot this far off the refined axis: stage again
    restage_yaw_deg: float = quantity("deg", gt=0)
    max_restages: int = quantity("", ge=0)  # per trolley
    dock_capture_lateral_m: float = quantity("m", gt=0)  # the robot this far off the refined axis never docks: it stages again
    dock_capture_yaw_deg: float = quantity("deg", gt=0)
    arrival_restage_m: float = quantity("m", gt=0)  # arrived, the estimate's staging pose this far away: stage again before fitting
    refine_seen_s: float = quantity("s", gt=0)  # no fit, but the target detected within this: stage again from its pose
    refine_match_m: float = quantity("m", gt=0)  # a fit belongs to the target within this distance
    dock_refresh_min_m: float = quantity("m", ge=0)  # camera to panel: closer, depth is too near to fit
    dock_tolerance_m: float = quantity("m", gt=0)  # odometry against the refined dock pose, to grasp
    dock_tolerance_deg: float = quantity("deg", gt=0)
    dock_settle_s: float = quantity("s", ge=0)
    dock_still_m_s: float = quantity("m/s", gt=0)  # commanded and measured speed below this counts as standing
    dock_still_rad_s: float = quantity("rad/s", gt=0)  # and commanded turn rate
    dock_drift: DockDriftConfig  # the dock target carried through odometry drift (dock_fits.py)
    grasp_lateral_max_m: float = quantity("m", gt=0)  # grasp bar off the gripper axis beyond this: do not try
    grasp_settle_s: float = quantity("s", ge=0)  # after closing, time for the switch to say holding
    grasp_search_m: float = quantity("m", gt=0)  # the jaw beam is sought from this short of the bar's estimate to this beyond it
    grasp_search_speed_m_s: float = quantity("m/s", gt=0)  # reach speed while seeking it
    back_off_m: float = quantity("m", ge=0)  # from the dock gap back to the staging distance
    back_off_tolerance_m: float = quantity("m", gt=0)  # backed off: this close to the back-off pose
    back_off_extra_s: float = quantity("s", ge=0)  # or this long after the reference ended
    corral_run_in_m: float = quantity("m", ge=0)  # the straight finish into a slot starts this far outside the corral entry
    world: WorldModelConfig  # tracks, depth memory, the map match (planning/world_model.py)
    machine: MachineConfig


def load_executive(path: str | Path | None = None) -> ExecutiveConfig:
    """``config/executive.yaml`` (or ``path``), each leg's reference profile checked against the
    MPC's bounds (``config/control.yaml``), themselves checked against the drive limits."""
    file = path or config_path("executive.yaml")
    cfg = load(ExecutiveConfig, file)
    mpc = load_control().mpc
    for name in ("approach_limits", "transport_limits", "back_off_limits"):
        try:
            check_within(name, getattr(cfg, name), mpc)
        except ConfigError as e:
            raise e.in_file(file) from None
    return cfg
