"""Several training processes (``torchrun``): who is who, and the few things they agree on.

Started by ``torchrun --nproc-per-node N -m trolleybot.cli train ...``, each process reads
``RANK`` / ``WORLD_SIZE`` / ``LOCAL_RANK`` from its environment and joins one process group
(NCCL on CUDA, gloo on the CPU). Each trains on its share of every batch under
``DistributedDataParallel``; the first (rank 0) validates, saves and logs, and tells the others
what it found. A single process (no ``torchrun``) gets a group of one where every call is free.
"""

from __future__ import annotations

import os
from dataclasses import dataclass

import torch
import torch.distributed as dist


@dataclass(frozen=True)
class Ranks:
    """This process's place among the training processes."""

    rank: int = 0
    world: int = 1
    local_rank: int = 0

    @property
    def main(self) -> bool:
        """Whether this process validates, saves and logs."""
        return self.rank == 0

    def agree(self, flag: bool) -> bool:
        """True on every process when it is true on any (a deadline seen by one stops all)."""
        if self.world == 1:
            return flag
        t = torch.tensor([1.0 if flag else 0.0])
        dist.all_reduce(t, op=dist.ReduceOp.MAX)
        return bool(t.item() > 0)

    def mean(self, values: dict[str, float]) -> dict[str, float]:
        """``values`` averaged over the processes (same keys on each)."""
        if self.world == 1 or not values:
            return values
        keys = sorted(values)
        t = torch.tensor([values[k] for k in keys], dtype=torch.float64)
        dist.all_reduce(t)
        return {k: float(v) / self.world for k, v in zip(keys, t.tolist(), strict=True)}

    def mean_tensor(self, t: torch.Tensor) -> torch.Tensor:
        """``t`` (detached) averaged over the processes."""
        if self.world == 1:
            return t
        t = t.detach().clone()
        dist.all_reduce(t)
        return t / self.world

    def share(self, obj):
        """Rank 0's ``obj`` on every process."""
        if self.world == 1:
            return obj
        box = [obj]
        dist.broadcast_object_list(box, src=0)
        return box[0]

    def barrier(self) -> None:
        if self.world > 1:
            dist.barrier()


def process_group() -> Ranks:
    """Join the process group ``torchrun`` set up (once), or a group of one without it."""
    world = int(os.environ.get("WORLD_SIZE", "1"))
    if world == 1:
        return Ranks()
    if not dist.is_initialized():
        backend = "nccl" if torch.cuda.is_available() else "gloo"
        dist.init_process_group(backend)
        if backend == "nccl":
            torch.cuda.set_device(int(os.environ.get("LOCAL_RANK", "0")))
    return Ranks(dist.get_rank(), dist.get_world_size(), int(os.environ.get("LOCAL_RANK", "0")))
