"""UMCP perception: network (training only), ONNX runtime, decoding, geometry, rear-plane refinement."""
