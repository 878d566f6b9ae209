"""Trolley builds: the geometry of one trolley instance, its parts and its keypoints.

A :class:`TrolleyBuild` is everything the twin needs to make one trolley body: outer
dimensions, frame tubes, handle, deck, rear panel, basket, casters, extras and colours. The
default build comes from ``config/trolley.yaml`` (what missions and suites use); procedural
builds are drawn from the families of ``config/trolley_families.yaml`` by
:mod:`trolleybot.sim.twin.trolley_families` (what the dataset renders, so that the network learns
what a trolley is rather than what one trolley looks like).

The 6 keypoints keep their meaning on every build and are computed from the build's own
geometry: the two ends of the push handle's grip (on the tube's axis) and the four caster swivel
axes at wheel-hub height. Trolley frame as everywhere: origin at the centre of the footprint on
the floor, x toward the front, y left, z up.

Shapes are grouped by part (``"handle"``, ``"caster_rear_left"``, ...) so that tests can render
one part alone and check that its keypoint lies on it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Literal

import numpy as np

from trolleybot.settings import TrolleyConfig, TrolleyVariant
from trolleybot.sim.twin.urdf import Rgba, Shape

CASTERS = ("rear_left", "rear_right", "front_left", "front_right")
HALF_PI = math.pi / 2
DECK_THICKNESS_M = 0.02
LOOP_DROP_M = 0.08  # a loop handle's grip stands this far above the uprights' tops
LOOP_INSET_M = 0.05  # and this much wider on each side


@dataclass(frozen=True)
class PanelBuild:
    """The rear panel (advertising board) the robot fits its pose on."""

    x_m: float  # centre plane of the board
    z_range_m: tuple[float, float]
    half_width_m: float
    thickness_m: float
    shape: Literal["rect", "rounded", "split"]
    rgba: Rgba


@dataclass(frozen=True)
class BasketBuild:
    """An open-topped basket above the deck."""

    x_range_m: tuple[float, float]
    z_range_m: tuple[float, float]
    half_width_m: float
    style: Literal["solid", "mesh"]
    rgba: Rgba


@dataclass(frozen=True)
class TrolleyBuild:
    """One trolley's geometry and looks (m, trolley frame).

    ``handle_x_m`` is the x of the grip's axis: equal to ``rear_frame_x_m`` for an upright
    handle, behind it for a swept-back one.
    """

    family: str
    variant: str
    length_m: float
    width_m: float
    tube_radius_m: float
    rear_frame_x_m: float
    handle_x_m: float
    handle_height_m: float
    handle_half_width_m: float
    handle_shape: Literal["straight", "swept", "loop"]
    deck_height_m: float
    deck_style: Literal["plate", "slats"]
    rear_caster_x_m: float  # rear swivel axes at x = -rear_caster_x_m
    front_caster_x_m: float
    caster_y_m: float
    wheel_radius_m: float
    wheel_width_m: float
    caster_trail_m: float
    grasp_feature_m: tuple[float, float, float]
    panel: PanelBuild | None
    basket: BasketBuild | None
    brake_bar: bool
    side_boards: Rgba | None  # advertising boards on both sides, their colour
    frame_rgba: Rgba
    grip_rgba: Rgba
    wheel_rgba: Rgba
    specular: float

    @classmethod
    def from_config(cls, cfg: TrolleyConfig, variant: TrolleyVariant) -> TrolleyBuild:
        """The build ``config/trolley.yaml`` describes, in one of its colour variants."""
        return cls(
            family="config",
            variant=variant.name,
            length_m=cfg.length_m,
            width_m=cfg.width_m,
            tube_radius_m=cfg.tube_radius_m,
            rear_frame_x_m=cfg.rear_frame_x_m,
            handle_x_m=cfg.rear_frame_x_m,
            handle_height_m=cfg.handle_height_m,
            handle_half_width_m=cfg.handle_half_width_m,
            handle_shape="straight",
            deck_height_m=cfg.deck_height_m,
            deck_style="plate",
            rear_caster_x_m=cfg.caster_x_m,
            front_caster_x_m=cfg.caster_x_m,
            caster_y_m=cfg.caster_y_m,
            wheel_radius_m=cfg.wheel_radius_m,
            wheel_width_m=cfg.wheel_width_m,
            caster_trail_m=cfg.caster_trail_m,
            grasp_feature_m=cfg.grasp_feature_m,
            panel=PanelBuild(cfg.panel_x_m, cfg.panel_z_range_m, cfg.panel_half_width_m, cfg.panel_thickness_m, "rect", variant.panel_rgba),
            basket=BasketBuild(cfg.basket_x_range_m, cfg.basket_z_range_m, cfg.handle_half_width_m - cfg.tube_radius_m, "solid", variant.basket_rgba),
            brake_bar=False,
            side_boards=None,
            frame_rgba=variant.frame_rgba,
            grip_rgba=(0.1, 0.1, 0.1, 1.0),
            wheel_rgba=(0.05, 0.05, 0.05, 1.0),
            specular=variant.specular,
        )

    def keypoints(self) -> np.ndarray:
        """``(6, 3)`` keypoints in the trolley frame (m), in ``KEYPOINT_NAMES`` order."""
        xh, hw, hz = self.handle_x_m, self.handle_half_width_m, self.handle_height_m
        xr, xf, cy, r = self.rear_caster_x_m, self.front_caster_x_m, self.caster_y_m, self.wheel_radius_m
        return np.array([(xh, hw, hz), (xh, -hw, hz), (-xr, cy, r), (-xr, -cy, r), (xf, cy, r), (xf, -cy, r)], float)

    def keypoint_tolerances(self) -> np.ndarray:
        """``(6,)`` how far (m) the surface the camera sees may lie in front of each keypoint.

        Handle keypoints sit on the grip's axis, one grip radius behind its surface; wheel
        keypoints sit on the swivel axis, behind a wheel that trails it, so the wheel's tread can
        be up to trail + radius nearer. A few cm are added for the slant of the surface.
        """
        handle = 1.2 * self.tube_radius_m + 0.03
        wheel = self.caster_trail_m + self.wheel_radius_m + 0.02
        return np.array([handle, handle, wheel, wheel, wheel, wheel])

    def swivel_height_m(self) -> float:
        """Height of the fork's top plate (the swivel joint) above the floor."""
        return self.wheel_radius_m + 0.07

    def caster_axes(self) -> dict[str, tuple[float, float]]:
        """``(x, y)`` of each caster's swivel axis in the trolley frame (m)."""
        xr, xf, cy = self.rear_caster_x_m, self.front_caster_x_m, self.caster_y_m
        return {"rear_left": (-xr, cy), "rear_right": (-xr, -cy), "front_left": (xf, cy), "front_right": (xf, -cy)}

    def caster_shapes(self) -> tuple[list[Shape], list[Shape]]:
        """Fork shapes (swivel link frame, at the swivel joint) and wheel shapes (hub frame)."""
        fr, trail = self.frame_rgba, self.caster_trail_m
        drop = self.swivel_height_m() - self.wheel_radius_m
        fork = [
            Shape("box", (0.05, 0.05, 0.01), (0.0, 0.0, 0.0), rgba=fr, collide=False),
            Shape("box", (trail + 0.02, 0.006, drop), (-trail / 2, self.wheel_width_m / 2 + 0.004, -drop / 2), rgba=fr, collide=False),
            Shape("box", (trail + 0.02, 0.006, drop), (-trail / 2, -self.wheel_width_m / 2 - 0.004, -drop / 2), rgba=fr, collide=False),
        ]
        # a sphere touches the floor in one point at exactly the wheel's radius (see robot_urdf)
        wheel = [
            Shape("cylinder", (self.wheel_radius_m, self.wheel_width_m), rpy=(HALF_PI, 0.0, 0.0), rgba=self.wheel_rgba, collide=False),
            Shape("sphere", (self.wheel_radius_m,)),
        ]
        return fork, wheel

    def body_parts(self) -> dict[str, list[Shape]]:
        """The rigid body's shapes (trolley frame) by part: deck, frame, handle, panel, basket, extras."""
        return {
            "deck": self._deck(),
            "frame": self._uprights(),
            "handle": self._handle(),
            "grasp_bar": [Shape("cylinder", (self.tube_radius_m, 2 * self.handle_half_width_m), self.grasp_feature_m, (HALF_PI, 0.0, 0.0), rgba=(0.85, 0.75, 0.1, 1.0))],
            "panel": self._panel(),
            "basket": self._basket(),
            "extras": self._extras(),
        }

    def _deck(self) -> list[Shape]:
        fr, r, L, W = self.frame_rgba, self.tube_radius_m, self.length_m, self.width_m
        z = self.deck_height_m - DECK_THICKNESS_M / 2
        if self.deck_style == "plate":
            deck = [Shape("box", (L - 0.08, W - 0.06, DECK_THICKNESS_M), (0.02, 0.0, z), rgba=fr)]
        else:
            n = max(4, round((L - 0.08) / 0.09))
            pitch = (L - 0.08) / n
            x0 = 0.02 - (L - 0.08) / 2 + pitch / 2
            deck = [Shape("box", (0.7 * pitch, W - 0.06, DECK_THICKNESS_M), (x0 + k * pitch, 0.0, z), rgba=fr) for k in range(n)]
        return deck + [
            Shape("cylinder", (r, L - 0.03), (0.0, W / 2 - 0.03, z), (0.0, HALF_PI, 0.0), rgba=fr),
            Shape("cylinder", (r, L - 0.03), (0.0, -(W / 2 - 0.03), z), (0.0, HALF_PI, 0.0), rgba=fr),
            Shape("cylinder", (r, W - 0.06), (L / 2 - r, 0.0, z), (HALF_PI, 0.0, 0.0), rgba=fr),
        ]

    def _uprights(self) -> list[Shape]:
        """Rear uprights from the deck to the handle (the loop handle's bends are its own part)."""
        fr, r, hw = self.frame_rgba, self.tube_radius_m, self.handle_half_width_m
        z0 = self.deck_height_m - DECK_THICKNESS_M
        xr, xh, hz = self.rear_frame_x_m, self.handle_x_m, self.handle_height_m
        if self.handle_shape == "loop":
            top, y = hz - LOOP_DROP_M, hw - LOOP_INSET_M
            return [Shape("cylinder", (r, top - z0), (xr, s * y, (z0 + top) / 2), rgba=fr) for s in (1, -1)]
        length = math.hypot(hz - z0, xh - xr)
        pitch = math.atan2(xh - xr, hz - z0)  # a swept handle leans the uprights back
        return [Shape("cylinder", (r, length), ((xr + xh) / 2, s * hw, (z0 + hz) / 2), (0.0, pitch, 0.0), rgba=fr) for s in (1, -1)]

    def _handle(self) -> list[Shape]:
        r, hw, xh, hz = self.tube_radius_m, self.handle_half_width_m, self.handle_x_m, self.handle_height_m
        grip = [Shape("cylinder", (r * 1.2, 2 * hw + 2 * r), (xh, 0.0, hz), (HALF_PI, 0.0, 0.0), rgba=self.grip_rgba)]
        if self.handle_shape != "loop":
            return grip
        # bends from the uprights (inset, lower) out and up to the grip's ends
        dy, dz = LOOP_INSET_M, LOOP_DROP_M
        length = math.hypot(dy, dz)
        roll = math.atan2(dy, dz)
        return grip + [
            Shape("cylinder", (r, length), (xh, s * (hw - dy / 2), hz - dz / 2), (-s * roll, 0.0, 0.0), rgba=self.frame_rgba) for s in (1, -1)
        ]

    def _panel(self) -> list[Shape]:
        p = self.panel
        if p is None:
            return []
        z0, z1 = p.z_range_m
        if p.shape == "rect":
            return [Shape("box", (p.thickness_m, 2 * p.half_width_m, z1 - z0), (p.x_m, 0.0, (z0 + z1) / 2), rgba=p.rgba)]
        if p.shape == "split":  # two boards one above the other with a gap
            gap = 0.04
            mid = (z0 + z1) / 2
            return [
                Shape("box", (p.thickness_m, 2 * p.half_width_m, mid - gap / 2 - z0), (p.x_m, 0.0, (z0 + mid - gap / 2) / 2), rgba=p.rgba),
                Shape("box", (p.thickness_m, 2 * p.half_width_m, z1 - mid - gap / 2), (p.x_m, 0.0, (mid + gap / 2 + z1) / 2), rgba=p.rgba),
            ]
        # rounded: a board whose top edge is a half-round tube of its thickness' colour
        rad = min(0.05, (z1 - z0) / 4)
        return [
            Shape("box", (p.thickness_m, 2 * p.half_width_m, z1 - z0 - rad), (p.x_m, 0.0, (z0 + z1 - rad) / 2), rgba=p.rgba),
            Shape("box", (p.thickness_m, 2 * (p.half_width_m - rad), rad), (p.x_m, 0.0, z1 - rad / 2), rgba=p.rgba),
            Shape("cylinder", (rad, p.thickness_m), (p.x_m, p.half_width_m - rad, z1 - rad), (0.0, HALF_PI, 0.0), rgba=p.rgba),
            Shape("cylinder", (rad, p.thickness_m), (p.x_m, -(p.half_width_m - rad), z1 - rad), (0.0, HALF_PI, 0.0), rgba=p.rgba),
        ]

    def _basket(self) -> list[Shape]:
        b = self.basket
        if b is None:
            return []
        (bx0, bx1), (bz0, bz1), hw = b.x_range_m, b.z_range_m, b.half_width_m
        cx, cz = (bx0 + bx1) / 2, (bz0 + bz1) / 2
        # a rear basket is closed behind by the frame; a front one has walls at both ends
        ends = (bx1,) if self.basket_at() == "rear" else (bx0, bx1)
        struts = [
            Shape("cylinder", (self.tube_radius_m * 0.7, bz0 - self.deck_height_m), (x, s * hw, (bz0 + self.deck_height_m) / 2), rgba=self.frame_rgba)
            for x in ends
            for s in (1, -1)
        ]
        if b.style == "solid":
            return [
                Shape("box", (bx1 - bx0, 2 * hw, 0.01), (cx, 0.0, bz0), rgba=b.rgba),
                *(Shape("box", (0.01, 2 * hw, bz1 - bz0), (x, 0.0, cz), rgba=b.rgba) for x in ends),
                Shape("box", (bx1 - bx0, 0.01, bz1 - bz0), (cx, hw, cz), rgba=b.rgba),
                Shape("box", (bx1 - bx0, 0.01, bz1 - bz0), (cx, -hw, cz), rgba=b.rgba),
            ] + struts
        wire = 0.004
        bars = [
            # rim and floor edges
            Shape("cylinder", (2 * wire, bx1 - bx0), (cx, s * hw, z), (0.0, HALF_PI, 0.0), rgba=b.rgba) for s in (1, -1) for z in (bz0, bz1)
        ]
        bars += [Shape("cylinder", (2 * wire, 2 * hw), (x, 0.0, z), (HALF_PI, 0.0, 0.0), rgba=b.rgba) for x in ends for z in (bz0, bz1)]
        n_x = max(3, round((bx1 - bx0) / 0.05))
        for k in range(n_x + 1):
            x = bx0 + k * (bx1 - bx0) / n_x
            bars += [Shape("cylinder", (wire, bz1 - bz0), (x, s * hw, cz), rgba=b.rgba) for s in (1, -1)]
            bars.append(Shape("cylinder", (wire, 2 * hw), (x, 0.0, bz0), (HALF_PI, 0.0, 0.0), rgba=b.rgba))
        n_y = max(3, round(2 * hw / 0.05))
        bars += [Shape("cylinder", (wire, bz1 - bz0), (x, -hw + k * 2 * hw / n_y, cz), rgba=b.rgba) for x in ends for k in range(1, n_y)]
        return struts + bars

    def basket_at(self) -> Literal["rear", "front", "none"]:
        """Which half of the trolley the basket sits over."""
        if self.basket is None:
            return "none"
        return "rear" if sum(self.basket.x_range_m) < 0 else "front"

    def _extras(self) -> list[Shape]:
        shapes = []
        r, hw = self.tube_radius_m, self.handle_half_width_m
        if self.brake_bar:
            # the dead-man brake bar under and in front of the grip, as on most airport trolleys
            shapes.append(Shape("cylinder", (r, 2 * hw - 0.04), (self.handle_x_m + 0.06, 0.0, self.handle_height_m - 0.05), (HALF_PI, 0.0, 0.0), rgba=(0.75, 0.1, 0.1, 1.0)))
        if self.side_boards is not None:
            x0, x1 = self.rear_frame_x_m + 0.06, self.length_m / 2 - 0.08
            z0 = self.deck_height_m + 0.05
            z1 = z0 + 0.25
            y = self.width_m / 2 - 0.02
            shapes += [Shape("box", (x1 - x0, 0.006, z1 - z0), ((x0 + x1) / 2, s * y, (z0 + z1) / 2), rgba=self.side_boards) for s in (1, -1)]
        return shapes

    def shapes(self) -> list[Shape]:
        """Every shape of the rigid body (trolley frame), all parts together."""
        return [s for part in self.body_parts().values() for s in part]
