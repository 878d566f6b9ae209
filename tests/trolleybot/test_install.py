"""The project installs as one ``trolleybot`` package that carries its areas and its YAML.

The top-level folders ``perception/``, ``planning/``, ``control/``, ``behaviour/``, ``sim/`` and
``config/`` are mapped onto ``trolleybot.<area>`` by ``pyproject.toml``; these tests check that a
non-editable install really contains them, that they do not leak out as top-level packages, and
that the console script works.
"""

from __future__ import annotations

import json
import os
import re
import shutil
import signal
import subprocess
import sys
import sysconfig
import time
from pathlib import Path

import pytest
import ros_domain  # tests/ros_domain.py

import trolleybot

REPO = Path(__file__).resolve().parents[2]
AREAS = ("perception", "planning", "control", "behaviour", "sim")
TOP_LEVEL_FOLDERS = AREAS + ("config",)
NOT_SOURCE = {".git", ".venv", "build", "dist", "data", "out", "runs", "tests", ".pytest_cache"}

IMPORT_INSTALLED = """
import importlib, importlib.metadata, json, sys
import trolleybot, trolleybot.perception, trolleybot.planning, trolleybot.control
import trolleybot.behaviour, trolleybot.sim, trolleybot.sim.twin.twin, trolleybot.settings, trolleybot.cli
import trolleybot.behaviour.executive, trolleybot.behaviour.tasks.observe, trolleybot.sim.missions.mission, trolleybot.sim.suites.runner, trolleybot.sim.dataset.render
from trolleybot.control.mpc import load_control
load_control()
import trolleybot.perception.evaluate, trolleybot.perception.umcp.model
from trolleybot.config import config_path
from trolleybot.settings import load_robot, load_scene

scene = load_scene("default")
robot = load_robot()
dist = importlib.metadata.distribution("trolleybot")
print(json.dumps({
    "trolleybot": trolleybot.__file__,
    "control": trolleybot.control.__file__,
    "scene_file": str(config_path("scenes/default.yaml")),
    "robot_file": str(config_path("robot.yaml")),
    "scene_name": scene.name,
    "camera_z_m": robot.camera_mount.z_m,
    "dist_location": str(dist.locate_file("")),
    "console_scripts": [ep.value for ep in dist.entry_points if ep.group == "console_scripts"],
    "modules": sorted(str(m.__file__) for m in list(sys.modules.values()) if getattr(m, "__file__", None)),
}))
"""

FIND_TOP_LEVEL = """
import importlib.util, json, sys
import trolleybot.control
names = sys.argv[1:]
specs = {n: importlib.util.find_spec(n) for n in names}
print(json.dumps({
    "trolleybot.control": trolleybot.control.__file__,
    "origins": {n: (s.origin if s else None) for n, s in specs.items()},
    "search": {n: (list(s.submodule_search_locations or []) if s else []) for n, s in specs.items()},
}))
"""


def is_inside(path: str | Path, folder: Path) -> bool:
    return Path(path).resolve().is_relative_to(folder.resolve())


def clean_env(**extra: str) -> dict[str, str]:
    """The current environment without PYTHONPATH, plus ``extra``."""
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    env.update(extra)
    return env


def copy_source(dest: Path) -> Path:
    """Copy the repository's source (not its venv, build outputs or tests) to ``dest``.

    Building from a copy keeps ``build/`` and ``*.egg-info`` out of the working tree, and means a
    stale ``build/lib`` there cannot put deleted modules into the wheel.
    """

    def ignore(folder: str, names: list[str]) -> set[str]:
        skip = {n for n in names if n == "__pycache__" or n.endswith(".egg-info")}
        if Path(folder).resolve() == REPO:
            skip |= NOT_SOURCE & set(names)
        return skip

    shutil.copytree(REPO, dest, ignore=ignore)
    return dest


