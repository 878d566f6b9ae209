"""How kind the twin is: realism profiles (``config/realism.yaml``), ``ideal`` or ``d435i``.

``ideal`` is the twin as it was built for control work: depth noise independent per pixel, the
camera exactly where the robot believes it is. ``d435i`` gives what an active stereo camera on a
real robot gives:

- depth from disparity: the matcher's subpixel error ``subpixel_px`` becomes a depth error
  ``z**2 * subpixel_px / (fx * baseline_m)`` (Intel's D400 depth-error formula), spatially
  correlated over ``correlation_px`` (stereo matching works on windows, so neighbouring pixels
  err together and a plane fit cannot average it away), with flying pixels between foreground
  and background at depth edges and holes where the second imager cannot see (the occlusion
  band left of a near object, ``fx * baseline * (1/z_near - 1/z_far)`` pixels wide);
- a camera mounting error per run, unknown to the robot (its camera model stays the nominal one).

Figures: the D435/D435i has a 50 mm stereo baseline and a subpixel RMS of about 0.08 px in
Intel's depth-quality tests; at fx = 615 px that is about 2.6 mm at 1 m and 94 mm at 6 m.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields
from pathlib import Path
from typing import Literal

import cv2
import numpy as np

from trolleybot.config import ConfigError, config_path, load, quantity


@dataclass(frozen=True)
class StereoDepthConfig:
    """Depth from a rectified stereo pair whose reference imager is the depth frame."""

    baseline_m: float = quantity("m", gt=0)
    subpixel_px: float = quantity("px", ge=0)  # RMS disparity error of the matcher
    correlation_px: float = quantity("px", ge=1)  # the correlated part's scale (matching window)
    correlated_fraction: float = quantity("1", ge=0, le=1)  # of the disparity error's variance
    flying_pixel_prob: float = quantity("1", ge=0, le=1)  # an edge pixel that is not dropped reads between fg and bg
    shadows: bool  # holes where the second imager is occluded


@dataclass(frozen=True)
class MountErrorConfig:
    """The camera's true mounting against the nominal one: uniform within these, per run."""

    position_m: float = quantity("m", ge=0)  # each axis
    angle_deg: float = quantity("deg", ge=0)  # roll, pitch and yaw each


@dataclass(frozen=True)
class ColourConfig:
    """The colour stream's sensor effects (zero everywhere: a perfect camera)."""

    noise_dn: float = quantity("DN", ge=0)  # Gaussian read and shot noise, standard deviation in 8-bit steps
    exposure_s: float = quantity("s", ge=0, le=0.1)  # shutter time: turning smears the image by omega * exposure * fx px
    gain_range: tuple[float, float] = quantity("1", gt=0)  # auto-exposure's gain per run, uniform
    white_balance: float = quantity("1", ge=0, lt=1)  # each channel's gain off by up to this fraction per run

    def __post_init__(self) -> None:
        if self.gain_range[0] > self.gain_range[1]:
            raise ConfigError("the first bound must not exceed the second", key="gain_range", value=list(self.gain_range))

    @property
    def active(self) -> bool:
        return self.noise_dn > 0 or self.exposure_s > 0 or self.gain_range != (1.0, 1.0) or self.white_balance > 0


@dataclass(frozen=True)
class RealismProfile:
    """One profile: the depth model, the colour effects, the mounting error and the latencies."""

    depth: Literal["independent", "stereo"]
    stereo: StereoDepthConfig
    colour: ColourConfig
    mount_error: MountErrorConfig
    floor_friction: tuple[float, float] = quantity("1", gt=0, le=2)  # the floor's friction coefficient per run, uniform (1.0: the hall's)
    perception_latency_s: float = quantity("s", ge=0, le=1)  # frame to percept at the executive (in-process mission)
    command_latency_steps: int = quantity("", ge=0, le=10)  # control periods from command to motors


@dataclass(frozen=True)
class RealismConfig:
    """``config/realism.yaml``."""

    ideal: RealismProfile
    d435i: RealismProfile


PROFILES: tuple[str, ...] = tuple(f.name for f in fields(RealismConfig))  # one field per profile
# Missions and suites run the twin as a real camera and floor give it; ``ideal`` is for work on
# planning and control alone, and for the twin's own physics tests.
MISSION_REALISM = "d435i"


