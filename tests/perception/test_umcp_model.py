"""The UMCP network: head shapes, variants, budget, stage-1 freezing and flip augmentation."""

import numpy as np
import pytest

torch = pytest.importorskip("torch")

from trolleybot.perception.umcp.data import FLIP_INDEX, flip_sample
from trolleybot.perception.umcp.model import VARIANTS, build_model, get_variant
from trolleybot.perception.umcp.train import stage1_parameters


@pytest.mark.parametrize("name", sorted(VARIANTS))
def test_every_variant_gives_all_heads_per_anchor(name):
    model = build_model(name, (96, 128)).eval()
    anchors = sum((96 // s) * (128 // s) for s in (8, 16, 32))
    with torch.no_grad():
        raw = model(torch.rand(2, 3, 96, 128))
        out = model.predict(torch.rand(1, 3, 96, 128))
    assert raw["box_dist"].shape == (2, anchors, 64)
    assert raw["score_logit"].shape == (2, anchors)
    assert raw["kpt_raw"].shape == (2, anchors, 6, 3)
    assert raw["yaw_logit"].shape == (2, anchors, 360)
    assert out["boxes"].shape == (1, anchors, 4)
    assert out["keypoints"].shape == (1, anchors, 6, 3)
    assert float(out["scores"].min()) >= 0 and float(out["scores"].max()) <= 1
    b = out["boxes"][0]
    assert bool((b[:, 2] >= b[:, 0]).all() and (b[:, 3] >= b[:, 1]).all())


def test_variants_differ_only_where_the_ablation_says():
    full, base = get_variant("umcp"), get_variant("baseline")
    assert (full.ofem, full.yaw_loss) == (True, "kl")
    assert (base.ofem, base.yaw_loss) == (False, "onehot")
    assert get_variant("ofem").ofem and get_variant("ofem").yaw_loss == "onehot"
    assert get_variant("umcp-camera-yaw").yaw_target == "camera"
    with pytest.raises(KeyError, match="known"):
        get_variant("yolo")
    a, b = build_model("umcp").state_dict(), build_model("baseline").state_dict()
    shared = [k for k in a if not k.startswith("head.yaw_enhance")]
    assert all(k in b and b[k].shape == a[k].shape for k in shared)
    assert any(k.startswith("head.yaw_enhance") and "ca" in k for k in a)
    assert not any(".ca." in k for k in b)


def test_parameter_budget_of_the_paper():
    n = sum(p.numel() for p in build_model("umcp").parameters())
    assert 2.0e6 < n <= 3.62e6


def test_stage1_leaves_the_orientation_branch_alone():
    model = build_model("umcp", (64, 96))
    params = stage1_parameters(model)
    yaw = {id(p) for p in model.orientation_parameters()}
    assert params and not any(id(p) in yaw for p in params)
    assert not any(p.requires_grad for p in model.orientation_parameters())


def test_horizontal_flip_swaps_left_right_and_mirrors_yaw():
    img = np.zeros((288, 384, 3), np.uint8)
    img[10, 20] = 255
    boxes = np.array([[10.0, 20.0, 110.0, 220.0]], np.float32)
    kpts = np.zeros((1, 6, 3), np.float32)
    kpts[0, :, 0] = np.arange(6) * 10 + 20
    kpts[0, :, 1] = 100
    kpts[0, :, 2] = [1, 1, 1, 0, 1, 1]
    kpts[0, 3, :2] = 0.0  # labels carry no position for an invisible keypoint
    f_img, f_boxes, f_kpts, f_yaw = flip_sample(img, boxes, kpts, np.array([30.0]))
    assert f_img[10, 383 - 20, 0] == 255
    assert f_boxes[0].tolist() == [384 - 110.0, 20.0, 384 - 10.0, 220.0]
    # handle_left (0) becomes handle_right (1) at the mirrored column
    assert f_kpts[0, 1, 0] == 383 - 20 and f_kpts[0, 0, 0] == 383 - 30
    # the invisible rear_wheel_right (3) moves to rear_wheel_left (2) and stays invisible
    assert f_kpts[0, 2, 2] == 0 and f_kpts[0, 3, 2] == 1
    assert f_yaw.tolist() == [-30.0]
    assert FLIP_INDEX.tolist() == [1, 0, 3, 2, 5, 4]
    # flipping twice is the identity
    b_img, b_boxes, b_kpts, b_yaw = flip_sample(f_img, f_boxes, f_kpts, f_yaw)
    assert np.array_equal(b_img, img) and np.allclose(b_boxes, boxes) and np.allclose(b_kpts, kpts) and b_yaw[0] == 30.0


def test_cpu_first_variants_drop_area_attention_where_the_registry_says():
    from trolleybot.perception.umcp.blocks import AreaAttention

    def attention_in(module) -> bool:
        return any(isinstance(m, AreaAttention) for m in module.modules())

    for name, p4, p5 in (("umcp", True, True), ("umcp-cpu", False, True), ("umcp-noattn", False, False)):
        model = build_model(name)
        assert (attention_in(model.backbone.down4), attention_in(model.backbone.down5)) == (p4, p5), name
    cpu, full = build_model("umcp-cpu"), build_model("umcp")
    assert sum(p.numel() for p in cpu.parameters()) < sum(p.numel() for p in full.parameters())
    assert cpu.head.kpt_out[0].in_channels == 32 and full.head.kpt_out[0].in_channels == 48
    # another trunk: it cannot share the paper network's stage 1 in the yaw ablation
    assert get_variant("umcp-cpu").trunk() != get_variant("umcp").trunk() == get_variant("baseline").trunk()


def test_augmentation_strength_scales_the_photometric_effects():
    from trolleybot.perception.umcp.data import photometric

    img = np.random.default_rng(0).integers(40, 200, (48, 64, 3), dtype=np.uint8)
    none = photometric(img, np.random.default_rng(1), 0.0)
    assert np.abs(none.astype(int) - img).max() <= 1  # float rounding only
    change = {s: np.mean([np.abs(photometric(img, np.random.default_rng(k), s).astype(int) - img).mean() for k in range(20)]) for s in (0.5, 1.0, 1.5)}
    assert change[0.5] < change[1.0] < change[1.5]


def test_learning_rate_schedules():
    from trolleybot.perception.umcp.train import _lr_at

    cosine = [_lr_at(i, 1000, 1.0, 100) for i in (0, 99, 100, 550, 999)]
    assert cosine[0] == 0.01 and cosine[1] == 1.0 and cosine[2] == 1.0 and 0.4 < cosine[3] < 0.6 and cosine[4] < 0.03
    one = [_lr_at(i, 1000, 1.0, 100, schedule="onecycle") for i in (0, 150, 300, 650, 1000)]
    assert one[0] == 0.04 and 0.4 < one[1] < 0.6 and one[2] == 1.0 and 0.4 < one[3] < 0.6 and one[4] < 0.002
    # a time budget half spent puts the cosine half way whatever the iteration
    assert abs(_lr_at(200, 10_000, 1.0, 100, time_fraction=0.5) - 0.51) < 1e-9
