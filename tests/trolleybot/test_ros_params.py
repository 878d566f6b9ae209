"""ROS parameters: the shipped params file names every node's parameters with the node's own
defaults, and a node started with ``--ros-args --params-file`` takes its values."""

from __future__ import annotations

import ast
import os
from pathlib import Path

import pytest
import ros_domain  # tests/ros_domain.py
import yaml

from trolleybot.config import config_path
from trolleybot.launch import node_graph

ROOT = Path(__file__).resolve().parents[2]
NODE_FILES = ["sim/twin/node.py", "perception/node.py", "behaviour/node.py", "planning/node.py", "planning/odometry/node.py", "control/node.py", "viewer/node.py"]


def _declared(path: Path) -> tuple[str, dict]:
    """(node name, {parameter: literal default}) from a node.py's source."""
    tree = ast.parse(path.read_text())
    name, params = None, {}
    for n in ast.walk(tree):
        if isinstance(n, ast.Call) and isinstance(n.func, ast.Attribute):
            if n.func.attr == "__init__" and n.args and isinstance(n.args[0], ast.Constant) and isinstance(n.func.value, ast.Call):
                name = n.args[0].value
            if n.func.attr == "declare_parameter":
                params[n.args[0].value] = ast.literal_eval(n.args[1])
    return name, params


def test_the_shipped_params_file_holds_every_nodes_parameters_with_their_defaults():
    shipped = yaml.safe_load(config_path("ros/params.yaml").read_text())
    for f in NODE_FILES:
        name, params = _declared(ROOT / f)
        assert name in shipped, f"{f}: node {name!r} has no section in config/ros/params.yaml"
        assert shipped[name]["ros__parameters"] == params, f"{f}: {name}"


def test_launch_passes_the_params_file_to_every_node_and_its_flags_on_top(tmp_path):
    specs = node_graph(twin=True, scene="one_trolley", autostart=True)
    for s in specs:
        args = list(s.argv)
        assert args[args.index("--params-file") + 1] == str(config_path("ros/params.yaml"))
    mission = next(s for s in specs if s.name == "mission")
    assert "scene:=one_trolley" in mission.argv and "autostart:=true" in mission.argv
    assert "live_view" not in {s.name for s in specs}
    live = next(s for s in node_graph(twin=False, live_port=9123) if s.name == "live_view")
    assert live.argv[1:3] == ("-m", "trolleybot.viewer.node") and "port:=9123" in live.argv
    with pytest.raises(FileNotFoundError, match="ROS parameters file"):
        node_graph(twin=False, params_file=str(tmp_path / "nowhere.yaml"))


@pytest.mark.ros
def test_a_node_takes_its_values_from_a_params_file(tmp_path):
    rclpy = pytest.importorskip("rclpy")
    pytest.importorskip("trolleybot_interfaces", reason="build the interfaces first: bash tools/build_ros_interfaces.sh")
    from trolleybot.behaviour.node import MissionNode

    params = tmp_path / "params.yaml"
    params.write_text("mission:\n  ros__parameters:\n    view_rate_hz: 5.0\n    scene: one_trolley\n")
    os.environ["ROS_DOMAIN_ID"] = str(ros_domain.next_domain())
    rclpy.init(args=["--ros-args", "--params-file", str(params)])
    try:
        node = MissionNode()
        assert node.get_parameter("view_rate_hz").value == 5.0 and node.scene.name == "one_trolley"
        node.destroy_node()
    finally:
        rclpy.shutdown()
