"""Dataset rendering: COCO labels, determinism, resume, visibility fraction, contact sheet."""

from __future__ import annotations

import dataclasses
import json
import math

import cv2
import numpy as np
import pytest
from twin_scenes import ROBOT_START

from trolleybot.cli import main
from trolleybot.frames import Pose2
from trolleybot.settings import KEYPOINT_NAMES, load_scene
from trolleybot.sim.dataset.render import SPLITS, DatasetSpec, StagedImage, _stage_scene, annotate, open_block_stage, render_dataset, stage_image
from trolleybot.sim.twin.camera import Lighting
from trolleybot.sim.twin.trolley_families import load_trolley_families
from trolleybot.sim.twin.twin import Twin

pytestmark = [pytest.mark.sim, pytest.mark.slow]

# seed 4: block 0 draws the held-out family (the unseen_family split), block 1 the others
SPEC = DatasetSpec(count=12, seed=4, block_size=6, unseen_fraction=0.5)
HELD_OUT = load_trolley_families().held_out


def _load(out, split):
    return json.loads((out / "annotations" / f"{split}.json").read_text())


def _all(out):
    images, anns = [], []
    for split in SPLITS:
        d = _load(out, split)
        images += d["images"]
        anns += d["annotations"]
    return sorted(images, key=lambda i: i["id"]), sorted(anns, key=lambda a: a["id"])


@pytest.fixture(scope="module")
def rendered(tmp_path_factory):
    out = tmp_path_factory.mktemp("ds")
    render_dataset(out, SPEC, workers=1, progress=False)
    return out


def test_coco_keypoint_schema(rendered):
    image_ids = set()
    for split in SPLITS:
        coco = _load(rendered, split)
        assert {"info", "licenses", "categories", "images", "annotations"} <= coco.keys()
        (cat,) = coco["categories"]
        assert cat["keypoints"] == list(KEYPOINT_NAMES) and cat["id"] == 1
        ids = {i["id"] for i in coco["images"]}
        assert not ids & image_ids, "splits overlap"
        image_ids |= ids
        for img in coco["images"]:
            assert {"id", "file_name", "width", "height", "trolley_count", "camera"} <= img.keys()
            assert (rendered / img["file_name"]).is_file()
            assert np.array(img["camera"]["K"]).shape == (3, 3)
        for ann in coco["annotations"]:
            assert ann["image_id"] in ids
            assert len(ann["keypoints"]) == 18 and len(ann["bbox"]) == 4
            assert set(ann["keypoints"][2::3]) <= {0, 1, 2}
            assert 0 < ann["visibility"] <= 1.0 + 1e-9
            assert ann["state"] in ("idle", "occupied")
            assert isinstance(ann["family"], str) and ann["family"]
            assert 1.0 - 0.6 < ann["distance_m"] < 12.0 + 0.6
            assert -180 <= ann["yaw_deg"] <= 180 and -180 <= ann["observation_angle_deg"] <= 180
    assert image_ids == set(range(SPEC.count))


def test_visible_keypoints_inside_their_box(rendered):
    _, anns = _all(rendered)
    assert anns, "no trolley was labelled in 12 images"
    for ann in anns:
        x, y, w, h = ann["bbox"]
        kps = np.array(ann["keypoints"]).reshape(-1, 3)
        for u, v, vis in kps:
            if vis == 2:
                assert x - 2.5 <= u <= x + w + 1.5 and y - 2.5 <= v <= y + h + 1.5


def test_the_held_out_family_is_its_own_split_and_never_in_train_val_test(rendered):
    assert SPEC.block_is_unseen(0) and not SPEC.block_is_unseen(1)
    unseen = _load(rendered, "unseen_family")
    assert {i["id"] for i in unseen["images"]} == set(range(6))
    assert unseen["annotations"] and {a["family"] for a in unseen["annotations"]} == {HELD_OUT}
    seen = [a for split in ("train", "val", "test") for a in _load(rendered, split)["annotations"]]
    assert seen and HELD_OUT not in {a["family"] for a in seen}


def test_same_seed_same_dataset_with_other_workers_and_after_resume(rendered, tmp_path):
    render_dataset(tmp_path, SPEC, workers=2, progress=False)
    assert _all(tmp_path) == _all(rendered)
    # interrupt: drop the second block; a rerun renders exactly it again
    (tmp_path / "blocks" / "block_00001.json").unlink()
    for i in range(6, 12):
        (tmp_path / "images" / f"{i:06d}.jpg").unlink()
    summary = render_dataset(tmp_path, SPEC, workers=1, progress=False)
    assert summary["rendered_now"] == 6
    assert _all(tmp_path) == _all(rendered)
    a = cv2.imread(str(tmp_path / "images" / "000007.jpg"))
    b = cv2.imread(str(rendered / "images" / "000007.jpg"))
    assert np.array_equal(a, b)


