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
        self.metadata = meta
        names = self._meta_json("trolleybot.keypoint_names", list)
        if names != list(KEYPOINT_NAMES):
            raise ModelError(f"{self.path}: keypoints {names} differ from this build's {list(KEYPOINT_NAMES)}")
        hw = self._meta_json("trolleybot.input_hw", list)
        if len(hw) != 2 or not all(isinstance(v, int) and not isinstance(v, bool) and 32 <= v <= 4096 and v % 32 == 0 for v in hw):
            raise ModelError(f"{self.path}: metadata trolleybot.input_hw is {hw}: expected [height, width], multiples of 32 from 32 to 4096")
        self.input_hw: tuple[int, int] = (hw[0], hw[1])
        self.variant = self._meta_str("trolleybot.variant")
        self.yaw_target = self._meta_str("trolleybot.yaw_target")
        self._check_graph()
        self.providers = self.session.get_providers()

    def _meta_str(self, key: str) -> str:
        value = self.metadata.get(key)
        if not value:
            raise ModelError(f"{self.path}: metadata {key} is missing")
        return value

    def _meta_json(self, key: str, kind: type):
        text = self._meta_str(key)
        try:
            value = json.loads(text)
        except json.JSONDecodeError:
            raise ModelError(f"{self.path}: metadata {key} is not JSON: {text[:60]!r}") from None
        if not isinstance(value, kind):
            raise ModelError(f"{self.path}: metadata {key} is {value!r}, not a {kind.__name__}")
        return value

    def _check_graph(self) -> None:
        """The graph's input and outputs are what decoding expects: one ``images`` input of
        ``(1, 3, h, w)`` float at the metadata's input size, and every output by name."""
        inputs = self.session.get_inputs()
        if len(inputs) != 1 or inputs[0].name != "images" or inputs[0].type != "tensor(float)":
            raise ModelError(f"{self.path}: expected one float input named 'images', the graph has {[(i.name, i.type) for i in inputs]}")
        shape = inputs[0].shape
        h, w = self.input_hw
        fixed = [d if isinstance(d, int) else None for d in shape]
        if len(shape) != 4 or fixed[1] not in (3, None) or fixed[2] not in (h, None) or fixed[3] not in (w, None):
            raise ModelError(f"{self.path}: the graph's input is {shape} but the metadata says input_hw {[h, w]}: expected [1, 3, {h}, {w}]")
        missing = sorted(set(OUTPUT_NAMES) - {o.name for o in self.session.get_outputs()})
        if missing:
            raise ModelError(f"{self.path}: the graph lacks the outputs {missing}")

    def preprocess(self, rgb: np.ndarray) -> tuple[np.ndarray, Letterbox]:
        """``rgb (H, W, 3) uint8`` -> network input ``(1, 3, h, w) float32`` and its letterbox."""
        boxed, lb = letterbox_image(rgb, self.input_hw)
        x = np.ascontiguousarray(boxed.transpose(2, 0, 1)[None], dtype=np.float32) / np.float32(255.0)
        return x, lb

    def run(self, x: np.ndarray) -> dict[str, np.ndarray]:
        """Per-anchor outputs for one input, batch dimension removed."""
        outs = self.session.run(list(OUTPUT_NAMES), {"images": x})
        return {k: v[0] for k, v in zip(OUTPUT_NAMES, outs, strict=True)}
