"""The UMCP ONNX model under onnxruntime: load, check its metadata, run one letterboxed image.

No torch here: this is what the robot runs.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from trolleybot.perception.letterbox import Letterbox, letterbox_image
from trolleybot.settings import KEYPOINT_NAMES

OUTPUT_NAMES = ("boxes", "scores", "keypoints", "yaw_logits")


class ModelError(RuntimeError):
    """The model file is missing, unreadable or not a trolleybot UMCP model."""


class UmcpOnnx:
    """An onnxruntime session of a UMCP model.

    Parameters
    ----------
    path : ONNX file
    threads : intra-op threads (the benchmark figures use 2)
    providers : onnxruntime providers; default CUDA when present, else CPU
    spinning : whether idle intra-op threads spin waiting for work (onnxruntime's default). Where
        perception shares its cores with physics and the executive, spinning threads take CPU the
        others need; ``False`` sets ``session.intra_op.allow_spinning = 0``.
    """

    def __init__(self, path: str | Path, threads: int = 2, providers: list[str] | None = None, spinning: bool = True) -> None:
        import onnxruntime as ort

        self.path = Path(path)
        if not self.path.is_file():
            raise ModelError(f"{self.path}: model file not found")
        if threads < 1:
            raise ValueError(f"threads must be >= 1, got {threads}")
        opts = ort.SessionOptions()
        opts.intra_op_num_threads = threads
        opts.inter_op_num_threads = 1
        opts.log_severity_level = 3
        if not spinning:
            opts.add_session_config_entry("session.intra_op.allow_spinning", "0")
        self.session_options = {"intra_op_num_threads": threads, "inter_op_num_threads": 1, "session.intra_op.allow_spinning": "1" if spinning else "0"}
        available = ort.get_available_providers()
        if providers is None:
            providers = [p for p in ("CUDAExecutionProvider", "CPUExecutionProvider") if p in available]
        try:
            self.session = ort.InferenceSession(str(self.path), opts, providers=providers)
        except Exception as e:  # onnxruntime raises its own exception types for corrupt files
            raise ModelError(f"{self.path}: onnxruntime cannot load it: {e}") from e
        meta = self.session.get_modelmeta().custom_metadata_map
        if meta.get("trolleybot.model") != "umcp":
            raise ModelError(f"{self.path}: not a trolleybot UMCP model (metadata {sorted(meta)})")
        names = json.loads(meta["trolleybot.keypoint_names"])
        if names != list(KEYPOINT_NAMES):
            raise ModelError(f"{self.path}: keypoints {names} differ from this build's {list(KEYPOINT_NAMES)}")
        self.metadata = meta
        self.input_hw: tuple[int, int] = tuple(json.loads(meta["trolleybot.input_hw"]))  # type: ignore[assignment]
        self.variant = meta["trolleybot.variant"]
        self.yaw_target = meta["trolleybot.yaw_target"]
        self.providers = self.session.get_providers()

    def preprocess(self, rgb: np.ndarray) -> tuple[np.ndarray, Letterbox]:
        """``rgb (H, W, 3) uint8`` -> network input ``(1, 3, h, w) float32`` and its letterbox."""
        boxed, lb = letterbox_image(rgb, self.input_hw)
        x = np.ascontiguousarray(boxed.transpose(2, 0, 1)[None], dtype=np.float32) / np.float32(255.0)
        return x, lb

    def run(self, x: np.ndarray) -> dict[str, np.ndarray]:
        """Per-anchor outputs for one input, batch dimension removed."""
        outs = self.session.run(list(OUTPUT_NAMES), {"images": x})
        return {k: v[0] for k, v in zip(OUTPUT_NAMES, outs, strict=True)}
