"""Training precision: bf16 autocast only on CPUs that compute in bf16 natively.

On a CPU without bf16 instructions (AVX2 only) PyTorch emulates bf16 matrix products, and autocast
makes training several times slower than fp32: on a 2-core AMD EPYC with AVX2 only, a UMCP
stage-1 training step at 384x288, batch 16, took 16.0 s with bf16 autocast against 2.3 s in fp32
(`trolleybot bench train`). Where the CPU has AVX512-BF16 or AMX, bf16 autocast is what the
earlier training runs used. ``resolve_bf16(None)`` picks by the CPU's flags.
"""

from __future__ import annotations

from pathlib import Path

NATIVE_BF16_FLAGS = ("avx512_bf16", "amx_bf16")


def cpu_flags(cpuinfo: Path = Path("/proc/cpuinfo")) -> set[str]:
    """The instruction-set flags of the first CPU in ``cpuinfo``; empty where there is no such file."""
    try:
        text = cpuinfo.read_text()
    except OSError:
        return set()
    for line in text.splitlines():
        key, _, value = line.partition(":")
        if key.strip() in ("flags", "Features"):
            return set(value.split())
    return set()


def native_bf16(flags: set[str] | None = None) -> bool:
    """Whether the CPU (or the given ``flags``) has bf16 arithmetic in hardware."""
    flags = cpu_flags() if flags is None else flags
    return any(f in flags for f in NATIVE_BF16_FLAGS)


def resolve_bf16(setting: bool | None) -> bool:
    """``True`` / ``False`` as asked; ``None`` (automatic) means bf16 where the CPU has it natively."""
    return native_bf16() if setting is None else bool(setting)


def resolve_device(setting: str):
    """The training device for ``"auto"`` (CUDA where there is one), ``"cpu"`` or ``"cuda"``
    (the local rank's GPU under ``torchrun``).

    Raises
    ------
    ValueError
        For another setting, or ``"cuda"`` where torch sees no CUDA device.
    """
    import os

    import torch

    if setting not in ("auto", "cpu", "cuda"):
        raise ValueError(f"device must be auto, cpu or cuda, got {setting!r}")
    if setting == "cuda" and not torch.cuda.is_available():
        raise ValueError("device 'cuda': torch sees no CUDA device (torch.cuda.is_available() is False)")
    if setting == "cpu" or not torch.cuda.is_available():
        return torch.device("cpu")
    return torch.device("cuda", int(os.environ.get("LOCAL_RANK", "0")))


def autocast_bf16(setting: bool | None, device) -> bool:
    """bf16 autocast on ``device``: as asked; automatic means on CUDA GPUs that have bf16 and on
    CPUs that compute it natively (:func:`resolve_bf16`)."""
    if device.type == "cuda":
        import torch

        return torch.cuda.is_bf16_supported() if setting is None else bool(setting)
    return resolve_bf16(setting)
