"""The shipped trained model(s): ``umcp.onnx`` and its card ``umcp.md`` (package data)."""