@pytest.mark.slow
def test_non_editable_install_carries_packages_and_yaml(tmp_path):
    source = copy_source(tmp_path / "src")
    site = tmp_path / "site"
    pip = subprocess.run(
        [sys.executable, "-m", "pip", "install", "--no-deps", "--no-build-isolation", "--no-index",
         "--target", str(site), str(source)],
        capture_output=True, text=True, timeout=300, env=clean_env(PIP_NO_INPUT="1"),
    )
    assert pip.returncode == 0, pip.stdout + pip.stderr

    installed = sorted(p.name for p in site.iterdir() if p.name not in ("bin", "__pycache__") and not p.name.endswith(".dist-info"))
    assert installed == ["trolleybot"]
    for area in AREAS:
        assert (site / "trolleybot" / area / "__init__.py").is_file()
    for name in ("robot.yaml", "camera.yaml", "trolley.yaml", "mission.yaml", "scenes/default.yaml"):
        assert (site / "trolleybot" / "config_files" / name).is_file(), name
    for name in ("umcp.onnx", "umcp.md"):  # the shipped model travels with the package
        assert (site / "trolleybot" / "models" / name).is_file(), name

    # -S keeps the venv's .pth files (and so the editable finder) out; the venv's site-packages
    # still provides numpy, pybullet and yaml, after the install under test.
    deps = dict.fromkeys([sysconfig.get_paths()["purelib"], sysconfig.get_paths()["platlib"]])
    workdir = tmp_path / "elsewhere"
    workdir.mkdir()
    run = subprocess.run(
        [sys.executable, "-S", "-c", IMPORT_INSTALLED],
        cwd=workdir, capture_output=True, text=True, timeout=120,
        env=clean_env(PYTHONPATH=os.pathsep.join([str(site), *deps]), PYTHONNOUSERSITE="1"),
    )
    assert run.returncode == 0, run.stderr
    info = json.loads(run.stdout.strip().splitlines()[-1])

    for key in ("trolleybot", "control", "scene_file", "robot_file", "dist_location"):
        assert is_inside(info[key], site), (key, info[key])
    assert Path(info["control"]) == site / "trolleybot" / "control" / "__init__.py"
    assert Path(info["scene_file"]) == site / "trolleybot" / "config_files" / "scenes" / "default.yaml"
    assert info["scene_name"] == "default"
    assert info["camera_z_m"] == 0.57
    assert info["console_scripts"] == ["trolleybot.cli:main"]
    source_folders = [REPO / name for name in ("trolleybot", *TOP_LEVEL_FOLDERS)]
    from_repo = [f for f in info["modules"] if any(is_inside(f, folder) for folder in source_folders)]
    assert from_repo == []
    assert any(f.endswith("trolleybot/sim/twin/twin.py") for f in info["modules"])
    assert any(f.endswith("trolleybot/perception/umcp/model.py") for f in info["modules"])


def test_areas_are_not_top_level_packages(tmp_path):
    run = subprocess.run(
        [sys.executable, "-c", FIND_TOP_LEVEL, *TOP_LEVEL_FOLDERS],
        cwd=tmp_path, capture_output=True, text=True, timeout=60, env=clean_env(),
    )
    assert run.returncode == 0, run.stderr
    info = json.loads(run.stdout)
    assert Path(info["trolleybot.control"]).parts[-2:] == ("control", "__init__.py")
    for name in TOP_LEVEL_FOLDERS:
        origin = info["origins"][name]
        assert origin is None or not is_inside(origin, REPO / name), (name, origin)
        assert not any(is_inside(p, REPO / name) for p in info["search"][name]), name


def test_console_script_help():
    script = Path(sys.executable).parent / "trolleybot"
    assert script.is_file(), f"no console script at {script}"

    top = subprocess.run([str(script), "--help"], capture_output=True, text=True, timeout=60)
    assert top.returncode == 0, top.stderr
    assert top.stdout.startswith("usage: trolleybot")
    for command in ("demo", "bench"):
        assert re.search(rf"^\s+{command}\s", top.stdout, re.MULTILINE), command

    bench = subprocess.run([str(script), "bench", "--help"], capture_output=True, text=True, timeout=60)
    assert bench.returncode == 0, bench.stderr
    assert re.search(r"^\s+sim\s", bench.stdout, re.MULTILINE)

    version = subprocess.run([str(script), "--version"], capture_output=True, text=True, timeout=60)
    assert version.returncode == 0, version.stderr
    assert version.stdout.strip() == f"trolleybot {trolleybot.__version__}"


