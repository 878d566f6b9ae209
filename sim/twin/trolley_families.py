"""Trolley families: how procedural trolley builds vary, and drawing one build.

``config/trolley_families.yaml`` lists the families, each a set of ranges and choices
(:class:`TrolleyFamily`), and names the one never used in training. :func:`sample_build` draws
a :class:`~trolleybot.sim.twin.trolley_build.TrolleyBuild` of a family with its dimensions scaled from
the config trolley, so that every build keeps the keypoints' meaning.
"""

from __future__ import annotations

import colorsys
import dataclasses
from dataclasses import dataclass
from pathlib import Path
from typing import Literal

import numpy as np

from trolleybot.config import ConfigError, config_path, load, quantity
from trolleybot.settings import TrolleyConfig
from trolleybot.sim.twin.trolley_build import BasketBuild, PanelBuild, TrolleyBuild
from trolleybot.sim.twin.urdf import Rgba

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
        bx = (xr + 0.025, xr + 0.025 + depth) if family.basket == "rear" else (L / 2 - 0.04 - depth, L / 2 - 0.04)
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
