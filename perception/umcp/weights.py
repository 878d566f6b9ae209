"""Compact weights: what carries a trained network across machines, and getting it back from ONNX.

A *weights file* (``models/umcp_weights.pt``) holds the EMA weights in float16 with the variant,
the input size and the training legs that made them: a few MB, committed whenever training
advances, so ``trolleybot train --warm-start models/umcp_weights.pt`` on a fresh machine goes on
from there on the same deterministic dataset.

:func:`weights_from_onnx` recovers torch weights from an exported model, for a model that was
shipped before weights files existed. The exporter folds every Conv-BN pair into one
convolution, so each folded pair comes back as that convolution with a batch norm that
reproduces it exactly in eval mode; :func:`calibrate_batch_norms` then gives those batch norms
the statistics of their inputs, so that training mode (batch statistics) starts from the same
function too.
"""

from __future__ import annotations

import json
import tempfile
from pathlib import Path

import numpy as np
import torch

from trolleybot.perception.umcp.blocks import Conv
from trolleybot.perception.umcp.model import UMCP, build_model

WEIGHTS_FORMAT = "trolleybot-umcp-weights/1"


def save_weights(path: Path, model: UMCP, input_hw: tuple[int, int], legs: list[dict]) -> Path:
    """Write ``model``'s weights (float16) with its variant, input size and training ``legs``."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    state = {k: (v.half() if v.dtype.is_floating_point else v) for k, v in model.state_dict().items()}
    tmp = path.with_suffix(".tmp")
    torch.save({"format": WEIGHTS_FORMAT, "variant": model.variant.name, "input_hw": list(input_hw), "state": state, "legs": legs}, tmp)
    tmp.replace(path)
    return path


def load_weights(path: Path) -> tuple[UMCP, dict]:
    """The model of a weights file (float32, eval mode) and the file's contents.

    Raises
    ------
    FileNotFoundError
        When ``path`` does not exist.
    ValueError
        When it is not a trolleybot weights file, or its weights do not fit its variant.
    """
    path = Path(path)
    if not path.is_file():
        raise FileNotFoundError(f"{path}: no such weights file")
    try:
        ck = torch.load(path, map_location="cpu", weights_only=True)
    except Exception as e:  # noqa: BLE001 - torch raises many kinds for a bad file
        raise ValueError(f"{path}: not a readable torch file: {e}") from None
    if not isinstance(ck, dict) or ck.get("format") != WEIGHTS_FORMAT:
        raise ValueError(f"{path}: not a trolleybot UMCP weights file (format {ck.get('format') if isinstance(ck, dict) else type(ck).__name__!r})")
    model = build_model(ck["variant"], tuple(ck["input_hw"]))
    try:
        model.load_state_dict({k: v.float() if v.dtype.is_floating_point else v for k, v in ck["state"].items()})
    except RuntimeError as e:
        raise ValueError(f"{path}: weights do not fit variant {ck['variant']!r}: {str(e).splitlines()[0]}") from None
    return model.eval(), ck


def _folded(conv: Conv) -> tuple[np.ndarray, np.ndarray]:
    """Weight and bias of ``conv``'s Conv-BN pair folded into one convolution (eval mode)."""
    bn = conv.bn
    scale = (bn.weight / torch.sqrt(bn.running_var + bn.eps)).detach()
    w = conv.conv.weight.detach() * scale[:, None, None, None]
    b = (bn.bias - bn.running_mean * scale).detach()
    return w.numpy(), b.numpy()


def _initializers_by_use(path: Path) -> tuple[dict[str, np.ndarray], dict[tuple[str, int], str]]:
    """An ONNX file's initializers, and which one each ``(node name, input index)`` reads.

    Node names come from the module scopes, so two exports of one architecture name their nodes
    alike even where the exporter merged equal initializers in one of them.
    """
    import onnx
    from onnx import numpy_helper

    graph = onnx.load(str(path)).graph
    inits = {i.name: numpy_helper.to_array(i) for i in graph.initializer}
    # a merged initializer reaches its other readers through Identity nodes
    alias = {n.output[0]: n.input[0] for n in graph.node if n.op_type == "Identity"}

    def source(name: str) -> str:
        while name not in inits and name in alias:
            name = alias[name]
        return name

    uses = {(n.name, k): source(name) for n in graph.node if n.op_type != "Identity" for k, name in enumerate(n.input)}
    return inits, {use: name for use, name in uses.items() if name in inits}


