"""The perception chain with the shipped model: a twin frame in, trolley poses out; and every
kind of bad input gives a clear error or an empty result, never a crash or a wrong pose."""

from __future__ import annotations

import json
import math
import shutil

import cv2
import numpy as np
import pytest

from trolleybot.cli import main
from trolleybot.perception.detector import Detector, ImageError
from trolleybot.perception.localise import localise, localise_epnp
from trolleybot.perception.onnx_model import ModelError
from trolleybot.perception.perceive import default_camera, perceive

pytestmark = pytest.mark.sim


@pytest.fixture(scope="module")
def detector():
    return Detector()  # the shipped models/umcp.onnx, checked against models/umcp.md


@pytest.fixture(scope="module")
def frame():
    """A rendered frame of the default scene with a trolley ahead, and its truth in base_link."""
    import dataclasses

    from trolleybot.settings import Pose2Config, TrolleyPlacement, load_scene
    from trolleybot.sim.twin.twin import Twin

    scene = dataclasses.replace(
        load_scene("default"),
        trolleys=(TrolleyPlacement(Pose2Config((-4.5, 0.4), 30.0), "idle", "steel_blue"),),
        people=(),
        robot_start=Pose2Config((-7.5, 0.0), 0.0),
    )
    with Twin() as twin:
        twin.reset(0, scene)
        image = twin.render()
        truth = twin.truth()
        rel = truth.robot.inverse().compose(truth.trolleys[0].pose)
    return image, rel


def test_a_twin_frame_gives_the_trolley_pose(detector, frame):
    image, truth = frame
    dets = detector.detect(image.rgb)
    assert len(dets) >= 1
    poses = localise(dets[:1], default_camera())
    assert poses, "the detection should localise"
    p = poses[0]
    assert math.hypot(p.x_m - truth.x, p.y_m - truth.y) < 0.25
    assert abs(math.degrees(math.atan2(math.sin(p.yaw_rad - truth.yaw), math.cos(p.yaw_rad - truth.yaw)))) < 15
    assert np.all(np.linalg.eigvalsh(p.covariance) > 0)
    assert localise_epnp(dets[:1], default_camera())


