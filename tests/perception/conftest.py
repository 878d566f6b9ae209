"""A tiny rendered dataset shared by the perception tests (rendered once per session)."""

from pathlib import Path

import pytest


@pytest.fixture(scope="session")
def tiny_dataset(tmp_path_factory) -> Path:
    from trolleybot.sim.dataset.render import DatasetSpec, render_dataset

    out = tmp_path_factory.mktemp("tiny_dataset")
    render_dataset(out, DatasetSpec(count=24, seed=11, block_size=24, val_fraction=0.25, test_fraction=0.25), workers=1, progress=False)
    return out
