"""`trolleybot export`: a trained checkpoint to a static-shape ONNX model with its metadata.

The ONNX graph takes ``images (1, 3, H, W)`` float32 RGB in [0, 1] (letterboxed) and returns the
decoded per-anchor outputs of ``UMCP.predict``: ``boxes (1, A, 4)``, ``scores (1, A)``,
``keypoints (1, A, 6, 3)`` and ``yaw_logits (1, A, 360)``. NMS stays outside the graph (numpy), so
the runtime needs nothing but onnxruntime.
"""

from __future__ import annotations

import hashlib
import json
from pathlib import Path

import numpy as np
import torch

from trolleybot.perception.umcp.model import STRIDES, UMCP, build_model
from trolleybot.perception.yaw_bins import YAW_BINS
from trolleybot.settings import KEYPOINT_NAMES

OUTPUT_NAMES = ("boxes", "scores", "keypoints", "yaw_logits")
OPSET = 17


class _Predict(torch.nn.Module):
    def __init__(self, model: UMCP) -> None:
        super().__init__()
        self.model = model

    def forward(self, images: torch.Tensor) -> tuple[torch.Tensor, ...]:
        p = self.model.predict(images)
        return tuple(p[k] for k in OUTPUT_NAMES)


def load_checkpoint(path: Path) -> UMCP:
    """The EMA weights of a training checkpoint (``best.pt``) as an eval-mode model."""
    path = Path(path)
    if not path.exists():
        raise FileNotFoundError(f"{path}: no such checkpoint")
    ck = torch.load(path, map_location="cpu", weights_only=False)
    if "ema" not in ck or "variant" not in ck:
        raise ValueError(f"{path}: not a trolleybot UMCP checkpoint (keys {sorted(ck)})")
    model = build_model(ck["variant"], tuple(ck["input_hw"]))
    model.load_state_dict(ck["ema"])
    return model.eval()


def count_flops(model: UMCP, input_hw: tuple[int, int]) -> int:
    """Floating-point operations (2 per multiply-add) of one ``predict`` at ``input_hw``."""
    from torch.utils.flop_counter import FlopCounterMode

    with torch.no_grad(), FlopCounterMode(display=False) as counter:
        model.eval().predict(torch.zeros(1, 3, *input_hw))
    return int(counter.get_total_flops())


def metadata(model: UMCP, input_hw: tuple[int, int]) -> dict[str, str]:
    """What the runtime needs to use the model, stored in the ONNX file's metadata."""
    v = model.variant
    return {
        "trolleybot.model": "umcp",
        "trolleybot.variant": v.name,
        "trolleybot.input_hw": json.dumps(list(input_hw)),
        "trolleybot.input": "RGB float32 in [0, 1], NCHW, letterboxed with grey (114) padding",
        "trolleybot.keypoint_names": json.dumps(list(KEYPOINT_NAMES)),
        "trolleybot.yaw_bins": str(YAW_BINS),
        "trolleybot.yaw_target": v.yaw_target,
        "trolleybot.yaw_loss": v.yaw_loss,
        "trolleybot.yaw_sigma_deg": str(v.yaw_sigma_deg),
        "trolleybot.ofem": str(v.ofem).lower(),
        "trolleybot.params": str(sum(p.numel() for p in model.parameters())),
        "trolleybot.flops": str(count_flops(model, input_hw)),
        "trolleybot.strides": json.dumps(list(STRIDES)),
        "trolleybot.outputs": json.dumps(list(OUTPUT_NAMES)),
    }


def checkpoint_legs(path: Path) -> list[dict]:
    """The training legs a checkpoint records (``[]`` for one written before legs were kept)."""
    ck = torch.load(Path(path), map_location="cpu", weights_only=False)
    return list(ck.get("legs", [])) if isinstance(ck, dict) else []


def export_onnx(model: UMCP, path: Path, input_hw: tuple[int, int], legs: list[dict] | None = None) -> dict:
    """Export ``model`` at ``input_hw`` to ``path``; checks the file and returns its facts.

    ``legs`` (the training legs behind the weights) go into the metadata as
    ``trolleybot.training_legs``, so the model card can list how the file was made.
    """
    import onnx

    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    model = model.eval().float()
    dummy = torch.zeros(1, 3, *input_hw)
    tmp = path.with_suffix(".tmp.onnx")
    torch.onnx.export(
        _Predict(model),
        (dummy,),
        str(tmp),
        input_names=["images"],
        output_names=list(OUTPUT_NAMES),
        opset_version=OPSET,
        dynamo=False,
        do_constant_folding=True,
    )
    proto = onnx.load(str(tmp))
    meta = metadata(model, input_hw)
    if legs:
        meta["trolleybot.training_legs"] = json.dumps(legs)
    for k, v in meta.items():
        entry = proto.metadata_props.add()
        entry.key, entry.value = k, v
    onnx.checker.check_model(proto, full_check=True)
    onnx.save(proto, str(tmp))
    tmp.replace(path)
    digest = hashlib.sha256(path.read_bytes()).hexdigest()
    return {"path": str(path), "sha256": digest, "bytes": path.stat().st_size, "opset": OPSET, "input_hw": list(input_hw)}


def torch_outputs(model: UMCP, images: np.ndarray) -> dict[str, np.ndarray]:
    """The torch model's decoded outputs for ``images (1, 3, H, W)`` float32 (for parity checks)."""
    with torch.no_grad():
        p = model.eval().predict(torch.from_numpy(images))
    return {k: p[k].numpy() for k in OUTPUT_NAMES}
