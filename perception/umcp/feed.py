"""Augmented training batches built ahead of the training step, on the training device.

Image ``j`` of batch ``k`` draws its augmentation from its own generator (``seeds[k] + (j,)``,
``j`` its place in the whole batch), so the batches are the same whether they are built in a
thread beside the step (``workers=0``, the CPU default: augmentation releases the GIL) or in
``workers`` forked processes (an accelerator outruns one CPU core's augmentation), whether one
process trains or several share each batch (``positions``), and a resumed epoch draws what an
uninterrupted one would.
At most ``2 * max(workers, 1)`` batches wait at any time, so memory stays bounded.
"""

from __future__ import annotations

import multiprocessing as mp
from collections import deque
from collections.abc import Iterator
from concurrent.futures import ThreadPoolExecutor

import numpy as np
import torch

from trolleybot.perception.umcp.data import Split, TargetSpec, make_batch

_worker_split: Split | None = None
_worker_spec: TargetSpec | None = None
_worker_augment = 1.0


def _init_worker(split: Split, spec: TargetSpec, augment: float) -> None:
    global _worker_split, _worker_spec, _worker_augment
    _worker_split, _worker_spec, _worker_augment = split, spec, augment
    torch.set_num_threads(1)


def image_generators(seed: tuple[int, ...], positions: np.ndarray) -> list[np.random.Generator]:
    """One augmentation generator per image at ``positions`` of a batch seeded ``seed``."""
    return [np.random.default_rng([*seed, int(j)]) for j in positions]


def _worker_batch(indices: np.ndarray, seed: tuple[int, ...], positions: np.ndarray) -> dict[str, torch.Tensor]:
    return make_batch(_worker_split, indices, _worker_spec, image_generators(seed, positions), uint8_images=True, augment=_worker_augment)


def to_device(batch: dict[str, torch.Tensor], device: torch.device, channels_last: bool = False) -> dict[str, torch.Tensor]:
    """``batch`` on ``device``; uint8 images become float in [0, 1] there (a quarter of the copy)."""
    out = {k: v.to(device, non_blocking=True) for k, v in batch.items()}
    images = out["images"]
    if images.dtype == torch.uint8:
        images = images.float().div_(255.0)
    out["images"] = images.contiguous(memory_format=torch.channels_last) if channels_last else images
    return out


class BatchFeed:
    """The batches of one epoch, in order, on ``device``.

    Parameters
    ----------
    split, spec
        Training images and the variant's yaw targets.
    batches
        Image indices of each batch, in training order.
    seeds
        One augmentation seed per batch (``numpy`` ``default_rng`` entropy).
    positions
        Each image's place in its whole batch (``None``: ``0 .. len - 1``); a process that
        trains on a share of every batch passes the places of its share.
    workers
        Worker processes (fork); 0 builds batches in one thread of this process.
    device, channels_last
        Where the batches go (the CPU for None), and in which memory format.
    augment
        Strength of the photometric augmentation (see ``photometric``).
    """

    def __init__(
        self,
        split: Split,
        spec: TargetSpec,
        batches: list[np.ndarray],
        seeds: list[tuple[int, ...]],
        positions: list[np.ndarray] | None = None,
        workers: int = 0,
        device: torch.device | None = None,
        channels_last: bool = False,
        augment: float = 1.0,
    ) -> None:
        if len(batches) != len(seeds):
            raise ValueError(f"{len(batches)} batches but {len(seeds)} seeds")
        if workers < 0:
            raise ValueError(f"workers must be >= 0, got {workers}")
        positions = positions if positions is not None else [np.arange(len(b)) for b in batches]
        self.split, self.spec, self.batches, self.seeds = split, spec, batches, seeds
        self.device, self.channels_last = device or torch.device("cpu"), channels_last
        self.depth = 2 * max(workers, 1)
        if workers:
            self._pool = mp.get_context("fork").Pool(workers, initializer=_init_worker, initargs=(split, spec, augment))
            self._submit = lambda k: self._pool.apply_async(_worker_batch, (batches[k], seeds[k], positions[k]))
            self._result = lambda job: job.get()
        else:
            self._pool = ThreadPoolExecutor(1)
            self._submit = lambda k: self._pool.submit(make_batch, split, batches[k], spec, image_generators(seeds[k], positions[k]), True, augment)
            self._result = lambda job: job.result()

    def __len__(self) -> int:
        return len(self.batches)

    def __iter__(self) -> Iterator[dict[str, torch.Tensor]]:
        pending: deque = deque(self._submit(k) for k in range(min(self.depth, len(self.batches))))
        for k in range(len(self.batches)):
            batch = self._result(pending.popleft())
            if k + self.depth < len(self.batches):
                pending.append(self._submit(k + self.depth))
            yield to_device(batch, self.device, self.channels_last)

    def close(self) -> None:
        """Stop the workers; batches not yet taken are dropped."""
        if isinstance(self._pool, ThreadPoolExecutor):
            self._pool.shutdown(wait=True, cancel_futures=True)
        else:
            self._pool.terminate()
            self._pool.join()

    def __enter__(self) -> BatchFeed:
        return self

    def __exit__(self, *exc) -> None:
        self.close()