def load_realism(profile: str, path: str | Path | None = None) -> RealismProfile:
    """Profile ``profile`` (one of :data:`PROFILES`) of ``config/realism.yaml`` (or ``path``)."""
    profiles = list(PROFILES)
    if profile not in profiles:
        raise ConfigError(f"no such realism profile; profiles: {profiles}", key="realism", value=profile)
    return getattr(load(RealismConfig, path or config_path("realism.yaml")), profile)


def mount_error(cfg: MountErrorConfig, seed: int) -> np.ndarray:
    """``(4, 4)`` true optical frame in the nominal one for the run of ``seed``: a translation and
    a rotation drawn uniformly within ``cfg`` (a generator of its own: the run's other draws are
    the same with or without it)."""
    rng = np.random.default_rng([seed, 0x6D6F756E])  # "moun"
    dx = rng.uniform(-cfg.position_m, cfg.position_m, 3)
    roll, pitch, yaw = np.radians(rng.uniform(-cfg.angle_deg, cfg.angle_deg, 3))
    cr, sr, cp, sp, cy, sy = math.cos(roll), math.sin(roll), math.cos(pitch), math.sin(pitch), math.cos(yaw), math.sin(yaw)
    rz = np.array([[cy, -sy, 0], [sy, cy, 0], [0, 0, 1]])
    ry = np.array([[cp, 0, sp], [0, 1, 0], [-sp, 0, cp]])
    rx = np.array([[1, 0, 0], [0, cr, -sr], [0, sr, cr]])
    t = np.eye(4)
    t[:3, :3] = rz @ ry @ rx
    t[:3, 3] = dx
    return t


def correlated_field(shape: tuple[int, int], scale_px: float, rng: np.random.Generator) -> np.ndarray:
    """A zero-mean, unit-variance noise field ``(H, W)`` float32 correlated over about
    ``scale_px``: white noise on a grid ``scale_px`` apart, interpolated bilinearly, then normalised.

    Bilinear interpolation is separable: the grid is interpolated down the rows first (a small
    ``(H, gw)`` array), then along them, which keeps the full-size work to two products."""
    h, w = shape
    gh, gw = int(math.ceil(h / scale_px)) + 2, int(math.ceil(w / scale_px)) + 2
    grid = rng.standard_normal((gh, gw), dtype=np.float32)
    y = (np.arange(h, dtype=np.float32) + 0.5) / np.float32(scale_px)
    x = (np.arange(w, dtype=np.float32) + 0.5) / np.float32(scale_px)
    fy, fx = (y - np.floor(y))[:, None], (x - np.floor(x))[None, :]
    y0, x0 = np.floor(y).astype(int), np.floor(x).astype(int)
    rows = (1 - fy) * grid[y0] + fy * grid[y0 + 1]  # (H, gw), C-ordered (a column gather is not)
    field = np.ascontiguousarray(rows[:, x0]) * (1 - fx) + np.ascontiguousarray(rows[:, x0 + 1]) * fx
    # bilinear interpolation of unit white noise has a variance below one between the nodes
    field /= np.sqrt((1 - fy) ** 2 + fy**2) * np.sqrt((1 - fx) ** 2 + fx**2)
    return field


def occlusion_shadow(z: np.ndarray, fx_px: float, baseline_m: float) -> np.ndarray:
    """Mask ``(H, W)`` of pixels the second imager (``baseline_m`` to the right of the depth
    frame's imager) cannot see: pixel ``i`` of a row maps to column ``i - d_i`` in the second
    image (disparity ``d = fx * B / z``); a pixel ``j > i`` that lands at or left of it there is
    nearer and hides it."""
    h, w = z.shape
    d = np.float32(fx_px * baseline_m) / np.maximum(z, np.float32(1e-6))
    col = np.arange(w, dtype=np.float32)[None, :] - d  # where each pixel lands in the second image
    # min over j > i of col[j]: a suffix minimum, shifted by one
    suffix = np.minimum.accumulate(col[:, ::-1], axis=1)[:, ::-1]
    right = np.concatenate((suffix[:, 1:], np.full((h, 1), np.inf, np.float32)), axis=1)
    return right <= col - 0.5  # half a pixel: a plane seen at a slant is not its own shadow


_CROSS = cv2.getStructuringElement(cv2.MORPH_CROSS, (3, 3))  # a pixel and its 4 neighbours


