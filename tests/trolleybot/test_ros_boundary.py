"""Only ``node.py`` files touch ROS: everything else imports and runs without it."""

from __future__ import annotations

import ast
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
AREAS = ("trolleybot", "perception", "planning", "control", "behaviour", "sim", "viewer")
ROS_PACKAGES = {"rclpy", "std_msgs", "sensor_msgs", "geometry_msgs", "nav_msgs", "visualization_msgs", "diagnostic_msgs", "std_srvs", "lifecycle_msgs", "builtin_interfaces", "rosidl_runtime_py"}


def _imports(path: Path) -> set[str]:
    tree = ast.parse(path.read_text(), str(path))
    names = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            names |= {a.name.split(".")[0] for a in node.names}
        elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            names.add(node.module.split(".")[0])
    return names


def test_no_module_outside_node_py_imports_ros():
    offenders = []
    for area in AREAS:
        for path in sorted((ROOT / area).rglob("*.py")):
            if path.name != "node.py" and _imports(path) & ROS_PACKAGES:
                offenders.append(str(path.relative_to(ROOT)))
    assert offenders == []


def test_the_core_imports_with_ros_hidden():
    # a meta-path finder that refuses every ROS package stands in for a machine without ROS
    code = (
        "import sys, importlib.abc\n"
        f"ROS = {sorted(ROS_PACKAGES)!r}\n"
        "class NoRos(importlib.abc.MetaPathFinder):\n"
        "    def find_spec(self, name, path, target=None):\n"
        "        if name.split('.')[0] in ROS: raise ImportError('no ROS here: ' + name)\n"
        "sys.meta_path.insert(0, NoRos())\n"
        "import trolleybot.cli, trolleybot.launch, trolleybot.sim.missions.mission, trolleybot.sim.suites.runner, trolleybot.perception.image_wire, trolleybot.behaviour.executive\n"
        "print('ok')\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert out.returncode == 0 and out.stdout.strip() == "ok", out.stderr


def test_no_robot_node_reads_the_twins_ground_truth():
    # the twin bridge publishes twin/truth/* for viewers; the mission path never subscribes to it
    readers = [str(p.relative_to(ROOT)) for area in AREAS for p in sorted((ROOT / area).rglob("*.py")) if p != ROOT / "sim/twin/node.py" and "twin/truth" in p.read_text()]
    assert readers == []