def weights_from_onnx(onnx_path: Path) -> UMCP:
    """The torch model whose export is ``onnx_path`` (same variant and input, read from its metadata).

    A fresh model of the same variant is exported with distinct random weights. Each of its
    initializers is traced back to the tensor or the folded Conv-BN pair it came from (by name or
    by value), and to the node input that reads it; the shipped file's initializer at that same
    node input is the trained value.

    Raises
    ------
    ValueError
        When the graphs differ (another architecture or exporter), naming what does not match.
    """
    import onnx

    from trolleybot.perception.umcp.export import export_onnx

    meta = {p.key: p.value for p in onnx.load(str(onnx_path), load_external_data=False).metadata_props}
    variant, input_hw = meta["trolleybot.variant"], tuple(json.loads(meta["trolleybot.input_hw"]))
    shipped_inits, shipped_uses = _initializers_by_use(onnx_path)
    torch.manual_seed(0)
    model = build_model(variant, input_hw).eval()
    with torch.no_grad():
        # distinct values everywhere: the exporter merges initializers that are equal (a constant
        # bias init, default batch norms), which would leave nothing to trace them by
        for p in model.parameters():
            p.add_(torch.randn_like(p) * 0.01)
        for m in model.modules():
            if isinstance(m, torch.nn.BatchNorm2d):
                m.running_mean.uniform_(-0.5, 0.5)
                m.running_var.uniform_(0.5, 2.0)
    with tempfile.TemporaryDirectory() as tmp:
        fresh_path = Path(tmp) / "fresh.onnx"
        export_onnx(model, fresh_path, input_hw)
        fresh, fresh_uses = _initializers_by_use(fresh_path)
    # each fresh initializer, traced to the node input that reads it, gives the shipped value there
    first_use = {name: use for use, name in sorted(fresh_uses.items(), reverse=True)}
    shipped = {}
    for name, value in fresh.items():
        use = first_use.get(name)
        if use is None or use not in shipped_uses or shipped_inits[shipped_uses[use]].shape != value.shape:
            raise ValueError(f"{onnx_path}: its graph differs from a fresh export of variant {variant!r} (at {use or name})")
        shipped[name] = shipped_inits[shipped_uses[use]]
    state = model.state_dict()
    by_value: dict[bytes, str] = {v.tobytes(): k for k, v in fresh.items()}
    loaded: set[str] = set()
    with torch.no_grad():
        for name, tensor in state.items():
            # the exporter wraps the network as ``model``; tensors it kept whole keep their name
            # (with that prefix) or, when renamed, their value
            key = f"model.{name}" if f"model.{name}" in shipped else by_value.get(tensor.detach().float().numpy().tobytes())
            # a reshaped parameter (a layer scale seen as (1, C, 1, 1)) keeps its values
            if key is not None and shipped[key].size == tensor.numel():
                tensor.copy_(torch.from_numpy(shipped[key].copy()).reshape(tensor.shape))
                loaded.add(name)
        for mod_name, m in model.named_modules():
            if not isinstance(m, Conv) or f"{mod_name}.conv.weight" in loaded:
                continue
            w, b = _folded(m)
            key_w, key_b = by_value.get(w.astype(np.float32).tobytes()), by_value.get(b.astype(np.float32).tobytes())
            if key_w is None or key_b is None:
                raise ValueError(f"{onnx_path}: no folded initializer for {mod_name} in a fresh export")
            m.conv.weight.copy_(torch.from_numpy(shipped[key_w].copy()))
            m.bn.weight.fill_(1.0)
            m.bn.bias.copy_(torch.from_numpy(shipped[key_b].copy()))
            m.bn.running_mean.zero_()
            m.bn.running_var.fill_(1.0 - m.bn.eps)  # (x - 0) / sqrt(1 - eps + eps) = x: the folded conv exactly
            loaded.update(f"{mod_name}.{p}" for p in ("conv.weight", "bn.weight", "bn.bias", "bn.running_mean", "bn.running_var", "bn.num_batches_tracked"))
    left = [k for k in state if k not in loaded and not k.endswith("num_batches_tracked")]
    # buffers the exporter folds into constants (anchors, bin centres) are rebuilt by the model itself
    unexpected = [k for k in left if not _is_derived_buffer(model, k)]
    if unexpected:
        raise ValueError(f"{onnx_path}: no value for {unexpected[:5]} ({len(unexpected)} tensors)")
    return model.eval()


