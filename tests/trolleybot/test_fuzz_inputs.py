"""Arbitrary input never escapes as a stray exception: config mappings and YAML files, image and
depth files, wire-format images and percepts, suite files. Each gives the project's own error (a
``ValueError`` subclass that names what was wrong) or a result, nothing else.

Bounded: a few dozen examples per property, so the file runs in seconds.
"""

from __future__ import annotations

import numpy as np
import pytest

hypothesis = pytest.importorskip("hypothesis", reason="hypothesis drives these tests (the dev extra)")
import contextlib

from hypothesis import HealthCheck, given, settings  # noqa: E402
from hypothesis import strategies as st  # noqa: E402

from trolleybot.behaviour.executive import ExecutiveConfig  # noqa: E402
from trolleybot.config import ConfigError, from_mapping, load  # noqa: E402
from trolleybot.control.mpc import ControlConfig  # noqa: E402
from trolleybot.perception.detector import ImageError  # noqa: E402
from trolleybot.settings import CameraConfig, RobotConfig, SceneConfig  # noqa: E402
from trolleybot.sim.twin.realism import RealismConfig  # noqa: E402

FAST = settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow])
CLASSES = (RobotConfig, CameraConfig, SceneConfig, ExecutiveConfig, ControlConfig, RealismConfig)
KEYS = st.sampled_from(["base", "wheels", "xy_m", "yaw_deg", "hall", "size_m", "mpc", "horizon", "depth", "trolleys", "pose", "radius_m", "machine", "x", ""])
SCALARS = st.none() | st.booleans() | st.integers(-(10**12), 10**12) | st.floats(allow_nan=True, allow_infinity=True) | st.text(max_size=8)
TREES = st.recursive(SCALARS, lambda inner: st.lists(inner, max_size=4) | st.dictionaries(KEYS | st.text(max_size=6), inner, max_size=5), max_leaves=25)


def _is_ours(e: BaseException) -> bool:
    return isinstance(e, ValueError) and type(e).__module__.startswith("trolleybot")


@FAST
@given(cls=st.sampled_from(CLASSES), data=TREES)
def test_any_mapping_gives_a_config_or_a_config_error(cls, data):
    with contextlib.suppress(ConfigError):
        from_mapping(cls, data)


@FAST
@given(cls=st.sampled_from(CLASSES), raw=st.binary(max_size=200) | st.text(max_size=200).map(str.encode))
def test_any_config_file_gives_a_config_or_a_config_error(tmp_path_factory, cls, raw):
    path = tmp_path_factory.mktemp("cfg") / "file.yaml"
    path.write_bytes(raw)
    with contextlib.suppress(ConfigError):
        load(cls, path)


@FAST
@given(raw=st.binary(max_size=300), suffix=st.sampled_from([".png", ".jpg", ".npy"]))
def test_any_image_or_depth_file_gives_an_array_or_an_image_error(tmp_path_factory, raw, suffix):
    from trolleybot.perception.perceive import read_depth, read_image

    path = tmp_path_factory.mktemp("img") / f"file{suffix}"
    path.write_bytes(raw)
    for reader in (read_image, read_depth):
        try:
            out = reader(path)
            assert isinstance(out, np.ndarray)
        except ImageError:
            pass


@FAST
@given(
    encoding=st.sampled_from(["rgb8", "bgr8", "mono8", "16UC1", "32FC1", "yuv422", ""]),
    height=st.integers(-2, 6),
    width=st.integers(-2, 6),
    step=st.integers(-4, 30),
    data=st.binary(max_size=120),
    big=st.booleans(),
)
def test_any_wire_image_gives_an_array_or_an_image_error(encoding, height, width, step, data, big):
    from trolleybot.perception.image_wire import decode_colour, decode_depth

    for decode in (decode_colour, decode_depth):
        try:
            out = decode(encoding, height, width, step, data, big)
            assert out.shape[:2] == (height, width)
        except Exception as e:  # noqa: BLE001 - the assertion below says which errors are allowed
            assert _is_ours(e), repr(e)


@FAST
@given(
    t=st.floats(allow_nan=True, allow_infinity=True),
    values=st.none() | st.lists(st.lists(st.floats(allow_nan=True, allow_infinity=True, width=32), min_size=17, max_size=17), max_size=3),
    points=st.none() | st.lists(st.lists(st.floats(allow_nan=True, allow_infinity=True, width=32), min_size=3, max_size=3), max_size=4),
    wrong=st.sampled_from(["none", "plain", "fields"]),
)
def test_any_wire_percept_gives_a_percept_or_a_wire_error(t, values, points, wrong):
    from trolleybot.perception.percept_wire import OBSTACLE_FIELDS, TROLLEY_FIELDS, WireError, percept_from_records

    def records(rows, dtype):
        if rows is None:
            return None
        if wrong == "plain":  # not records at all
            return np.array(rows, np.float32).reshape(len(rows), -1) if rows else np.zeros((0, 3), np.float32)
        if wrong == "fields":  # records, but of another layout
            return np.zeros(len(rows), np.dtype([("a", "<f4")]))
        out = np.zeros(len(rows), dtype)
        for k, row in enumerate(rows):
            out[k] = tuple(row)
        return out

    try:
        p = percept_from_records(t, records(values, TROLLEY_FIELDS), records(points, OBSTACLE_FIELDS))
        assert len(p.poses) == (len(values) if values is not None else 0)
    except WireError:
        pass


@FAST
@given(raw=st.binary(max_size=300) | TREES.map(lambda tree: __import__("yaml").safe_dump(tree).encode()))
def test_any_suite_file_gives_scenarios_or_a_config_error(tmp_path_factory, raw):
    from trolleybot.sim.suites.scenarios import expand, load_suite

    path = tmp_path_factory.mktemp("suite") / "suite.yaml"
    path.write_bytes(raw)
    with contextlib.suppress(ConfigError):
        expand(load_suite(path))
