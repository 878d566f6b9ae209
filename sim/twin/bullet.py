"""Small helpers over a PyBullet client: link frames, static bodies, URDF loading.

Every function takes the twin's :class:`BulletClient`, which passes its ``physicsClientId`` on
every call, so several twins can live in one process.
"""

from __future__ import annotations

import contextlib
import ctypes
import hashlib
import os
import sys
import tempfile
from pathlib import Path

import numpy as np
import pybullet
from pybullet_utils.bullet_client import BulletClient

from trolleybot.frames import quaternion_from_rotation, rotation_from_quaternion, transform_from

_libc = ctypes.CDLL(None)


@contextlib.contextmanager
def quiet_stdout():
    """Silence what PyBullet's C code prints to stdout (EGL plugin banners), so that commands
    printing JSON on stdout stay parseable."""
    sys.stdout.flush()
    _libc.fflush(None)
    saved = os.dup(1)
    devnull = os.open(os.devnull, os.O_WRONLY)
    try:
        os.dup2(devnull, 1)
        yield
    finally:
        _libc.fflush(None)  # C stdio buffers what it printed; drop it here, not after restoring
        os.dup2(saved, 1)
        os.close(saved)
        os.close(devnull)


def base_frame(client: BulletClient, body: int) -> np.ndarray:
    """``(4, 4)`` pose of a body's link frame in world.

    PyBullet reports the base's centre of mass; the URDF link frame differs from it by the
    inertial offset, which this undoes (trolley and robot frames sit on the floor, their
    centres of mass do not).
    """
    com2world = com_frame(client, body)
    local_pos, local_orn = client.getDynamicsInfo(body, -1)[3:5]
    com2link = transform_from(rotation_from_quaternion(local_orn), np.array(local_pos))
    return com2world @ np.linalg.inv(com2link)


def set_base_frame(client: BulletClient, body: int, link2world: np.ndarray) -> None:
    """Place a body so that its link frame is at ``link2world`` ``(4, 4)``."""
    local_pos, local_orn = client.getDynamicsInfo(body, -1)[3:5]
    com2link = transform_from(rotation_from_quaternion(local_orn), np.array(local_pos))
    com2world = link2world @ com2link
    quat = quaternion_from_rotation(com2world[:3, :3])
    client.resetBasePositionAndOrientation(body, com2world[:3, 3].tolist(), quat)


def com_frame(client: BulletClient, body: int) -> np.ndarray:
    """``(4, 4)`` pose in world of a body's base centre-of-mass frame (what constraints use)."""
    pos, orn = client.getBasePositionAndOrientation(body)
    return transform_from(rotation_from_quaternion(orn), np.array(pos))


def link_frame(client: BulletClient, body: int, link: int) -> np.ndarray:
    """``(4, 4)`` pose in world of the URDF frame of ``link`` (not its centre of mass)."""
    state = client.getLinkState(body, link, computeForwardKinematics=True)
    return transform_from(rotation_from_quaternion(state[5]), np.array(state[4]))


def joint_indices(client: BulletClient, body: int) -> dict[str, int]:
    """Map joint name -> index (a link's index is its parent joint's index)."""
    return {client.getJointInfo(body, j)[1].decode(): j for j in range(client.getNumJoints(body))}


def link_indices(client: BulletClient, body: int) -> dict[str, int]:
    """Map child-link name -> index."""
    return {client.getJointInfo(body, j)[12].decode(): j for j in range(client.getNumJoints(body))}


def link_name(client: BulletClient, body: int, link: int) -> str:
    """Name of ``body``'s link ``link`` (-1: the base link's name, from the body info)."""
    if link < 0:
        return client.getBodyInfo(body)[0].decode()
    return client.getJointInfo(body, link)[12].decode()


def load_urdf_text(client: BulletClient, text: str, folder: Path, name: str, pose: np.ndarray, fixed: bool = False) -> int:
    """Write URDF ``text`` to ``folder/name-<hash>.urdf`` and load it with its link frame at ``pose``.

    The file name carries a hash of the text because Bullet caches what it loaded by file name:
    a second body written to the same name in one client would come back as the first.
    """
    path = folder / f"{name}-{hashlib.sha1(text.encode()).hexdigest()[:12]}.urdf"
    path.write_text(text)
    body = client.loadURDF(str(path), useFixedBase=fixed, flags=pybullet.URDF_USE_INERTIA_FROM_FILE)
    set_base_frame(client, body, pose)
    return body


def static_body(
    client: BulletClient,
    shapes: list[tuple[str, tuple[float, ...], np.ndarray, tuple[float, float, float, float]]],
    collide: bool = True,
) -> int:
    """Create one static (mass 0) body from ``(kind, size, link2world, rgba)`` primitives.

    ``kind`` is ``"box"`` (full extents), ``"cylinder"`` (radius, length) or ``"sphere"`` (radius).
    """
    vis, pos, orn = [], [], []
    for kind, size, pose, rgba in shapes:
        kw: dict = {}
        if kind == "box":
            kw = {"shapeType": pybullet.GEOM_BOX, "halfExtents": [s / 2 for s in size]}
        elif kind == "cylinder":
            kw = {"shapeType": pybullet.GEOM_CYLINDER, "radius": size[0]}
        elif kind == "sphere":
            kw = {"shapeType": pybullet.GEOM_SPHERE, "radius": size[0]}
        else:
            raise ValueError(f"unknown shape kind {kind!r}")
        vis.append((kw, rgba, size))
        pos.append(pose[:3, 3].tolist())
        orn.append(quaternion_from_rotation(pose[:3, :3]))
    vis_id = client.createVisualShapeArray(
        shapeTypes=[v[0]["shapeType"] for v in vis],
        halfExtents=[v[0].get("halfExtents", [0, 0, 0]) for v in vis],
        radii=[v[0].get("radius", 0.0) for v in vis],
        lengths=[v[2][1] if v[0]["shapeType"] == pybullet.GEOM_CYLINDER else 0.0 for v in vis],
        rgbaColors=[v[1] for v in vis],
        visualFramePositions=pos,
        visualFrameOrientations=orn,
    )
    col_id = -1
    if collide:
        col_id = client.createCollisionShapeArray(
            shapeTypes=[v[0]["shapeType"] for v in vis],
            halfExtents=[v[0].get("halfExtents", [0, 0, 0]) for v in vis],
            radii=[v[0].get("radius", 0.0) for v in vis],
            lengths=[v[2][1] if v[0]["shapeType"] == pybullet.GEOM_CYLINDER else 0.0 for v in vis],
            collisionFramePositions=pos,
            collisionFrameOrientations=orn,
        )
    return client.createMultiBody(baseMass=0.0, baseCollisionShapeIndex=col_id, baseVisualShapeIndex=vis_id)


def new_workdir() -> tempfile.TemporaryDirectory:
    """A private folder for the URDF and texture files one twin writes."""
    return tempfile.TemporaryDirectory(prefix="trolleybot-twin-")
