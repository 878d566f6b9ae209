"""The mission executive: updates the context, ticks the state machine, steps the state's task.

One ``MissionExecutive.step(robot, percept)`` per control period: it takes what the robot
senses (odometry, joints, the grasp switch) and, on camera frames, what perception made of them
(``Percept``, base_link), and returns the command to send. It never sees ground truth: the only
thing it is told about the world is the scene's map (hall, furniture, corral) and the robot's
start pose in it, from which odometry carries on (``WorldModel`` corrects map <- odom by
matching scans to the map).

Who does what:

- ``state_machine.py``: the states, the transitions and the recovery rules (pure, table-driven);
- ``tasks/``: one task per state (observe, plan, follow, wait, refine, dock, grasp, release,
  back off), each reporting at most one event per step;
- ``tasks/context.py``: ``MissionContext``, the blackboard the tasks share;
- ``planning/world_model.py``: tracker, obstacle memory, map <- odom, delivered and given-up trolleys;
- ``docking.py``: the trolley as a dock (staging and dock poses, rear-plane fits, the grasp);
- ``control/collision.py``: footprint sweeps against depth points.

Any exception inside a step stops the robot (zero twist, manipulator held) and aborts the mission
with the reason: nothing is left moving. ``telemetry()`` is the read-only view for the mission
loop, the fault injection and the ROS node.
"""

from __future__ import annotations

import numpy as np

from trolleybot.behaviour.docking import TrolleyDock
from trolleybot.behaviour.executive_config import ExecutiveConfig, RobotCommand, RobotState, load_executive
from trolleybot.behaviour.state_machine import MissionMachine, State
from trolleybot.behaviour.tasks import MissionContext, ObservePhase, RefinePhase, Task, TrolleyOutcome, make_tasks
from trolleybot.behaviour.telemetry import MissionTelemetry
from trolleybot.control.collision import SweepChecker
from trolleybot.control.controller import MotionController
from trolleybot.frames import Pose2
from trolleybot.perception.pipeline import Percept
from trolleybot.planning.poses import corral_slots
from trolleybot.planning.world_model import WorldModel
from trolleybot.settings import PlanningConfig, RobotConfig, SceneConfig, TrolleyConfig

__all__ = ["ExecutiveConfig", "MissionExecutive", "MissionTelemetry", "RobotCommand", "RobotState", "load_executive"]

_NETWORK_STATES = (State.OBSERVE, State.SEARCH, State.PLAN, State.APPROACH, State.WAIT, State.REFINE, State.DOCK)


