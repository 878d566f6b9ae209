"""Trolley builds: the geometry of one trolley instance, its parts and its keypoints.

A :class:`TrolleyBuild` is everything the twin needs to make one trolley body: outer
dimensions, frame tubes, handle, deck, rear panel, basket, casters, extras and colours. The
default build comes from ``config/trolley.yaml`` (what missions and suites use); procedural
builds are drawn from the families of ``config/trolley_families.yaml`` (what the dataset
renders, so that the network learns what a trolley is rather than what one trolley looks like).

The 6 keypoints keep their meaning on every build and are computed from the build's own
geometry: the two ends of the push handle's grip (on the tube's axis) and the four caster swivel
axes at wheel-hub height. Trolley frame as everywhere: origin at the centre of the footprint on
the floor, x toward the front, y left, z up.

Shapes are grouped by part (``"handle"``, ``"caster_rear_left"``, ...) so that tests can render
one part alone and check that its keypoint lies on it.
"""

from __future__ import annotations

import colorsys
import dataclasses
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Literal

import numpy as np

from trolleybot.config import ConfigError, config_path, load, quantity
from trolleybot.settings import TrolleyConfig, TrolleyVariant
from trolleybot.sim.urdf import Rgba, Shape

CASTERS = ("rear_left", "rear_right", "front_left", "front_right")
HALF_PI = math.pi / 2
DECK_THICKNESS_M = 0.02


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


LOOP_DROP_M = 0.08  # a loop handle's grip stands this far above the uprights' tops
LOOP_INSET_M = 0.05  # and this much wider on each side


# ---- families -------------------------------------------------------------------------------------

Range = tuple[float, float]


@dataclass(frozen=True)
class TrolleyFamily:
    """How one family of trolley builds varies (``config/trolley_families.yaml``).

    Each build draws every continuous value uniformly within its range and every choice
    uniformly from its list; ``*_scale`` ranges multiply the config trolley's dimension.
    """

    name: str
    description: str
    basket: Literal["rear", "front", "none"]
    basket_styles: tuple[Literal["solid", "mesh"], ...] = ("solid",)
    panel_probability: float = quantity("1", default=1.0, ge=0, le=1)
    panel_shapes: tuple[Literal["rect", "rounded", "split"], ...] = ("rect",)
    panel_height_scale: Range = quantity("1", default=(1.0, 1.0), gt=0, le=1.6)  # of the config panel's height
    handles: tuple[Literal["straight", "swept", "loop"], ...] = ("straight",)
    handle_setback_m: Range = quantity("m", default=(0.0, 0.0), ge=0, le=0.12)  # a swept grip behind the uprights
    deck_styles: tuple[Literal["plate", "slats"], ...] = ("plate",)
    finishes: tuple[Literal["chrome", "painted", "black"], ...] = ("chrome",)
    brake_bar_probability: float = quantity("1", default=0.0, ge=0, le=1)
    side_board_probability: float = quantity("1", default=0.0, ge=0, le=1)
    length_scale: Range = quantity("1", default=(1.0, 1.0), ge=0.85, le=1.15)
    width_scale: Range = quantity("1", default=(1.0, 1.0), ge=0.85, le=1.15)
    height_scale: Range = quantity("1", default=(1.0, 1.0), ge=0.85, le=1.15)
    deck_height_m: Range = quantity("m", default=(0.18, 0.22), ge=0.12, le=0.30)
    tube_radius_m: Range = quantity("m", default=(0.013, 0.017), ge=0.008, le=0.025)
    wheel_radius_m: Range = quantity("m", default=(0.055, 0.07), ge=0.04, le=0.10)
    caster_trail_m: Range = quantity("m", default=(0.025, 0.04), ge=0.0, le=0.06)
    caster_inset_m: Range = quantity("m", default=(0.08, 0.11), ge=0.04, le=0.16)  # swivel axes in from the ends

    def __post_init__(self) -> None:
        for f in dataclasses.fields(self):
            value = getattr(self, f.name)
            if f.name.endswith(("_scale", "_m")) and isinstance(value, tuple) and value[0] > value[1]:
                raise ConfigError("a range must be [low, high] with low <= high", key=f.name, value=list(value))
            if isinstance(value, tuple) and not value:
                raise ConfigError("needs at least one choice", key=f.name, value=[])
        if self.basket != "none" and not self.basket_styles:
            raise ConfigError("a family with a basket needs at least one basket style", key="basket_styles", value=[])
        # the hub must lie inside the wheel's disk for the swivel axis to sit on the caster
        if self.caster_trail_m[1] >= 0.8 * self.wheel_radius_m[0]:
            raise ConfigError(
                f"caster trail must stay below 0.8 x the smallest wheel radius ({0.8 * self.wheel_radius_m[0]:.3f} m)",
                key="caster_trail_m",
                value=list(self.caster_trail_m),
            )


@dataclass(frozen=True)
class TrolleyFamilies:
    """The procedural trolley families and the one never used in training."""

    held_out: str
    families: tuple[TrolleyFamily, ...]

    def __post_init__(self) -> None:
        names = [f.name for f in self.families]
        if len(set(names)) != len(names):
            raise ConfigError("family names must be unique", key="families", value=names)
        if self.held_out not in names:
            raise ConfigError(f"must name one of the families {names}", key="held_out", value=self.held_out)
        if len(names) < 2:
            raise ConfigError("at least one family besides the held-out one is needed", key="families", value=names)

    def family(self, name: str) -> TrolleyFamily:
        for f in self.families:
            if f.name == name:
                return f
        raise KeyError(f"unknown trolley family {name!r}; known: {[f.name for f in self.families]}")

    def training(self) -> tuple[TrolleyFamily, ...]:
        """Families the training, validation and test splits draw from (all but the held-out)."""
        return tuple(f for f in self.families if f.name != self.held_out)