def _is_derived_buffer(model: torch.nn.Module, key: str) -> bool:
    """Whether ``key`` names a buffer (not a parameter) the model computes from its configuration."""
    return key not in dict(model.named_parameters()) and not key.endswith(("running_mean", "running_var"))


@torch.no_grad()
def calibrate_batch_norms(model: UMCP, images: torch.Tensor) -> None:
    """Give every Conv-BN pair the statistics of its convolution's output on ``images``
    ``(N, 3, H, W)`` and re-parametrise it so that eval mode computes the same function as before;
    training mode (batch statistics) then starts from nearly the same function as well."""
    convs = [m for m in model.modules() if isinstance(m, Conv)]
    stats: dict[int, tuple[torch.Tensor, torch.Tensor]] = {}

    def hook_for(conv: Conv):
        def hook(_module, _inputs, output):
            stats[id(conv)] = (output.mean((0, 2, 3)), output.var((0, 2, 3), unbiased=False))

        return hook

    handles = [m.conv.register_forward_hook(hook_for(m)) for m in convs]
    try:
        model.eval()(images)
    finally:
        for h in handles:
            h.remove()
    missing = [m for m in convs if id(m) not in stats]
    if missing:
        raise RuntimeError(f"{len(missing)} Conv-BN pairs saw no input in calibration")
    for m in convs:
        mu, var = stats[id(m)]
        bn = m.bn
        # eval output before: gamma (x - mean) / sqrt(var_old + eps) + beta = a x + c
        a = bn.weight / torch.sqrt(bn.running_var + bn.eps)
        c = bn.bias - a * bn.running_mean
        bn.running_mean.copy_(mu)
        bn.running_var.copy_(var)
        bn.weight.copy_(a * torch.sqrt(var + bn.eps))
        bn.bias.copy_(c + a * mu)


def warm_start_weights(path: Path) -> tuple[dict[str, torch.Tensor], list[dict], bool]:
    """Weights to start training from, the training legs behind them, and whether their batch
    norms still need :func:`calibrate_batch_norms` (weights recovered from an ONNX export).

    ``path`` is a weights file (``models/umcp_weights.pt``), an exported model (``.onnx``) or a
    training checkpoint (``best.pt``, ``best_stage1.pt``: its EMA weights).

    Raises
    ------
    FileNotFoundError, ValueError
        For a missing file or one that is none of these.
    """
    path = Path(path)
    if not path.is_file():
        raise FileNotFoundError(f"{path}: no such file to warm-start from")
    if path.suffix == ".onnx":
        return weights_from_onnx(path).state_dict(), [], True
    ck = torch.load(path, map_location="cpu", weights_only=False)
    if isinstance(ck, dict) and ck.get("format") == WEIGHTS_FORMAT:
        # already read: the fp16 state in float32 is what load_weights would build a model from
        state = {k: v.float() if v.dtype.is_floating_point else v for k, v in ck["state"].items()}
        return state, list(ck.get("legs", [])), False
    if isinstance(ck, dict) and "ema" in ck:
        return ck["ema"], list(ck.get("legs", [])), False
    raise ValueError(f"{path}: neither a weights file, an ONNX model nor a training checkpoint")