def test_refuses_to_mix_specs(rendered):
    with pytest.raises(ValueError, match="refusing to mix"):
        render_dataset(rendered, dataclasses.replace(SPEC, seed=6), workers=1, progress=False)


def test_labels_agree_with_the_render():
    """Stage the images again in a fresh twin: boxes cover trolley pixels, keypoints lie on them."""
    spec = SPEC
    with Twin() as twin:
        checked = 0
        for index in range(12):
            if index % spec.block_size == 0:
                states, looks = open_block_stage(twin, spec, index // spec.block_size)
            staged = stage_image(twin, spec, index, states, looks)
            twin.render(staged.camera)
            truth = twin.frame_truth()
            in_view = [twin.trolley_bodies()[i] for i in staged.trolleys]
            seg = truth.render.segmentation
            for ann in annotate(twin, spec, staged, index, 0):
                x, y, w, h = ann["bbox"]
                assert np.isin(seg[y : y + h, x : x + w], in_view).any()
                for u, v, vis in np.array(ann["keypoints"]).reshape(-1, 3):
                    if vis == 2:
                        r, c = int(round(v)), int(round(u))
                        assert np.isin(seg[max(0, r - 2) : r + 3, max(0, c - 2) : c + 3], in_view).any()
                        checked += 1
        assert checked >= 5


def test_visibility_fraction_falls_when_a_person_steps_in_front():
    spec = SPEC
    rng = np.random.default_rng(0)
    with Twin() as twin:
        scene = _stage_scene(load_scene("default"), spec, rng, ["steel_blue"])
        twin.reset(0, scene)
        camera = twin.camera_model
        twin.hide_bodies(list(twin.trolley_bodies()) + list(twin.people_bodies()))
        robot = Pose2(ROBOT_START[0], 0.0, 0.0)
        twin.place_robot(robot)
        twin.place_trolley(0, Pose2(ROBOT_START[0] + 4.0, 0.0, math.radians(30)))
        staged = StagedImage(camera, robot, (0,), Lighting())
        twin.render(camera)
        (clear,) = annotate(twin, spec, staged, 0, 0)
        twin.place_person(0, Pose2(ROBOT_START[0] + 2.0, 0.15, 0.0))
        twin.render(camera)
        (blocked,) = annotate(twin, spec, staged, 0, 0)
    assert clear["visibility"] > 0.95
    assert blocked["visibility"] < clear["visibility"] - 0.2
    assert blocked["area"] < clear["area"]


def test_show_writes_a_contact_sheet(rendered, tmp_path):
    out = tmp_path / "sheet.png"
    assert main(["dataset", "show", str(rendered), "--n", "4", "--split", "train", "--out", str(out)]) == 0
    sheet = cv2.imread(str(out))
    assert sheet is not None and sheet.shape[1] == 4 * 640
    assert main(["dataset", "show", str(rendered), "--n", "2", "--split", "unseen_family", "--family", HELD_OUT, "--out", str(out)]) == 0
    assert main(["dataset", "show", str(rendered), "--split", "train", "--family", HELD_OUT, "--out", str(out)]) == 2


def test_show_puts_every_family_on_the_sheet():
    from trolleybot.sim.dataset.show import choose_images

    images = [{"id": i} for i in range(10)]
    by_image = {i: [{"family": "a"}] for i in range(8)} | {8: [{"family": "b"}], 9: [{"family": "c"}, {"family": "a"}]}
    chosen = choose_images(images, by_image, 3, np.random.default_rng(0))
    assert len(chosen) == 3 and {8, 9} <= set(chosen)
    assert choose_images(images, by_image, 5, np.random.default_rng(0), family="b") == [8]


def test_check_passes_and_reports(rendered, tmp_path):
    assert main(["dataset", "check", str(rendered), "--out", str(tmp_path)]) == 0
    stats = json.loads((tmp_path / "stats.json").read_text())
    assert stats["all"]["images"] == SPEC.count
    assert HELD_OUT in stats["unseen_family"]["families"] and HELD_OUT not in stats["train"]["families"]
    assert sum(stats["all"]["families"].values()) == stats["all"]["instances"]
    assert sum(stats["all"]["distance_bins"].values()) <= stats["all"]["instances"]
    assert "## Trolleys per build family" in (tmp_path / "stats.md").read_text()
    assert sum(stats["all"]["visibility_bins"].values()) == stats["all"]["instances"]
    assert (tmp_path / "stats.md").read_text().startswith("# Dataset")
    assert cv2.imread(str(tmp_path / "stats.png")) is not None


def test_check_rejects_a_corrupted_label_file(rendered, tmp_path, capsys):
    import shutil

    from trolleybot.sim.dataset.check import DatasetError, check_integrity

    copy = tmp_path / "ds"
    shutil.copytree(rendered, copy)
    path = copy / "annotations" / "train.json"
    coco = json.loads(path.read_text())
    ann = coco["annotations"][0]
    ann["keypoints"] = [ann["bbox"][0] + ann["bbox"][2] + 50.0, ann["bbox"][1], 2] + ann["keypoints"][3:]
    coco["images"].append(dict(coco["images"][0]))  # a repeated image id
    path.write_text(json.dumps(coco))
    with pytest.raises(DatasetError) as info:
        check_integrity(copy)
    msg = str(info.value)
    assert f"annotation {ann['id']}: visible keypoint handle_left" in msg
    assert "repeated" in msg and str(path) in msg
    leaked = json.loads((rendered / "annotations" / "train.json").read_text())
    leaked["annotations"][0]["family"] = HELD_OUT
    path.write_text(json.dumps(leaked))
    with pytest.raises(DatasetError, match=f"family '{HELD_OUT}' in split 'train'"):
        check_integrity(copy)
    path.write_text("{not json")
    assert main(["dataset", "check", str(copy)]) == 2
    assert "not valid JSON" in capsys.readouterr().err


def test_check_rejects_empty_truncated_and_resized_images(rendered, tmp_path):
    import shutil

    import cv2

    from trolleybot.sim.dataset.check import DatasetError, check_integrity

    copy = tmp_path / "ds"
    shutil.copytree(rendered, copy)
    images = json.loads((copy / "annotations" / "train.json").read_text())["images"]
    empty, cut, small = (copy / images[k]["file_name"] for k in range(3))
    empty.write_bytes(b"")
    cut.write_bytes(cut.read_bytes()[: len(cut.read_bytes()) // 2])
    cv2.imwrite(str(small), cv2.resize(cv2.imread(str(small)), (320, 240)))
    with pytest.raises(DatasetError) as info:
        check_integrity(copy)
    msg = str(info.value)
    assert f"{images[0]['file_name']}: empty file" in msg
    assert f"{images[1]['file_name']}: truncated JPEG" in msg
    assert f"{images[2]['file_name']}: is 320x240 but its record says 640x480" in msg


@pytest.mark.parametrize(
    ("content", "message"),
    [("[1, 2]", "a COCO file is a JSON object, this one is a list"), ('{"images": [], "annotations": []}', "'categories' must be a list"), ("", "not valid JSON")],
)
def test_show_and_evaluate_name_an_annotation_file_that_is_not_coco(tmp_path, content, message, capsys):
    (tmp_path / "annotations").mkdir()
    (tmp_path / "annotations" / "test.json").write_text(content)
    assert main(["dataset", "show", str(tmp_path), "--split", "test"]) == 2
    assert message in capsys.readouterr().err
    assert main(["evaluate", "--data", str(tmp_path), "--out", str(tmp_path / "eval")]) == 2
    assert message in capsys.readouterr().err


def test_show_and_evaluate_on_an_empty_folder_say_there_is_no_dataset(tmp_path, capsys):
    assert main(["dataset", "show", str(tmp_path)]) == 2
    assert "no annotations for split 'train'" in capsys.readouterr().err
    assert main(["evaluate", "--data", str(tmp_path), "--out", str(tmp_path / "eval")]) == 2
    assert "no annotations for split 'test'" in capsys.readouterr().err


def test_pack_scales_frames_and_labels_to_the_network_input(rendered, tmp_path):
    from trolleybot.sim.dataset.pack import pack_dataset, parse_limits

    r = pack_dataset(rendered, tmp_path / "pack", (384, 288), parse_limits(["train=3", "val=1"]), quality=90)
    assert r["images"]["train"] == 3 and r["images"]["val"] == min(1, len(_load(rendered, "val")["images"])) and r["images"]["unseen_family"] == 6
    src, dst = _load(rendered, "train"), _load(tmp_path / "pack", "train")
    img = cv2.imread(str(tmp_path / "pack" / dst["images"][0]["file_name"]))
    assert img.shape == (288, 384, 3) and dst["images"][0]["width"] == 384
    assert np.allclose(np.array(dst["images"][0]["camera"]["K"])[:2], 0.6 * np.array(src["images"][0]["camera"]["K"])[:2])
    first = {a["id"]: a for a in src["annotations"]}
    for a in dst["annotations"]:
        assert np.allclose(a["bbox"], 0.6 * np.array(first[a["id"]]["bbox"]))
        assert a["keypoints"][2::3] == first[a["id"]]["keypoints"][2::3]
    assert main(["dataset", "check", str(tmp_path / "pack"), "--out", str(tmp_path / "report")]) == 0
    with pytest.raises(ValueError, match="not empty"):
        pack_dataset(rendered, tmp_path / "pack")
    with pytest.raises(ValueError, match="SPLIT=N"):
        parse_limits(["train:3"])