def load_trolley_families(path: str | Path | None = None) -> TrolleyFamilies:
    """``config/trolley_families.yaml`` (or ``path``)."""
    return load(TrolleyFamilies, path or config_path("trolley_families.yaml"))


def _u(rng: np.random.Generator, r: Range) -> float:
    return float(rng.uniform(r[0], r[1]))


def _pick(rng: np.random.Generator, choices: tuple):
    return choices[int(rng.integers(len(choices)))]


def _hsv(h: float, s: float, v: float) -> Rgba:
    r, g, b = colorsys.hsv_to_rgb(h % 1.0, s, v)
    return (r, g, b, 1.0)


def _finish(rng: np.random.Generator, finish: str) -> tuple[Rgba, float]:
    """Frame colour and specular strength of a finish."""
    if finish == "chrome":
        g = _u(rng, (0.62, 0.82))
        return (g, g + _u(rng, (0.0, 0.02)), g + _u(rng, (0.0, 0.04)), 1.0), _u(rng, (0.6, 0.95))
    if finish == "black":
        g = _u(rng, (0.06, 0.2))
        return (g, g, g, 1.0), _u(rng, (0.1, 0.4))
    return _hsv(rng.random(), _u(rng, (0.4, 0.95)), _u(rng, (0.3, 0.9))), _u(rng, (0.1, 0.5))


def _any_colour(rng: np.random.Generator) -> Rgba:
    return _hsv(rng.random(), _u(rng, (0.0, 1.0)), _u(rng, (0.15, 1.0)))


def sample_build(family: TrolleyFamily, cfg: TrolleyConfig, rng: np.random.Generator) -> TrolleyBuild:
    """Draw one trolley of ``family``, its dimensions scaled from the config trolley ``cfg``."""
    L = cfg.length_m * _u(rng, family.length_scale)
    W = cfg.width_m * _u(rng, family.width_scale)
    k_h = _u(rng, family.height_scale)
    r_tube = _u(rng, family.tube_radius_m)
    deck = _u(rng, family.deck_height_m)
    wheel_r = _u(rng, family.wheel_radius_m)
    trail = _u(rng, family.caster_trail_m)
    rear_inset, front_inset = _u(rng, family.caster_inset_m), _u(rng, family.caster_inset_m)
    # the config's rear frame, handle width and caster track keep their proportion to L and W
    xr = -L / 2 + (cfg.length_m / 2 + cfg.rear_frame_x_m) * L / cfg.length_m
    hw = cfg.handle_half_width_m * W / cfg.width_m
    cy = cfg.caster_y_m * W / cfg.width_m
    handle = _pick(rng, family.handles)
    xh = xr - (_u(rng, family.handle_setback_m) if handle == "swept" else 0.0)
    hz = cfg.handle_height_m * k_h
    finish = _pick(rng, family.finishes)
    frame, spec = _finish(rng, finish)
    panel = None
    if rng.random() < family.panel_probability:
        pz0, pz1 = cfg.panel_z_range_m
        height = min((pz1 - pz0) * _u(rng, family.panel_height_scale), hz - deck - 0.12)
        z0 = max(deck + 0.08, _u(rng, (pz0 - 0.05, pz0 + 0.05)) * k_h)
        z1 = min(z0 + height, hz - 0.08)
        half = min(cfg.panel_half_width_m * W / cfg.width_m * _u(rng, (0.8, 1.05)), hw - r_tube - 0.005)
        panel = PanelBuild(xr + 0.015, (z0, z1), half, _u(rng, (0.005, 0.012)), _pick(rng, family.panel_shapes), _any_colour(rng))
    basket = None
    if family.basket != "none":
        bz0 = _u(rng, (0.55, 0.72)) * k_h
        bz1 = min(bz0 + _u(rng, (0.14, 0.24)), hz - 0.06)
        depth = _u(rng, (0.25, 0.36)) * L / cfg.length_m
        if family.basket == "rear":
            bx = (xr + 0.025, xr + 0.025 + depth)
        else:
            bx = (L / 2 - 0.04 - depth, L / 2 - 0.04)
        colour = frame if rng.random() < 0.5 else _any_colour(rng)
        basket = BasketBuild(bx, (bz0, bz1), hw - r_tube, _pick(rng, family.basket_styles), colour)
    grip = (0.1, 0.1, 0.1, 1.0) if rng.random() < 0.6 else _any_colour(rng)
    wheel = (0.05, 0.05, 0.05, 1.0) if rng.random() < 0.6 else _hsv(rng.random(), _u(rng, (0.0, 0.8)), _u(rng, (0.2, 0.7)))
    return TrolleyBuild(
        family=family.name,
        variant=f"{family.name}-{finish}",
        length_m=L,
        width_m=W,
        tube_radius_m=r_tube,
        rear_frame_x_m=xr,
        handle_x_m=xh,
        handle_height_m=hz,
        handle_half_width_m=hw,
        handle_shape=handle,
        deck_height_m=deck,
        deck_style=_pick(rng, family.deck_styles),
        rear_caster_x_m=L / 2 - rear_inset,
        front_caster_x_m=L / 2 - front_inset,
        caster_y_m=cy,
        wheel_radius_m=wheel_r,
        wheel_width_m=cfg.wheel_width_m * _u(rng, (0.8, 1.4)),
        caster_trail_m=trail,
        grasp_feature_m=(xr, 0.0, deck + 0.1),
        panel=panel,
        basket=basket,
        brake_bar=bool(rng.random() < family.brake_bar_probability),
        side_boards=_any_colour(rng) if rng.random() < family.side_board_probability else None,
        frame_rgba=frame,
        grip_rgba=grip,
        wheel_rgba=wheel,
        specular=spec,
    )