def stereo_depth(z_true: np.ndarray, fx_px: float, cfg: StereoDepthConfig, edge_threshold_m: float, edge_dropout_prob: float, rng: np.random.Generator) -> np.ndarray:
    """Depth ``(H, W)`` (m, float32; NaN where the matcher gives nothing) from the true depth
    ``z_true`` (inf where nothing was hit): disparity error, flying pixels and dropouts at edges,
    occlusion holes. Range limits and random dropouts are the caller's (``add_depth_noise``).

    float32 throughout (a frame is 300 k pixels, 10 times a second): its 7 significant digits
    are far below the millimetres of a disparity error."""
    z = np.minimum(z_true.astype(np.float32), np.float32(1e6))
    fb = np.float32(fx_px * cfg.baseline_m)
    a = cfg.correlated_fraction
    noise = correlated_field(z.shape, cfg.correlation_px, rng)
    noise *= np.float32(math.sqrt(a))
    noise += np.float32(math.sqrt(1 - a)) * rng.standard_normal(z.shape, dtype=np.float32)
    noise *= np.float32(cfg.subpixel_px)
    noise += fb / z  # the disparity, with its error
    noisy = fb / np.maximum(noise, np.float32(1e-6))
    # edges: the matcher's window straddles two depths (the 4-neighbourhood's extremes)
    lo, hi = cv2.erode(z, _CROSS, borderType=cv2.BORDER_REPLICATE), cv2.dilate(z, _CROSS, borderType=cv2.BORDER_REPLICATE)
    edge = (hi - lo) > edge_threshold_m
    edge[0, :] = edge[-1, :] = edge[:, 0] = edge[:, -1] = False
    u = rng.random(z.shape, dtype=np.float32)
    drop = edge & (u < edge_dropout_prob)
    # the same draw decides a flying pixel among the edge pixels kept (u above the dropout share)
    fly = edge & ~drop & (u < edge_dropout_prob + (1 - edge_dropout_prob) * cfg.flying_pixel_prob) & (hi < 1e5)
    noisy[fly] = lo[fly] + rng.random(int(fly.sum()), dtype=np.float32) * (hi[fly] - lo[fly])
    if cfg.shadows:
        drop |= occlusion_shadow(z, fx_px, cfg.baseline_m)
    noisy[drop] = np.nan
    return noisy


def run_floor_friction(profile: RealismProfile, seed: int) -> float | None:
    """The floor's friction for the run of ``seed`` (a generator of its own), or None when the
    profile keeps the hall's."""
    lo, hi = profile.floor_friction
    if lo == hi == 1.0:
        return None
    return float(np.random.default_rng([seed, 0x666C6F6F]).uniform(lo, hi))  # "floo"


def run_colour_gains(cfg: ColourConfig, seed: int) -> np.ndarray:
    """Per-channel gains ``(3,)`` of a run: the exposure gain times a white-balance error, drawn
    from a generator of its own (the run's other draws are the same with or without them)."""
    rng = np.random.default_rng([seed, 0x636F6C6F])  # "colo"
    gain = rng.uniform(*cfg.gain_range)
    return gain * (1.0 + rng.uniform(-cfg.white_balance, cfg.white_balance, 3))


def colour_effects(rgb: np.ndarray, cfg: ColourConfig, gains: np.ndarray, omega_rad_s: float, fx_px: float, rng: np.random.Generator) -> np.ndarray:
    """The colour image ``(H, W, 3)`` uint8 as the sensor gives it: smeared sideways by the turn
    during the exposure (a box filter ``|omega| * exposure * fx`` px long, the image's edge
    columns repeated beyond it), scaled by the run's channel gains, with Gaussian noise, clipped
    to 8 bits."""
    img = rgb.astype(np.float32)
    length = abs(omega_rad_s) * cfg.exposure_s * fx_px
    if length >= 1.0:
        n = int(round(length))
        # cv2.blur centres an even kernel as the pad (n // 2 before, n - 1 - n // 2 after) does
        img = cv2.blur(img, (n, 1), anchor=(n // 2, 0), borderType=cv2.BORDER_REPLICATE)
    img *= gains.astype(np.float32)[None, None, :]
    if cfg.noise_dn > 0:
        img += rng.standard_normal(img.shape, dtype=np.float32) * np.float32(cfg.noise_dn)
    return np.clip(np.rint(img), 0, 255).astype(np.uint8)
