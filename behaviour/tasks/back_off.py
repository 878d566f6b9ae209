"""Back off: open and retract, then reverse from the dock gap to the staging distance."""

from __future__ import annotations

from enum import Enum

from trolleybot.behaviour.executive_config import GRIPPER_OPEN, RobotCommand, RobotState
from trolleybot.behaviour.tasks.context import Arrival, MissionContext, Outcome, Task
from trolleybot.behaviour.tasks.manipulator import JointMover, opened
from trolleybot.control.collision import straight_line


class BackOffPhase(Enum):
    RETRACT = "retract"
    REVERSE = "reverse"


class BackOff(Task):
    """Events: ``backed_off_retry`` (a dock or grasp failed: dock again), ``backed_off_empty``."""

    def __init__(self) -> None:
        self.phase = BackOffPhase.RETRACT
        self.mover = JointMover()
        self.arrival = Arrival()
        self.open_at = (0.0, 0.0, 0.0)

    def enter(self, ctx: MissionContext, robot: RobotState) -> None:
        self.mover.reset()
        self.arrival.reset()
        self.phase = BackOffPhase.RETRACT
        ctx.controller.stop()
        self.open_at = opened(ctx)

    def step(self, ctx: MissionContext, robot: RobotState) -> Outcome:
        pose, cfg = ctx.pose, ctx.cfg
        if self.phase is BackOffPhase.RETRACT:
            joints, finished = self.mover.command(ctx, robot, self.open_at)
            if finished and robot.grasp in GRIPPER_OPEN:
                ctx.follow_line(straight_line(pose, -cfg.back_off_m), robot.t)
                self.phase = BackOffPhase.REVERSE
            return RobotCommand(joints=joints), None
        cmd = ctx.controller.step(robot.t, (pose.x, pose.y, pose.yaw), robot.twist)
        err = self.arrival.check(ctx, robot, pose, cfg.back_off_tolerance_m, cfg.back_off_extra_s)
        if err is None:
            return RobotCommand(cmd.v, cmd.omega), None
        ctx.controller.stop()
        retry, ctx.retry = ctx.retry, False
        return RobotCommand(), ("backed_off_retry" if retry else "backed_off_empty", f"{err:.3f} m from the back-off pose")