class MissionExecutive:
    """Runs one mission: collect every trolley it finds and bring it to the corral.

    Parameters
    ----------
    scene : the map (hall, furniture, corral); its trolleys and people are not read
    start : the robot's start pose in the map
    control_dt_s : the control period, s
    cfg : default ``config/executive.yaml``
    wanted : trolleys to deliver before the mission ends (None: every one it finds)
    """

    def __init__(
        self, scene: SceneConfig, start: Pose2, robot: RobotConfig, trolley: TrolleyConfig, planning: PlanningConfig, control_dt_s: float, cfg: ExecutiveConfig | None = None, wanted: int | None = None
    ) -> None:
        if wanted is not None and wanted < 1:
            raise ValueError(f"wanted must be 1 or more trolleys (None: every one), got {wanted}")
        cfg = cfg or load_executive()
        checker = SweepChecker(robot, trolley, planning)
        m = robot.manipulator
        self.ctx = MissionContext(
            scene=scene,
            robot_cfg=robot,
            trolley_cfg=trolley,
            plan_cfg=planning,
            cfg=cfg,
            dt=control_dt_s,
            machine=MissionMachine(cfg.machine),
            world=WorldModel(scene, start, robot, trolley, planning, cfg.world),
            dock=TrolleyDock(robot, trolley, planning, cfg, checker),
            checker=checker,
            controller=MotionController(),
            slots=corral_slots(scene, trolley, planning),
            wanted=wanted,
            pose=start,
            joints=(m.lift_range_m[0], m.reach_range_m[0], m.gripper_open_m),
            last_pose=start,
        )
        self.machine = self.ctx.machine
        self.tasks = make_tasks()
        self.last_error = ""
        self._active: Task = self.tasks[State.OBSERVE]  # the task stepped last (its phase schedules the network)
        self._entered: tuple[State, int] | None = None  # (state, events) when the active task was entered
        self._net_t = float("-inf")  # last frame the network ran on
        self._last_odom: Pose2 | None = None
        self._given_up_seen = 0  # the machine's give-ups already recorded

    # -- queries ----------------------------------------------------------------------------

    @property
    def state(self) -> State:
        return self.machine.state

    @property
    def done(self) -> bool:
        return self.machine.done

    def pose_in_map(self, odom: Pose2) -> Pose2:
        return self.ctx.world.pose_in_map(odom)

    def wants_frames(self) -> bool:
        """Whether camera frames are of use now. Holding a trolley on the move, the trolley's
        rear panel, 7 cm from the lens, fills the whole image: there is nothing to see."""
        return not (self.machine.carrying and self.state == State.TRANSPORT)

    def wants_network(self, t: float) -> bool:
        """Whether the frame at ``t`` should go through the network (see :meth:`network_mode`)."""
        mode = self.network_mode()
        if mode == "off":
            return False
        return mode == "every_frame" or t - self._net_t >= self.ctx.cfg.coarse_network_period_s - 1e-6

    def network_mode(self) -> str:
        """The network's duty now, for a perception process of its own (the ROS node):
        ``"every_frame"`` (refine, dock), ``"coarse"`` (every ``coarse_network_period_s``: scanning,
        approaching) or ``"off"`` (holding, grasping, releasing, backing off: nothing to detect)."""
        if self.machine.carrying or self.state not in _NETWORK_STATES:
            return "off"
        if self.state in (State.REFINE, State.DOCK) and self._active.phase is not RefinePhase.SCAN:
            return "every_frame"
        return "coarse"

    def panel_cue(self, odom: Pose2) -> Pose2 | None:
        """Where the target trolley stands seen from the robot at odometry ``odom`` (base_link),
        while the robot refines or docks on it facing it; else None. Perception fits the rear
        panel there when the network finds no trolley (``Perception.process``'s ``cue``): close
        in, the handle and wheels leave the image half a metre before the panel does."""
        ctx = self.ctx
        if ctx.target is None or ctx.carrying or self.state not in (State.REFINE, State.DOCK) or self._active.phase is RefinePhase.SCAN:
            return None
        return ctx.world.pose_in_map(odom).inverse().compose(ctx.target)

    def _scanning(self) -> bool:
        """Whether the robot is turning in place to match its depth to the map."""
        phase = self._active.phase
        return (self.state in (State.OBSERVE, State.SEARCH) and phase is not ObservePhase.GO) or (self.state == State.REFINE and phase is RefinePhase.SCAN)

    def obstacle_memory(self) -> np.ndarray:
        """``(M, 2)`` remembered depth points the map does not explain (map frame; for display)."""
        return self.ctx.world.remembered_points()

    def telemetry(self) -> MissionTelemetry:
        ctx, w = self.ctx, self.ctx.world
        tracks = w.tracker.confirmed()
        return MissionTelemetry(
            state=self.state,
            done=self.done,
            abort_reason=self.machine.abort_reason,
            events=tuple(self.machine.events),
            delivered=len(w.delivered),
            tracks_odom=tuple(tr.pose for tr in tracks),
            track_ids=tuple(tr.id for tr in tracks),
            target_id=ctx.target_id,
            map_from_odom=w.start,
            target=ctx.target,
            trajectory=ctx.trajectory,
            relocalisations=tuple(w.relocalisations),
            network_mode=self.network_mode(),
            last_error=self.last_error,
            outcomes=tuple(ctx.outcomes),
        )

    # -- commands ---------------------------------------------------------------------------

    def abort(self, t: float, reason: str) -> None:
        """End the mission now (an operator's cancel, a time limit); the next step halts."""
        self.machine.abort(t, reason)

    def step(self, robot: RobotState, percept: Percept | None) -> RobotCommand:
        """The command for this control period; a failure stops the robot and aborts."""
        if self.done:
            return RobotCommand(0.0, 0.0, None)
        ctx = self.ctx
        try:
            if self._last_odom is not None:
                # signed: a wheel's scale error turns the robot the other way when it backs up
                ctx.odometry_m += self._last_odom.inverse().compose(robot.odom).x
            self._last_odom = robot.odom
            ctx.pose = ctx.world.pose_in_map(robot.odom)
            if percept is not None:
                self._take_in(percept, robot)
            if self.machine.tick(robot.t) in (State.DONE, State.ABORTED):
                return ctx.halt()
            key = (self.state, len(self.machine.events))
            if key != self._entered:  # a new state, or the same one entered again
                self._entered, self._active = key, self.tasks[self.state]
                self._active.enter(ctx, robot)
            cmd, event = self._active.step(ctx, robot)
            if event is not None:
                self.machine.handle(robot.t, *event)
            if self.machine.given_up > self._given_up_seen:
                # the machine gave the target up: do not take it again, look for another
                self._given_up_seen = self.machine.given_up
                if ctx.target is not None:
                    ctx.world.given_up.append(ctx.target)
                    last = self.machine.events[-1]
                    ctx.outcomes.append(TrolleyOutcome(ctx.target_id if ctx.target_id is not None else -1, "given_up", last.detail, cause=last.event))
                ctx.target_id = ctx.target = None
            return cmd
        except Exception as e:  # noqa: BLE001 - the control path: whatever failed, stop and say why
            self.last_error = f"{type(e).__name__}: {e}"
            self.machine.abort(robot.t, f"executive failed in {self.state.value}: {self.last_error}")
            return ctx.halt()

    def _take_in(self, percept: Percept, robot: RobotState) -> None:
        """A percept: depth into the world model; detections to the tracker, or, at the target
        (refine, dock), to the dock's fits."""
        ctx = self.ctx
        ctx.world.take_depth(percept, robot.odom, ctx.pose, ctx.pose if ctx.carrying else None, self._scanning())
        if not percept.network:
            return
        self._net_t = percept.t
        keep = ctx.world.plausible(percept, ctx.pose)
        if ctx.target is not None and self.state == State.REFINE and self._active.phase is RefinePhase.SCAN:
            return  # turning: the trolley is mostly out of view; fits resume once we face it again
        if ctx.target is not None and self.state in (State.DOCK, State.REFINE):
            # at the trolley: its fits go to the dock estimate, and close-range keypoint poses
            # (wheels out of view) would only start stray tracks
            ctx.dock.take_fits(percept.t, percept, keep, ctx.pose, ctx.target, ctx.odometry_m)
            return
        ctx.world.track(percept.t, percept, keep, robot.odom)
