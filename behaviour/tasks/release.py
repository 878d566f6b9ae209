"""Release: open the gripper and retract the reach in the corral slot; the slot is then filled."""

from __future__ import annotations

from trolleybot.behaviour.executive_config import GRIPPER_OPEN, RobotCommand, RobotState
from trolleybot.behaviour.tasks.context import MissionContext, Outcome, Task, TrolleyOutcome
from trolleybot.behaviour.tasks.manipulator import JointMover, opened


class Release(Task):
    """Event: ``released``."""

    def __init__(self) -> None:
        self.mover = JointMover()
        self.open_at = (0.0, 0.0, 0.0)  # fixed for the whole move (m)

    def enter(self, ctx: MissionContext, robot: RobotState) -> None:
        self.mover.reset()
        ctx.controller.stop()
        self.open_at = opened(ctx)

    def step(self, ctx: MissionContext, robot: RobotState) -> Outcome:
        joints, finished = self.mover.command(ctx, robot, self.open_at)
        if finished and robot.grasp in GRIPPER_OPEN:
            slot = ctx.slots[ctx.slots_used]
            ctx.world.delivered.append(slot)
            ctx.outcomes.append(TrolleyOutcome(ctx.target_id if ctx.target_id is not None else -1, "delivered", slot=slot))
            ctx.slots_used += 1
            ctx.target_id = ctx.target = None
            return RobotCommand(joints=joints), ("released", f"slot {ctx.slots_used} of {len(ctx.slots)}")
        return RobotCommand(joints=joints), None
