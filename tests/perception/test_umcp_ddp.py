"""Several training processes (DDP on gloo, the CPU backend): one update over two processes equals
one process's update on the whole batch, and ``torchrun`` trains end to end."""

import csv
import os
import socket
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

torch = pytest.importorskip("torch")

from trolleybot.perception.umcp.data import TargetSpec, load_split, make_batch  # noqa: E402
from trolleybot.perception.umcp.feed import image_generators  # noqa: E402
from trolleybot.perception.umcp.loss import UMCPLoss  # noqa: E402
from trolleybot.perception.umcp.model import build_model  # noqa: E402
from trolleybot.perception.umcp.train import stage1_parameters  # noqa: E402

HW = (96, 128)
MODELS = Path(__file__).resolve().parents[2] / "models"
SPEC = TargetSpec("observation", "kl", 3.0)
pytestmark = pytest.mark.slow


def _batch(data: Path, positions: np.ndarray) -> dict:
    split = load_split(data, "train", HW)
    indices = np.arange(4)[positions]
    return make_batch(split, indices, SPEC, image_generators((0, 1, 0, 0), positions))


def _grads(model, loss_fn, batch) -> dict[str, np.ndarray]:
    loss, _ = loss_fn(model(batch["images"], with_yaw=False), batch, 1)
    loss.backward()
    return {n.removeprefix("module."): p.grad.detach().numpy().copy() for n, p in model.named_parameters() if p.grad is not None}


def _model():
    torch.manual_seed(0)
    model = build_model("umcp", HW)
    stage1_parameters(model)  # as in stage 1: the yaw branch takes no gradient (DDP must not wait for it)
    # eval mode: batch norms use their running statistics, which makes the two ways comparable
    # (per-process batch statistics are the one thing DDP does not share)
    return model.eval()


def _rank(rank: int, world: int, port: int, data: str, out: str) -> None:
    import torch.distributed as dist

    from trolleybot.perception.umcp.distributed import Ranks

    dist.init_process_group("gloo", init_method=f"tcp://127.0.0.1:{port}", rank=rank, world_size=world)
    try:
        model = _model()
        ddp = torch.nn.parallel.DistributedDataParallel(model)
        loss_fn = UMCPLoss(model, mean_over_processes=Ranks(rank, world).mean_tensor)
        grads = _grads(ddp, loss_fn, _batch(Path(data), np.arange(4)[rank::world]))
        if rank == 0:
            np.savez(out, **grads)
    finally:
        dist.destroy_process_group()


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def test_two_processes_make_the_update_of_one_on_the_whole_batch(tiny_dataset, tmp_path):
    out = tmp_path / "ddp.npz"
    torch.multiprocessing.spawn(_rank, args=(2, _free_port(), str(tiny_dataset), str(out)), nprocs=2, join=True)
    ddp = dict(np.load(out))
    single = _grads(_model(), UMCPLoss(_model()), _batch(tiny_dataset, np.arange(4)))
    assert set(ddp) == set(single)
    scale = max(np.abs(g).max() for g in single.values())
    for name, g in single.items():
        np.testing.assert_allclose(ddp[name], g, atol=1e-5 * scale, rtol=1e-3, err_msg=name)


def test_torchrun_trains_with_two_gloo_processes_like_one(tiny_dataset, tmp_path):
    def run(out: Path, launcher: list[str]) -> dict:
        args = ["train", "--data", str(tiny_dataset), "--out", str(out), "--input", "128x96", "--batch", "4", "--stage1-epochs", "1", "--stages", "1"]
        args += ["--limit-train", "12", "--device", "cpu", "--quiet"]
        # trained weights: batch statistics of 2 images then differ from those of 4 far less than at random init
        args += ["--warm-start", str(MODELS / "umcp_weights.pt"), "--lr", "1e-4"]
        env = {**os.environ, "OMP_NUM_THREADS": "1"}
        subprocess.run([*launcher, "-m", "trolleybot.cli", *args], check=True, env=env, timeout=300, capture_output=True)
        return next(csv.DictReader(open(out / "log.csv")))

    one = run(tmp_path / "one", [sys.executable])
    two = run(tmp_path / "two", [sys.executable, "-m", "torch.distributed.run", "--nproc-per-node", "2", "--master-port", str(_free_port())])
    assert one["processes"] == "1" and two["processes"] == "2"
    assert one["images"] == two["images"] == "12"
    # same images, augmentation and normalisers; only the batch norms' batch statistics differ
    assert abs(float(two["train_loss"]) - float(one["train_loss"])) <= 0.25 * float(one["train_loss"])


def test_the_device_leg_script_trains_exports_and_evaluates(tiny_dataset, tmp_path):
    """The one-command leg for a lent accelerator, run here on the CPU (DEVICE=cpu)."""
    from trolleybot.sim.dataset.pack import pack_dataset

    pack = tmp_path / "pack"
    pack_dataset(tiny_dataset, pack, (128, 96))
    out = tmp_path / "out"
    # the script calls python3, which on the device machine is its PyTorch Python; here, this one
    env = {**os.environ, "DEVICE": "cpu", "BATCH": "2", "INPUT": "128x96", "OUT": str(out), "OMP_NUM_THREADS": "1", "PATH": f"{Path(sys.executable).parent}:{os.environ['PATH']}"}
    repo = MODELS.parent
    script = repo / "perception" / "umcp" / "device_leg.sh"
    done = subprocess.run(["bash", str(script), "0.3", str(pack)], cwd=repo, env=env, timeout=600, capture_output=True, text=True)
    assert done.returncode == 0, done.stdout[-2000:] + done.stderr[-2000:]
    for name in ("weights.pt", "umcp.onnx", "log.csv", "evaluate.json", "evaluate.md", "leg.log"):
        assert (out / name).is_file(), name
    import json

    report = json.loads((out / "evaluate.json").read_text())
    assert report["split"] == "val" and report["main"]["input_hw"] == [96, 128]
