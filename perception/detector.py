"""`detect(image)`: camera frame in, trolley detections out (onnxruntime, numpy, OpenCV; no torch).

The model file is checked against the sha256 in its model card before it is loaded, so a
truncated or altered file fails loudly instead of producing wrong poses.
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from importlib import resources
from pathlib import Path

import numpy as np

from trolleybot.perception.model_card import card_sha256, file_sha256
from trolleybot.perception.onnx_model import ModelError, UmcpOnnx
from trolleybot.perception.postprocess import NmsConfig, postprocess


class ImageError(ValueError):
    """An input image or depth map that perception cannot use (names what is wrong)."""


@dataclass(frozen=True)
class Detection:
    """One trolley in one image (camera-image pixels).

    Attributes
    ----------
    box : (4,) xyxy, pixel edges
    score : float in [0, 1]
    keypoints : (6, 2) (u, v) pixel centres, in ``KEYPOINT_NAMES`` order
    keypoint_conf : (6,) visibility confidence in [0, 1]
    yaw_probs : (360,) distribution over one-degree bins (the model's yaw convention)
    yaw_deg : float, decoded estimate in (-180, 180]
    yaw_sigma_deg : float, spread of the distribution around the estimate
    yaw_target : ``"observation"`` (relative to the viewing ray) or ``"camera"``
    """

    box: np.ndarray
    score: float
    keypoints: np.ndarray
    keypoint_conf: np.ndarray
    yaw_probs: np.ndarray
    yaw_deg: float
    yaw_sigma_deg: float
    yaw_target: str


def check_rgb(image: np.ndarray) -> None:
    """Raise ``ImageError`` unless ``image`` is a non-empty ``(H, W, 3) uint8`` array."""
    if not isinstance(image, np.ndarray):
        raise ImageError(f"image must be a numpy array, got {type(image).__name__}")
    if image.dtype != np.uint8:
        raise ImageError(f"image must be uint8 RGB, got dtype {image.dtype}")
    if image.ndim != 3 or image.shape[2] != 3:
        raise ImageError(f"image must be (H, W, 3) RGB, got shape {image.shape}")
    if image.shape[0] < 8 or image.shape[1] < 8:
        raise ImageError(f"image is empty or too small: {image.shape[1]}x{image.shape[0]}")


def default_model() -> Path:
    """The shipped model, ``models/umcp.onnx`` (package data of ``trolleybot.models``)."""
    return Path(str(resources.files("trolleybot.models"))) / "umcp.onnx"


class Detector:
    """The UMCP detector.

    Parameters
    ----------
    model : ONNX file (default: the shipped ``models/umcp.onnx``)
    card : model card holding the file's sha256 (default: the ``.md`` beside the model);
        ``verify=False`` skips the check (tests of freshly exported models)
    threads : onnxruntime intra-op threads
    nms : detection filtering
    """

    def __init__(self, model: str | Path | None = None, card: str | Path | None = None, threads: int = 2, nms: NmsConfig = NmsConfig(), verify: bool = True, spinning: bool = True) -> None:  # noqa: B008
        path = Path(model) if model is not None else default_model()
        if not path.is_file():
            raise ModelError(f"{path}: model file not found")
        if verify:
            card_path = Path(card) if card is not None else path.with_suffix(".md")
            if not card_path.is_file():
                raise ModelError(f"{card_path}: model card not found (it holds the sha256 {path.name} is checked against)")
            try:
                want = card_sha256(card_path)
            except ValueError as e:
                raise ModelError(str(e)) from e
            got = file_sha256(path)
            if got != want:
                raise ModelError(f"{path}: sha256 {got[:16]}... does not match {want[:16]}... in {card_path}: the file is truncated, altered or not the model the card describes")
        self.model = UmcpOnnx(path, threads=threads, spinning=spinning)
        self.nms = nms

    def detect(self, image: np.ndarray, timings: dict[str, float] | None = None) -> list[Detection]:
        """Trolleys in ``image (H, W, 3) uint8 RGB``, best score first.

        ``timings``, when given, receives the seconds spent in ``preprocess``, ``inference`` and
        ``decode``.
        """
        check_rgb(image)
        t0 = time.perf_counter()
        x, lb = self.model.preprocess(image)
        t1 = time.perf_counter()
        out = self.model.run(x)
        t2 = time.perf_counter()
        raw = postprocess(out["boxes"], out["scores"], out["keypoints"], out["yaw_logits"], self.nms)
        dets = []
        for i in range(len(raw)):
            box = np.concatenate((lb.edges_to_image(raw.boxes[i, :2]), lb.edges_to_image(raw.boxes[i, 2:])))
            box[[0, 2]] = np.clip(box[[0, 2]], 0, image.shape[1])
            box[[1, 3]] = np.clip(box[[1, 3]], 0, image.shape[0])
            dets.append(
                Detection(
                    box=box,
                    score=float(raw.scores[i]),
                    keypoints=lb.points_to_image(raw.keypoints[i, :, :2]),
                    keypoint_conf=raw.keypoints[i, :, 2].copy(),
                    yaw_probs=raw.yaw_probs[i],
                    yaw_deg=float(raw.yaw_deg[i]),
                    yaw_sigma_deg=float(raw.yaw_sigma_deg[i]),
                    yaw_target=self.model.yaw_target,
                )
            )
        if timings is not None:
            timings.update(preprocess=t1 - t0, inference=t2 - t1, decode=time.perf_counter() - t2)
        return dets
