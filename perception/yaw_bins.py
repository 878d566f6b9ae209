"""Yaw as a distribution over 360 one-degree bins: circular-Gaussian targets and decoding.

Bin ``i`` covers ``[i - 0.5, i + 0.5)`` degrees, so bin 0 is centred on 0 deg and bin 359 on
-1 deg. numpy only: the runtime decodes with this module, training builds its targets with it.
"""

from __future__ import annotations

import numpy as np

YAW_BINS = 360
BIN_DEG = 360.0 / YAW_BINS


def circular_distance_bins(yaw_deg: np.ndarray) -> np.ndarray:
    """Circular distance (in bins, fractional) from each yaw to every bin centre.

    ``yaw_deg (N,)`` -> ``(N, 360)``.
    """
    centres = np.arange(YAW_BINS) * BIN_DEG
    d = np.abs(np.asarray(yaw_deg, dtype=np.float64)[:, None] % 360.0 - centres[None, :])
    return np.minimum(d, 360.0 - d) / BIN_DEG


def gaussian_targets(yaw_deg: np.ndarray, sigma_deg: float) -> np.ndarray:
    """Normalised circular-Gaussian target distributions, ``(N,)`` degrees -> ``(N, 360)``.

    The Gaussian is centred on the exact yaw (not its bin), so the decoded mean of a target gives
    the yaw back to well below a bin.
    """
    if not sigma_deg > 0:
        raise ValueError(f"sigma_deg must be > 0, got {sigma_deg}")
    d = circular_distance_bins(yaw_deg) * BIN_DEG
    g = np.exp(-0.5 * (d / sigma_deg) ** 2)
    return (g / g.sum(axis=1, keepdims=True)).astype(np.float32)


def onehot_targets(yaw_deg: np.ndarray) -> np.ndarray:
    """One-hot targets on the nearest bin, ``(N,)`` degrees -> ``(N, 360)``."""
    idx = np.rint(np.asarray(yaw_deg, dtype=np.float64) % 360.0 / BIN_DEG).astype(int) % YAW_BINS
    out = np.zeros((len(idx), YAW_BINS), np.float32)
    out[np.arange(len(idx)), idx] = 1.0
    return out


def softmax(logits: np.ndarray) -> np.ndarray:
    """Softmax over the last axis."""
    z = np.asarray(logits, dtype=np.float64)
    z = z - z.max(axis=-1, keepdims=True)
    e = np.exp(z)
    return e / e.sum(axis=-1, keepdims=True)


def decode(probs: np.ndarray, window_deg: float = 20.0) -> tuple[np.ndarray, np.ndarray]:
    """Soft-argmax on the circle: the circular mean of the mass within ``window_deg`` of the peak.

    Taking the mean only near the peak keeps a second mode (the trolley seen front-to-back) from
    pulling the estimate; the spread in that window is the uncertainty.

    Parameters
    ----------
    probs : (N, 360) array
        Yaw distributions (rows sum to 1).
    window_deg : float
        Half-width of the window around the most likely bin, degrees.

    Returns
    -------
    yaw_deg : (N,) array
        Estimates in (-180, 180] degrees.
    sigma_deg : (N,) array
        Circular standard deviation within the window, degrees.
    """
    p = np.atleast_2d(np.asarray(probs, dtype=np.float64))
    if p.shape[-1] != YAW_BINS:
        raise ValueError(f"yaw distributions must have {YAW_BINS} bins, got shape {p.shape}")
    peak = p.argmax(axis=1)
    offsets = np.arange(-int(window_deg / BIN_DEG), int(window_deg / BIN_DEG) + 1)
    idx = (peak[:, None] + offsets[None, :]) % YAW_BINS
    w = np.take_along_axis(p, idx, axis=1)
    ang = np.radians(idx * BIN_DEG)
    c, s = (w * np.cos(ang)).sum(1), (w * np.sin(ang)).sum(1)
    total = np.maximum(w.sum(1), 1e-12)
    yaw = np.degrees(np.arctan2(s, c))
    r = np.clip(np.hypot(c, s) / total, 1e-12, 1.0)
    sigma = np.degrees(np.sqrt(-2.0 * np.log(r)))
    return wrap_deg(yaw), sigma


def wrap_deg(a: np.ndarray) -> np.ndarray:
    """Angles to (-180, 180] degrees."""
    a = np.asarray(a, dtype=np.float64)
    out = -((-a + 180.0) % 360.0 - 180.0)
    return out


def angular_error_deg(a_deg: np.ndarray, b_deg: np.ndarray) -> np.ndarray:
    """Absolute wrapped difference, in [0, 180] degrees."""
    return np.abs(wrap_deg(np.asarray(a_deg) - np.asarray(b_deg)))
