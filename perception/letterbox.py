"""Letterboxing: fit a camera image into the network's input size, and map coordinates back.

Shared by training (the dataset cache) and the runtime, so both see the same pixels. Pixel centres
are at integer coordinates (OpenCV); box edges are at pixel boundaries.
"""

from __future__ import annotations

from dataclasses import dataclass

import cv2
import numpy as np


@dataclass(frozen=True)
class Letterbox:
    """Uniform scale then symmetric padding: ``input = scale * image + pad``."""

    scale: float
    pad_x: float
    pad_y: float

    @staticmethod
    def fit(image_hw: tuple[int, int], input_hw: tuple[int, int]) -> Letterbox:
        """The letterbox that fits an image of ``image_hw`` into ``input_hw`` (both (H, W))."""
        s = min(input_hw[0] / image_hw[0], input_hw[1] / image_hw[1])
        new_w, new_h = round(image_hw[1] * s), round(image_hw[0] * s)
        return Letterbox(s, (input_hw[1] - new_w) // 2, (input_hw[0] - new_h) // 2)

    def edges_to_input(self, xy: np.ndarray) -> np.ndarray:
        """Box-edge coordinates ``(..., 2)`` from the image to the network input."""
        return np.asarray(xy, np.float64) * self.scale + (self.pad_x, self.pad_y)

    def edges_to_image(self, xy: np.ndarray) -> np.ndarray:
        """Box-edge coordinates ``(..., 2)`` from the network input back to the image."""
        return (np.asarray(xy, np.float64) - (self.pad_x, self.pad_y)) / self.scale

    def points_to_input(self, uv: np.ndarray) -> np.ndarray:
        """Pixel-centre coordinates ``(..., 2)`` from the image to the network input."""
        return (np.asarray(uv, np.float64) + 0.5) * self.scale - 0.5 + (self.pad_x, self.pad_y)

    def points_to_image(self, uv: np.ndarray) -> np.ndarray:
        """Pixel-centre coordinates ``(..., 2)`` from the network input back to the image."""
        return (np.asarray(uv, np.float64) - (self.pad_x, self.pad_y) + 0.5) / self.scale - 0.5


def letterbox_image(rgb: np.ndarray, input_hw: tuple[int, int]) -> tuple[np.ndarray, Letterbox]:
    """Resize (area filter) and pad ``rgb (H, W, 3) uint8`` into ``input_hw``; grey padding."""
    lb = Letterbox.fit(rgb.shape[:2], input_hw)
    new_w, new_h = round(rgb.shape[1] * lb.scale), round(rgb.shape[0] * lb.scale)
    resized = rgb if (new_w, new_h) == (rgb.shape[1], rgb.shape[0]) else cv2.resize(rgb, (new_w, new_h), interpolation=cv2.INTER_AREA)
    out = np.full((input_hw[0], input_hw[1], 3), 114, np.uint8)
    out[int(lb.pad_y) : int(lb.pad_y) + new_h, int(lb.pad_x) : int(lb.pad_x) + new_w] = resized
    return out, lb
