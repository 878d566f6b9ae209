"""Scenes shared by the twin tests, built from the default hall with chosen contents."""

from __future__ import annotations

import dataclasses

from trolleybot.settings import PersonConfig, Pose2Config, SceneConfig, TrolleyPlacement, load_scene

ROBOT_START = (-7.5, 0.0)


def scene_with(
    trolleys: list[tuple[float, float, float]] = (),
    people: list[tuple[float, float]] = (),
    state: str = "idle",
    robot_yaw_deg: float = 0.0,
) -> SceneConfig:
    """The default hall with the robot at ``ROBOT_START`` facing +x, and only the given
    trolleys ``(x, y, yaw_deg)`` and standing people ``(x, y)``."""
    base = load_scene("default")
    return dataclasses.replace(
        base,
        name="test",
        trolleys=tuple(
            TrolleyPlacement(Pose2Config((x, y), yaw), state, "steel_blue") for x, y, yaw in trolleys
        ),
        people=tuple(PersonConfig(((x, y),), 0.0, 1.75, (0.7, 0.2, 0.2, 1.0)) for x, y in people),
        robot_start=Pose2Config(ROBOT_START, robot_yaw_deg),
        demo_route_m=(),
    )