def test_perceive_cli_prints_json_and_writes_a_png(frame, tmp_path, capsys):
    image, truth = frame
    img_path = tmp_path / "frame.png"
    cv2.imwrite(str(img_path), cv2.cvtColor(image.rgb, cv2.COLOR_RGB2BGR))
    np.save(tmp_path / "depth.npy", image.depth)
    assert main(["perceive", str(img_path), "--depth", str(tmp_path / "depth.npy"), "--out", str(tmp_path / "out")]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["trolleys"] and out["trolleys"][0]["pose_base_link"]["method"] in ("umcp", "rear_plane")
    assert out["trolleys"][0]["rear_plane"] is not None  # far: tried and declined, with a reason
    assert (tmp_path / "out" / "frame_perceived.png").is_file()


def test_an_image_of_another_size_needs_its_camera_and_then_localises_the_same(frame, tmp_path, capsys):
    import yaml

    from trolleybot.config import config_path

    image, truth = frame
    big = cv2.resize(cv2.cvtColor(image.rgb, cv2.COLOR_RGB2BGR), (1280, 960), interpolation=cv2.INTER_LINEAR)
    path = tmp_path / "big.png"
    cv2.imwrite(str(path), big)
    assert main(["perceive", str(path), "--out", str(tmp_path / "out")]) == 2
    assert "the image is 1280x960 but the camera model is 640x480" in capsys.readouterr().err
    cam = yaml.safe_load(config_path("camera.yaml").read_text())
    cam.update(width_px=1280, height_px=960, fx_px=2 * cam["fx_px"], fy_px=2 * cam["fy_px"], cx_px=2 * cam["cx_px"], cy_px=2 * cam["cy_px"])
    (tmp_path / "big_camera.yaml").write_text(yaml.safe_dump(cam))
    assert main(["perceive", str(path), "--camera", str(tmp_path / "big_camera.yaml"), "--out", str(tmp_path / "out")]) == 0
    p = json.loads(capsys.readouterr().out)["trolleys"][0]["pose_base_link"]
    assert math.hypot(p["x_m"] - truth.x, p["y_m"] - truth.y) < 0.3  # the same trolley, where it is


@pytest.mark.parametrize(
    "bad, match",
    [
        (np.zeros((480, 640, 3), np.float32), "uint8"),
        (np.zeros((480, 640), np.uint8), r"\(H, W, 3\)"),
        (np.zeros((480, 640, 4), np.uint8), r"\(H, W, 3\)"),
        (np.zeros((0, 0, 3), np.uint8), "empty"),
        ([[0, 1, 2]], "numpy array"),
    ],
    ids=["float-dtype", "grey", "rgba", "empty", "not-an-array"],
)
def test_bad_images_are_rejected_by_name(detector, bad, match):
    with pytest.raises(ImageError, match=match):
        detector.detect(bad)


def test_all_nan_depth_refines_nothing_and_keeps_the_keypoint_pose(detector, frame):
    image, _ = frame
    dets, poses, refined = perceive(image.rgb, detector, default_camera(), np.full_like(image.depth, np.nan))
    assert dets and poses[0] is not None
    assert refined[0] is not None and not refined[0].used


def test_depth_of_another_size_is_an_error(detector, frame):
    image, _ = frame
    with pytest.raises(ImageError, match="320x240"):
        perceive(image.rgb, detector, default_camera(), np.zeros((240, 320), np.float32))


def test_a_blank_image_gives_no_trolleys(detector):
    assert detector.detect(np.full((480, 640, 3), 127, np.uint8)) == []


def test_a_missing_truncated_or_altered_model_fails_loudly(tmp_path):
    from trolleybot.perception.detector import default_model

    with pytest.raises(ModelError, match="not found"):
        Detector(tmp_path / "none.onnx")
    model = tmp_path / "umcp.onnx"
    shutil.copy(default_model(), model)
    shutil.copy(default_model().with_suffix(".md"), tmp_path / "umcp.md")
    Detector(model)  # a faithful copy loads
    data = model.read_bytes()
    model.write_bytes(data[: len(data) // 2])
    with pytest.raises(ModelError, match="sha256"):
        Detector(model)
    model.write_bytes(data[:-1] + bytes([data[-1] ^ 1]))
    with pytest.raises(ModelError, match="sha256"):
        Detector(model)
    (tmp_path / "umcp.md").unlink()
    with pytest.raises(ModelError, match="model card not found"):
        Detector(model)


def test_cli_reports_bad_files_without_a_traceback(tmp_path, capsys):
    bad = tmp_path / "broken.png"
    bad.write_bytes(b"\x89PNG not really")
    assert main(["perceive", str(bad)]) == 2
    assert "not a readable image" in capsys.readouterr().err


@pytest.mark.sim
def test_bench_perceive_records_its_session_options_and_sweeps_them(tmp_path):
    from trolleybot.perception.perceive import run_bench_perceive
    from trolleybot.sim.twin.views import drive_frames

    images, depths, cam = drive_frames(3, seed=0)
    report = run_bench_perceive(tmp_path, images, depths, cam, threads=1, spinning=False, sweep=True)
    assert report["session_options"] == {"intra_op_num_threads": 1, "inter_op_num_threads": 1, "session.intra_op.allow_spinning": "0"}
    assert report["median_ms"] > 0 and report["per_frame"]["inference"]["median_ms"] > 0
    assert report["depth"]["obstacles"]["median_ms"] > 0 and report["depth"]["floor_plane"]["median_ms"] > 0
    combos = {(s["session_options"]["intra_op_num_threads"], s["session_options"]["session.intra_op.allow_spinning"]) for s in report["sweep"]}
    assert combos == {(1, "1"), (1, "0"), (2, "1"), (2, "0")}
    assert (tmp_path / "perceive.json").is_file()


@pytest.mark.parametrize("cut", ["empty", "half"])
def test_a_truncated_or_empty_image_file_is_refused_not_scored_half_grey(frame, tmp_path, cut, capsys):
    image, _ = frame
    path = tmp_path / "frame.jpg"
    cv2.imwrite(str(path), cv2.cvtColor(image.rgb, cv2.COLOR_RGB2BGR))
    data = path.read_bytes()
    path.write_bytes(b"" if cut == "empty" else data[: len(data) // 2])
    assert main(["perceive", str(path), "--out", str(tmp_path / "out")]) == 2
    assert ("empty file" if cut == "empty" else "truncated JPEG") in capsys.readouterr().err
