"""Procedural textures for dataset scene randomisation: floors and walls of halls never seen.

Each function returns an ``(H, W, 3)`` uint8 RGB image drawn from ``rng``. A floor texture
covers the whole hall floor once (the floor quad maps it 0..1), so its pattern scale is given
in tiles across the image; a wall texture covers one wall face.
"""

from __future__ import annotations

import colorsys

import cv2
import numpy as np

FLOOR_KINDS = ("tiles", "terrazzo", "stripes", "gradient", "checker", "planks")
WALL_KINDS = ("plain", "bands", "gradient", "panels", "noise")


def _colour(rng: np.random.Generator, sat: tuple[float, float] = (0.0, 0.5), val: tuple[float, float] = (0.35, 0.95)) -> np.ndarray:
    r, g, b = colorsys.hsv_to_rgb(float(rng.random()), float(rng.uniform(*sat)), float(rng.uniform(*val)))
    return np.array([r, g, b]) * 255.0


def _smooth_noise(rng: np.random.Generator, size: int, cells: int) -> np.ndarray:
    """``(size, size)`` noise in about [-1, 1] with features ``size / cells`` px across."""
    coarse = rng.uniform(-1.0, 1.0, (cells + 1, cells + 1)).astype(np.float32)
    return cv2.resize(coarse, (size, size), interpolation=cv2.INTER_CUBIC)


def floor_texture(rng: np.random.Generator, size: int = 1024) -> np.ndarray:
    """A floor: tiles, terrazzo speckle, stripes, a gradient, a checker or planks."""
    kind = FLOOR_KINDS[int(rng.integers(len(FLOOR_KINDS)))]
    base = _colour(rng)
    img = np.empty((size, size, 3), np.float32)
    img[:] = base
    if kind in ("tiles", "checker"):
        n = int(rng.integers(12, 48))
        px = size / n
        idx = (np.arange(size) // px).astype(int)
        if kind == "checker":
            other = _colour(rng)
            mask = (idx[:, None] + idx[None, :]) % 2 == 1
            img[mask] = other
        else:
            shade = rng.uniform(-12, 12, (n + 1, n + 1))
            img += shade[idx[:, None], idx[None, :]][..., None]
        grout = float(rng.uniform(0.45, 0.85))
        lines = (np.arange(size) % px) < max(1.0, px * 0.06)
        img[lines, :] *= grout
        img[:, lines] *= grout
    elif kind == "terrazzo":
        speck = rng.random((size, size)) < rng.uniform(0.02, 0.12)
        img[speck] = _colour(rng, val=(0.1, 1.0))
        img += 10 * _smooth_noise(rng, size, int(rng.integers(4, 16)))[..., None]
    elif kind == "stripes":
        period = int(rng.integers(16, 120))
        other = _colour(rng)
        t = np.arange(size)
        band = (t % period) < period * rng.uniform(0.2, 0.6)
        if rng.random() < 0.5:
            img[band, :] = other
        else:
            img[:, band] = other
    elif kind == "gradient":
        other = _colour(rng)
        t = np.linspace(0.0, 1.0, size, dtype=np.float32)
        w = t[:, None] if rng.random() < 0.5 else t[None, :]
        img = base * (1 - w[..., None]) + other * w[..., None]
        img = np.broadcast_to(img, (size, size, 3)).astype(np.float32).copy()
    else:  # planks
        n = int(rng.integers(30, 90))
        px = size / n
        idx = (np.arange(size) // px).astype(int)
        shade = rng.uniform(-25, 25, n + 1)
        img += shade[idx][None, :, None]
        img += 6 * _smooth_noise(rng, size, 64)[..., None]
        img[:, (np.arange(size) % px) < 1.0] *= 0.6
    img += rng.normal(0.0, rng.uniform(0.0, 5.0), img.shape).astype(np.float32)
    return np.clip(img, 0, 255).astype(np.uint8)


def wall_texture(rng: np.random.Generator, size: int = 512) -> np.ndarray:
    """A wall face: plain, horizontal bands, a gradient, panels or soft noise."""
    kind = WALL_KINDS[int(rng.integers(len(WALL_KINDS)))]
    base = _colour(rng, sat=(0.0, 0.4), val=(0.45, 0.97))
    img = np.empty((size, size, 3), np.float32)
    img[:] = base
    if kind == "bands":
        for _ in range(int(rng.integers(1, 4))):
            r0 = int(rng.integers(0, size - 8))
            img[r0 : r0 + int(rng.integers(4, size // 4))] = _colour(rng, sat=(0.0, 0.9))
    elif kind == "gradient":
        t = np.linspace(0.0, 1.0, size, dtype=np.float32)[:, None, None]
        img = base * (1 - t) + _colour(rng) * t
        img = np.broadcast_to(img, (size, size, 3)).astype(np.float32).copy()
    elif kind == "panels":
        n = int(rng.integers(3, 12))
        px = size / n
        img[:, (np.arange(size) % px) < 2] *= 0.7
    elif kind == "noise":
        img += 18 * _smooth_noise(rng, size, int(rng.integers(3, 12)))[..., None]
    return np.clip(img, 0, 255).astype(np.uint8)