def fresh_venv_with_plain_install(tmp_path: Path) -> tuple[Path, Path]:
    """A new venv holding a plain (non-editable) install of a copy of the source; the test venv's
    packages (numpy, rclpy, ...) reach it through a .pth that adds their folder but none of its
    .pth files, so the editable finder stays out. Returns the venv's python and the source copy."""
    source = copy_source(tmp_path / "src")
    venv = tmp_path / "venv"
    subprocess.run([sys.executable, "-m", "venv", "--without-pip", str(venv)], check=True, timeout=120)
    python = venv / "bin" / "python"
    site = Path(subprocess.run([str(python), "-c", "import sysconfig; print(sysconfig.get_paths()['purelib'])"], capture_output=True, text=True, check=True).stdout.strip())
    deps = sysconfig.get_paths()["purelib"]
    # ros_wheels_bootstrapper is what the ROS wheels' own .pth runs
    (site / "test_deps.pth").write_text(f"{deps}\nimport ros_wheels_bootstrapper\n")
    pip = subprocess.run(
        [sys.executable, "-m", "pip", "install", "--no-deps", "--no-build-isolation", "--no-index", "--target", str(site), str(source)],
        capture_output=True, text=True, timeout=300, env=clean_env(PIP_NO_INPUT="1"),
    )
    assert pip.returncode == 0, pip.stdout + pip.stderr
    return python, source


@pytest.mark.slow
@pytest.mark.ros
def test_a_plain_install_imports_and_launches_the_same_from_the_repository_root(tmp_path):
    python, source = fresh_venv_with_plain_install(tmp_path)
    site = next((tmp_path / "venv" / "lib").glob("python*/site-packages"))
    # from the repository root, whose trolleybot/ folder comes first on the path
    run = subprocess.run([str(python), "-c", IMPORT_INSTALLED], cwd=source, capture_output=True, text=True, timeout=120, env=clean_env())
    assert run.returncode == 0, run.stderr
    info = json.loads(run.stdout.strip().splitlines()[-1])
    assert is_inside(info["control"], site) and is_inside(info["scene_file"], site)
    area_modules = [f for f in info["modules"] if "/trolleybot/" in f and not f.endswith("trolleybot/__init__.py")]
    assert area_modules and all(is_inside(f, site) for f in area_modules), [f for f in area_modules if not is_inside(f, site)]

    env = clean_env(ROS_DOMAIN_ID=str(ros_domain.next_domain()), PYTHONUNBUFFERED="1")
    proc = subprocess.Popen(
        [str(python), "-m", "trolleybot.cli", "ros", "launch", "--twin", "--scene", "one_trolley"],
        cwd=source, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, start_new_session=True,
    )
    lines: list[str] = []
    t0 = time.monotonic()
    while time.monotonic() - t0 < 90 and not any("twin ready" in x for x in lines) and proc.poll() is None:
        lines.append(proc.stdout.readline())
    proc.send_signal(signal.SIGTERM)
    out, _ = proc.communicate(timeout=60)
    text = "".join(lines) + out
    assert any("twin ready" in x for x in lines), text[-3000:]
    assert "restart" not in text.lower(), text[-3000:]


def test_every_source_folder_is_a_listed_package():
    """A new subfolder left out of pyproject's package list would be missing from a wheel."""
    import tomllib

    tool = tomllib.loads((REPO / "pyproject.toml").read_text())["tool"]["setuptools"]
    listed = {Path(d) for d in tool["package-dir"].values()}
    assert set(tool["packages"]) == set(tool["package-dir"])
    folders = {p.parent.relative_to(REPO) for area in ("trolleybot", *AREAS) for p in (REPO / area).rglob("__init__.py")}
    assert folders - listed == set(), f"folders with an __init__.py missing from pyproject.toml: {sorted(map(str, folders - listed))}"
