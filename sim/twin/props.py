"""Distractor props for dataset scenes: things an airport floor holds that are not trolleys.

Each prop is a list of ``(kind, size, link2body, rgba)`` primitives for
:func:`trolleybot.sim.twin.bullet.static_body`, in a body frame on the floor (x forward, z up). Kinds:
suitcases standing or lying, benches, bins, signs (post or A-frame), cleaning carts, flat
baggage carts and other robots. Carts share a trolley's tubes and wheels on purpose: the network
must learn the trolley's whole shape, not "tubes on wheels".
"""

from __future__ import annotations

import colorsys
import math

import numpy as np

from trolleybot.frames import rotation_x, rotation_y, transform_from

PROP_KINDS = ("suitcase", "bench", "bin", "sign", "cleaning_cart", "baggage_cart", "robot")
Part = tuple[str, tuple[float, ...], np.ndarray, tuple[float, float, float, float]]


def _at(x: float, y: float, z: float, rot: np.ndarray | None = None) -> np.ndarray:
    return transform_from(np.eye(3) if rot is None else rot, np.array([x, y, z]))


def _rgba(rng: np.random.Generator, sat=(0.0, 0.9), val=(0.1, 0.95)) -> tuple[float, float, float, float]:
    r, g, b = colorsys.hsv_to_rgb(float(rng.random()), float(rng.uniform(*sat)), float(rng.uniform(*val)))
    return (r, g, b, 1.0)


def _u(rng: np.random.Generator, lo: float, hi: float) -> float:
    return float(rng.uniform(lo, hi))


def prop_parts(kind: str, rng: np.random.Generator) -> list[Part]:
    """The primitives of one prop of ``kind``, its looks drawn from ``rng``.

    Raises
    ------
    ValueError
        For a kind not in :data:`PROP_KINDS`.
    """
    dark = (0.08, 0.08, 0.09, 1.0)
    if kind == "suitcase":
        w, d, h = _u(rng, 0.3, 0.5), _u(rng, 0.18, 0.3), _u(rng, 0.4, 0.75)
        c = _rgba(rng)
        if rng.random() < 0.3:  # lying flat
            return [("box", (h, w, d), _at(0, 0, d / 2), c)]
        return [
            ("box", (d, w, h), _at(0, 0, h / 2 + 0.03), c),
            ("cylinder", (0.008, 0.35), _at(-d / 2 + 0.02, w * 0.25, h + 0.2), dark),
            ("cylinder", (0.008, 0.35), _at(-d / 2 + 0.02, -w * 0.25, h + 0.2), dark),
            ("sphere", (0.025,), _at(0, w * 0.35, 0.025), dark),
            ("sphere", (0.025,), _at(0, -w * 0.35, 0.025), dark),
        ]
    if kind == "bench":
        length, seat_h = _u(rng, 1.2, 2.4), _u(rng, 0.4, 0.48)
        c, metal = _rgba(rng), _rgba(rng, sat=(0, 0.2), val=(0.3, 0.8))
        parts: list[Part] = [("box", (0.45, length, 0.05), _at(0, 0, seat_h), c), ("box", (0.05, length, 0.4), _at(-0.2, 0, seat_h + 0.22), c)]
        parts += [("box", (0.4, 0.05, seat_h), _at(0, s * (length / 2 - 0.1), seat_h / 2), metal) for s in (1, -1)]
        return parts
    if kind == "bin":
        r, h = _u(rng, 0.15, 0.3), _u(rng, 0.6, 1.0)
        return [("cylinder", (r, h), _at(0, 0, h / 2), _rgba(rng)), ("cylinder", (r * 1.05, 0.04), _at(0, 0, h), dark)]
    if kind == "sign":
        board = _rgba(rng, sat=(0.3, 1.0), val=(0.5, 1.0))
        if rng.random() < 0.5:  # A-frame floor sign
            h, w = _u(rng, 0.6, 0.9), _u(rng, 0.3, 0.5)
            tilt = math.radians(12)
            return [
                ("box", (0.02, w, h), _at(s * h / 2 * math.sin(tilt), 0, h / 2 * math.cos(tilt), rotation_y(-s * tilt)), board)
                for s in (1, -1)
            ]
        h = _u(rng, 1.4, 2.0)
        return [
            ("cylinder", (0.2, 0.03), _at(0, 0, 0.015), dark),
            ("cylinder", (0.025, h), _at(0, 0, h / 2), (0.6, 0.6, 0.62, 1.0)),
            ("box", (0.03, _u(rng, 0.4, 0.7), _u(rng, 0.3, 0.6)), _at(0, 0, h - 0.2), board),
        ]
    if kind == "cleaning_cart":
        body = _rgba(rng, val=(0.2, 0.9))
        parts = [
            ("box", (0.7, 0.45, 0.05), _at(0, 0, 0.15), body),
            ("box", (0.7, 0.45, 0.05), _at(0, 0, 0.6), body),
            ("cylinder", (0.2, 0.55), _at(0.15, 0, 0.45), _rgba(rng)),
            ("box", (0.3, 0.4, 0.35), _at(-0.18, 0, 0.35), _rgba(rng)),
            ("cylinder", (0.015, 0.45), _at(-0.38, 0, 0.95, rotation_x(math.pi / 2)), dark),
        ]
        parts += [("cylinder", (0.015, 0.8), _at(-0.35, s * 0.2, 0.55), body) for s in (1, -1)]
        parts += [("sphere", (0.05,), _at(sx * 0.3, sy * 0.18, 0.05), dark) for sx in (1, -1) for sy in (1, -1)]
        return parts
    if kind == "baggage_cart":  # a flat platform cart with a single tall handle frame
        length, width = _u(rng, 0.9, 1.3), _u(rng, 0.55, 0.75)
        c = _rgba(rng, sat=(0.0, 0.8))
        parts = [("box", (length, width, 0.04), _at(0, 0, 0.2), c)]
        parts += [("cylinder", (0.015, 0.8), _at(-length / 2, s * width / 2.2, 0.6), c) for s in (1, -1)]
        parts.append(("cylinder", (0.015, width / 1.1), _at(-length / 2, 0, 1.0, rotation_x(math.pi / 2)), c))
        parts += [("sphere", (0.08,), _at(sx * length * 0.4, sy * width * 0.4, 0.08), dark) for sx in (1, -1) for sy in (1, -1)]
        return parts
    if kind == "robot":
        h, r = _u(rng, 0.5, 1.5), _u(rng, 0.2, 0.35)
        c = _rgba(rng, sat=(0, 0.4), val=(0.5, 0.95))
        if rng.random() < 0.5:
            return [("cylinder", (r, h), _at(0, 0, h / 2 + 0.03), c), ("box", (0.05, r, 0.1), _at(r, 0, h * 0.7), _rgba(rng, sat=(0.8, 1), val=(0.8, 1)))]
        return [("box", (2 * r, 1.6 * r, h), _at(0, 0, h / 2 + 0.03), c), ("sphere", (0.06,), _at(0, 0, h + 0.06), _rgba(rng, sat=(0.8, 1), val=(0.8, 1)))]
    raise ValueError(f"unknown prop kind {kind!r}; known: {list(PROP_KINDS)}")


def prop_radius_m(parts: list[Part]) -> float:
    """Radius (m) of a disc around the body origin that holds every part's centre plus its size."""
    return max(float(np.hypot(*p[2][:2, 3])) + max(p[1]) / 2 for p in parts)
