"""URDF text for the robot and the trolley, generated from their configs and builds.

The twin builds its articulated bodies from these strings, so the geometry in ``config/`` is the
one place the dimensions live. Link and joint names here are what the rest of the twin looks up.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

from trolleybot.settings import RobotConfig

if TYPE_CHECKING:  # the build module imports Shape from here
    from trolleybot.sim.twin.trolley_build import TrolleyBuild

Rgba = tuple[float, float, float, float]


@dataclass(frozen=True)
class Shape:
    """One primitive of a link, at ``xyz`` (m) / ``rpy`` (rad) in the link frame."""

    kind: str  # "box" | "cylinder" | "sphere"
    size: tuple[float, ...]  # box: (x, y, z); cylinder: (radius, length); sphere: (radius,)
    xyz: tuple[float, float, float] = (0.0, 0.0, 0.0)
    rpy: tuple[float, float, float] = (0.0, 0.0, 0.0)
    rgba: Rgba | None = None  # visual only when set; None -> collision only
    collide: bool = True


def _lines(parts: list[str]) -> str:
    # One element per line: Bullet's URDF reader has been seen to reject valid one-line files.
    return "".join(parts).replace("><", ">\n<") + "\n"


def _f(values) -> str:
    return " ".join(f"{v:.6g}" for v in values)


def _geometry(s: Shape) -> str:
    if s.kind == "box":
        return f'<box size="{_f(s.size)}"/>'
    if s.kind == "cylinder":
        return f'<cylinder radius="{s.size[0]:.6g}" length="{s.size[1]:.6g}"/>'
    if s.kind == "sphere":
        return f'<sphere radius="{s.size[0]:.6g}"/>'
    raise ValueError(f"unknown shape kind {s.kind!r}")


def _box_inertia(mass: float, sx: float, sy: float, sz: float) -> tuple[float, float, float]:
    return (mass * (sy**2 + sz**2) / 12, mass * (sx**2 + sz**2) / 12, mass * (sx**2 + sy**2) / 12)


def link(
    name: str,
    shapes: list[Shape],
    mass: float,
    com: tuple[float, float, float] = (0.0, 0.0, 0.0),
    inertia: tuple[float, float, float] = (1e-4, 1e-4, 1e-4),
) -> str:
    parts = [f'<link name="{name}">']
    parts.append(
        f'<inertial><origin xyz="{_f(com)}"/><mass value="{mass:.6g}"/>'
        f'<inertia ixx="{inertia[0]:.6g}" iyy="{inertia[1]:.6g}" izz="{inertia[2]:.6g}" ixy="0" ixz="0" iyz="0"/></inertial>'
    )
    for i, s in enumerate(shapes):
        origin = f'<origin xyz="{_f(s.xyz)}" rpy="{_f(s.rpy)}"/>'
        if s.rgba is not None:
            parts.append(
                f'<visual>{origin}<geometry>{_geometry(s)}</geometry>'
                f'<material name="{name}_m{i}"><color rgba="{_f(s.rgba)}"/></material></visual>'
            )
        if s.collide:
            parts.append(f"<collision>{origin}<geometry>{_geometry(s)}</geometry></collision>")
    parts.append("</link>")
    return "".join(parts)


def joint(
    name: str,
    kind: str,
    parent: str,
    child: str,
    xyz: tuple[float, float, float],
    axis: tuple[float, float, float] = (1.0, 0.0, 0.0),
    limits: tuple[float, float] | None = None,
    damping: float = 0.0,
    rpy: tuple[float, float, float] = (0.0, 0.0, 0.0),
) -> str:
    text = (
        f'<joint name="{name}" type="{kind}"><parent link="{parent}"/><child link="{child}"/>'
        f'<origin xyz="{_f(xyz)}" rpy="{_f(rpy)}"/><axis xyz="{_f(axis)}"/>'
    )
    if limits is not None:
        text += f'<limit lower="{limits[0]:.6g}" upper="{limits[1]:.6g}" effort="500" velocity="10"/>'
    if damping:
        text += f'<dynamics damping="{damping:.6g}" friction="0"/>'
    return text + "</joint>"


FINGER_WIDTH_M = 0.03  # of the gripper's jaws, across the robot (along the grasp bar)
FINGER_THICKNESS_M = 0.01  # of each jaw, up and down


def robot_urdf(cfg: RobotConfig) -> str:
    """URDF of the collection robot. base_link sits on the floor at the centre of the axle."""
    b, w, c, m = cfg.base, cfg.wheels, cfg.casters, cfg.manipulator
    body_h = b.height_m - b.clearance_m
    body_z = b.clearance_m + body_h / 2
    grey, dark, accent = (0.30, 0.32, 0.36, 1.0), (0.08, 0.08, 0.09, 1.0), (0.95, 0.55, 0.10, 1.0)
    front = b.length_m / 2
    chassis = [
        Shape("box", (b.length_m, b.width_m, body_h), (0.0, 0.0, body_z), rgba=grey),
        # a bumper band and a status light make heading visible in camera frames
        Shape("box", (0.02, b.width_m * 0.98, 0.05), (front - 0.005, 0.0, b.clearance_m + 0.08), rgba=accent, collide=False),
        Shape("box", (b.length_m * 0.6, b.width_m * 0.6, 0.03), (0.0, 0.0, b.height_m - 0.01), rgba=accent, collide=False),
    ]
    com_z = b.clearance_m + body_h * 0.35  # batteries sit low
    parts = ['<?xml version="1.0"?><robot name="trolleybot">']
    parts.append(link("base_link", chassis, b.mass_kg, (0.0, 0.0, com_z), _box_inertia(b.mass_kg, b.length_m, b.width_m, body_h)))
    # A sphere touches the floor in one point in the wheel's mid-plane at exactly its radius; a
    # Bullet cylinder touches at its rims and rolls on radius + collision margin, which biased
    # odometry by ~1 % in distance and heading.
    wheel_shapes = [
        Shape("cylinder", (w.radius_m, w.width_m), rpy=(math.pi / 2, 0.0, 0.0), rgba=dark, collide=False),
        Shape("sphere", (w.radius_m,)),
    ]
    for side, sign in (("left", 1.0), ("right", -1.0)):
        parts.append(link(f"{side}_wheel", wheel_shapes, w.mass_kg, inertia=(0.002, 0.004, 0.002)))
        parts.append(
            joint(f"{side}_wheel_joint", "continuous", "base_link", f"{side}_wheel", (0.0, sign * w.track_m / 2, w.radius_m), (0, 1, 0))
        )
    ball = Shape("sphere", (c.radius_m,), rgba=dark)
    # The manipulator on the front face makes the robot nose-heavy. With both balls 1 mm clear of
    # the floor it stood on its front ball, pitched 0.34 deg forward: the camera 3.5 mm ahead of
    # where the robot's camera model has it, and every rear-plane fit, so every dock, 3.5 mm short
    # (a bias of every suite under both realism profiles). The front ball touches a level floor and
    # the robot stands level; the rear one hangs 1 mm clear, so the driven wheels always carry the
    # load. Both balls are frictionless (robot.py): touching, they take no traction.
    for name, sign, clear_m in (("front", 1.0, 0.0), ("rear", -1.0, 0.001)):
        parts.append(link(f"{name}_caster", [ball], 0.2))
        parts.append(joint(f"{name}_caster_joint", "fixed", "base_link", f"{name}_caster", (sign * c.offset_x_m, 0.0, c.radius_m + clear_m)))
    mount = cfg.camera_mount
    parts.append(link("camera_link", [Shape("box", (0.025, 0.09, 0.025), rgba=dark, collide=False)], 0.05))
    parts.append(joint("camera_joint", "fixed", "base_link", "camera_link", (mount.x_m, mount.y_m, mount.z_m), rpy=(0.0, mount.pitch_rad, 0.0)))
    # Manipulator: the carriage rides the front face, the arm slides forward from it.
    lift_lo, lift_hi = m.lift_range_m
    reach_lo, reach_hi = m.reach_range_m
    arm_len = 0.20
    # The manipulator's links collide like the chassis (a contact is a collision); only the
    # fingers pass through a trolley's grasp bar, which they close around (the twin sets that pair).
    # The carriage rides in a recess of the front face, flush with it: nothing but the arm and
    # fingers reaches into the dock gap, which is measured from the front face.
    parts.append(link("lift_carriage", [Shape("box", (0.03, 0.16, 0.08), (-0.015, 0.0, 0.0), rgba=accent)], 0.8))
    parts.append(joint("lift_joint", "prismatic", "base_link", "lift_carriage", (front, 0.0, 0.0), (0, 0, 1), (lift_lo, lift_hi), damping=5.0))
    parts.append(link("reach_arm", [Shape("box", (arm_len, 0.05, 0.04), (-arm_len / 2, 0.0, 0.0), rgba=grey)], 0.5))
    # At reach 0 the jaws lie in a slot of the front face, their tips flush with it: nothing sticks
    # out while the robot drives, and a reach search can begin short of a bar that is nearer than
    # its estimate. The reach is the fingertips' distance ahead of the front face.
    parts.append(
        joint("reach_joint", "prismatic", "lift_carriage", "reach_arm", (-m.finger_length_m, 0.0, 0.0), (1, 0, 0), (reach_lo, reach_hi), damping=5.0)
    )
    # Two jaws close from above and below around the grasp bar, a tube across the trolley: they
    # hold wherever along the tube they land (the twin's grasp test is the distance to its axis).
    finger = Shape("box", (m.finger_length_m, FINGER_WIDTH_M, FINGER_THICKNESS_M), (m.finger_length_m / 2, 0.0, 0.0), rgba=dark)
    gap = m.gripper_open_m
    for side, sign in (("upper", 1.0), ("lower", -1.0)):
        parts.append(link(f"finger_{side}", [finger], 0.05))
        parts.append(
            joint(f"finger_{side}_joint", "prismatic", "reach_arm", f"finger_{side}", (0.0, 0.0, 0.0), (0, 0, sign), (0.0, gap / 2), damping=1.0)
        )
    parts.append(link("grasp_point", [], 0.01))
    parts.append(joint("grasp_point_joint", "fixed", "reach_arm", "grasp_point", (m.finger_length_m, 0.0, 0.0)))
    parts.append("</robot>")
    return _lines(parts)


GRASP_BAR_MASS_KG = 0.3  # of the trolley's mass, carried by its grasp bar link


def trolley_urdf(build: TrolleyBuild, mass_kg: float, luggage: list[Shape] | None = None) -> str:
    """URDF of a luggage trolley ``build`` with four swivelling, rolling casters.

    ``luggage`` adds boxes (trolley frame) to the body when the trolley is occupied. The grasp
    bar is a link of its own (``grasp_bar``, fixed to ``trolley_base``) so that the robot's
    fingers can close around it while every other part of the trolley stays solid to them.
    """
    parts_by_name = build.body_parts()
    bar = parts_by_name.pop("grasp_bar")
    shapes = [s for part in parts_by_name.values() for s in part] + list(luggage or [])
    L, W = build.length_m, build.width_m
    parts = ['<?xml version="1.0"?><robot name="trolley">']
    parts.append(link("trolley_base", shapes, mass_kg - GRASP_BAR_MASS_KG, (-0.05, 0.0, 0.45), _box_inertia(mass_kg, L, W, 0.9)))
    parts.append(link("grasp_bar", bar, GRASP_BAR_MASS_KG, build.grasp_feature_m))
    parts.append(joint("grasp_bar_joint", "fixed", "trolley_base", "grasp_bar", (0.0, 0.0, 0.0)))
    swivel_z = build.swivel_height_m()
    fork, wheel = build.caster_shapes()
    for name, (x, y) in build.caster_axes().items():
        parts.append(link(f"{name}_swivel", fork, 0.2, inertia=(2e-4, 2e-4, 2e-4)))
        parts.append(joint(f"{name}_swivel_joint", "continuous", "trolley_base", f"{name}_swivel", (x, y, swivel_z), (0, 0, 1)))
        parts.append(link(f"{name}_wheel", wheel, 0.3, inertia=(3e-4, 6e-4, 3e-4)))
        parts.append(
            joint(f"{name}_wheel_joint", "continuous", f"{name}_swivel", f"{name}_wheel", (-build.caster_trail_m, 0.0, build.wheel_radius_m - swivel_z), (0, 1, 0))
        )
    parts.append("</robot>")
    return _lines(parts)
