"""A model file whose metadata or graph does not fit is refused when it loads, naming what is
wrong, not at the first frame (a mission used to leave only its bag behind)."""

from __future__ import annotations

import hashlib
import json

import pytest

from trolleybot.cli import main
from trolleybot.perception.detector import default_model
from trolleybot.perception.onnx_model import ModelError, UmcpOnnx

onnx = pytest.importorskip("onnx", reason="the onnx package edits the test models")


def _edited(tmp_path, **meta) -> str:
    """The shipped model with metadata keys set (a value of None removes the key)."""
    model = onnx.load(str(default_model()))
    props = {p.key: p.value for p in model.metadata_props}
    for key, value in meta.items():
        key = f"trolleybot.{key}"
        if value is None:
            props.pop(key, None)
        else:
            props[key] = value if isinstance(value, str) else json.dumps(value)
    del model.metadata_props[:]
    for k, v in props.items():
        model.metadata_props.add(key=k, value=v)
    path = tmp_path / "edited.onnx"
    onnx.save(model, str(path))
    (tmp_path / "edited.md").write_text(f"# a card for the edited model\n\nsha256: {hashlib.sha256(path.read_bytes()).hexdigest()}\n")
    return str(path)


@pytest.mark.parametrize(
    ("meta", "message"),
    [
        ({"input_hw": [0, 0]}, "input_hw is [0, 0]"),
        ({"input_hw": [320, 256]}, "the graph's input is [1, 3, 288, 384] but the metadata says input_hw [320, 256]"),
        ({"input_hw": "[288, 384"}, "input_hw is not JSON"),
        ({"input_hw": {"h": 288}}, "is {'h': 288}, not a list"),
        ({"keypoint_names": None}, "metadata trolleybot.keypoint_names is missing"),
        ({"keypoint_names": ["a", "b"]}, "keypoints ['a', 'b'] differ"),
        ({"variant": None}, "metadata trolleybot.variant is missing"),
        ({"yaw_target": ""}, "metadata trolleybot.yaw_target is missing"),
    ],
    ids=["zero-size", "other-size-than-graph", "not-json", "not-a-list", "no-keypoint-names", "other-keypoints", "no-variant", "empty-yaw-target"],
)
def test_a_model_whose_metadata_does_not_fit_is_refused_at_load(tmp_path, meta, message, capsys):
    path = _edited(tmp_path, **meta)
    with pytest.raises(ModelError) as info:
        UmcpOnnx(path, threads=1)
    assert message in str(info.value) and "edited.onnx" in str(info.value)
    img = tmp_path / "x.png"
    import cv2
    import numpy as np

    cv2.imwrite(str(img), np.zeros((480, 640, 3), np.uint8))
    assert main(["perceive", str(img), "--model", path, "--out", str(tmp_path / "out")]) == 2
    assert message in capsys.readouterr().err


def test_the_shipped_model_passes_the_checks():
    m = UmcpOnnx(default_model(), threads=1)
    assert m.input_hw == (288, 384) and m.variant and m.yaw_target
