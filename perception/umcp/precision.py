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
