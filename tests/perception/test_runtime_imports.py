"""The robot's perception modules run without torch."""

import subprocess
import sys

RUNTIME_MODULES = [
    "trolleybot.perception.letterbox",
    "trolleybot.perception.postprocess",
    "trolleybot.perception.yaw_bins",
    "trolleybot.perception.geometry",
    "trolleybot.perception.metrics",
    "trolleybot.perception.coco",
    "trolleybot.perception.detector",
    "trolleybot.perception.localise",
    "trolleybot.perception.rear_plane",
    "trolleybot.perception.tracker",
    "trolleybot.perception.perceive",
    "trolleybot.perception.model_card",
    "trolleybot.perception.onnx_model",
    "trolleybot.perception.evaluate",
]


def test_no_runtime_module_imports_torch():
    code = "import sys\n" + "".join(f"import {m}\n" for m in RUNTIME_MODULES) + "print(sorted(m for m in sys.modules if m.split('.')[0] == 'torch'))"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "[]", out.stdout


def test_model_errors_name_the_file(tmp_path):
    import pytest

    from trolleybot.perception.onnx_model import ModelError, UmcpOnnx

    with pytest.raises(ModelError, match="not found"):
        UmcpOnnx(tmp_path / "missing.onnx")
    bad = tmp_path / "bad.onnx"
    bad.write_bytes(b"not a model")
    with pytest.raises(ModelError, match="bad.onnx"):
        UmcpOnnx(bad)
