"""The twin's RGB-D camera: render colour, aligned metric depth and segmentation, add sensor noise."""

from __future__ import annotations

import pkgutil
from dataclasses import dataclass

import numpy as np
import pybullet
from pybullet_utils.bullet_client import BulletClient

from trolleybot.camera_model import PinholeCamera
from trolleybot.settings import CameraConfig, DepthNoiseConfig
from trolleybot.sim.twin.bullet import quiet_stdout
from trolleybot.sim.twin.realism import StereoDepthConfig, stereo_depth

# OpenGL's camera looks down -z with y up; the optical frame looks down +z with y down.
optical2gl = np.diag([1.0, -1.0, -1.0, 1.0])


@dataclass(frozen=True)
class Lighting:
    """Light for one render (TinyRenderer honours all of it; EGL uses direction and colour)."""

    direction: tuple[float, float, float] = (0.4, 0.3, 1.0)  # toward the light, world frame
    colour: tuple[float, float, float] = (1.0, 1.0, 1.0)
    ambient: float = 0.55
    diffuse: float = 0.45
    specular: float = 0.1
    shadows: bool = True


@dataclass(frozen=True)
class RgbdImage:
    """What the RGB-D sensor delivers for one exposure.

    Attributes
    ----------
    rgb
        ``(H, W, 3)`` uint8 colour image.
    depth
        ``(H, W)`` float32 depth along the optical axis (m), aligned to ``rgb``; NaN where the
        sensor returns nothing (out of range, dropped on an edge, random dropout).
    stamp
        Sim time of the exposure (s).
    """

    rgb: np.ndarray
    depth: np.ndarray
    stamp: float


@dataclass(frozen=True)
class RenderTruth:
    """Ground truth of one render (labels, metrics and tests only).

    Attributes
    ----------
    segmentation
        ``(H, W)`` int32 PyBullet body id per pixel (-1 where nothing was hit); None for a
        render made without it (``SimCamera.render``'s ``segmentation``).
    depth
        ``(H, W)`` float32 noise-free depth (m); inf where nothing was hit.
    world2optical
        ``(4, 4)`` transform from world to the optical frame at the exposure.
    """

    segmentation: np.ndarray | None
    depth: np.ndarray
    world2optical: np.ndarray


def projection_matrix(camera: PinholeCamera, near: float, far: float) -> np.ndarray:
    """``(4, 4)`` OpenGL projection matrix reproducing the intrinsics ``camera.K`` exactly.

    OpenCV puts pixel centres at integer coordinates, OpenGL at half-integers, hence the +0.5.
    """
    fx, fy = camera.K[0, 0], camera.K[1, 1]
    cx, cy = camera.K[0, 2] + 0.5, camera.K[1, 2] + 0.5
    w, h = camera.width, camera.height
    return np.array(
        [
            [2 * fx / w, 0.0, 1 - 2 * cx / w, 0.0],
            [0.0, 2 * fy / h, 2 * cy / h - 1, 0.0],
            [0.0, 0.0, -(far + near) / (far - near), -2 * far * near / (far - near)],
            [0.0, 0.0, -1.0, 0.0],
        ]
    )


def load_egl(client: BulletClient) -> int | None:
    """Load PyBullet's EGL renderer plugin into ``client``; None where it does not load."""
    loader = pkgutil.get_loader("eglRenderer")
    if loader is None:
        return None
    with quiet_stdout():
        plugin = client.loadPlugin(loader.get_filename(), "_eglRendererPlugin")
    return plugin if plugin >= 0 else None


def add_depth_noise(depth: np.ndarray, cfg: DepthNoiseConfig, rng: np.random.Generator, stereo: StereoDepthConfig | None = None, fx_px: float = 0.0) -> np.ndarray:
    """Apply the depth sensor model to a noise-free ``(H, W)`` depth map (m).

    Range-dependent Gaussian noise, dropouts on depth edges (stereo matching fails where a
    surface ends) and at random, NaN outside ``[min_range_m, max_range_m]``. With ``stereo``
    (the ``d435i`` realism profile), the noise, edges and holes are a stereo pair's instead
    (``realism.stereo_depth``, camera focal length ``fx_px``).
    """
    if stereo is not None:
        noisy = stereo_depth(depth, fx_px, stereo, cfg.edge_threshold_m, cfg.edge_dropout_prob, rng)
        drop = rng.random(depth.shape, dtype=np.float32) < cfg.random_dropout_prob
        drop |= (depth < cfg.min_range_m) | (depth > cfg.max_range_m)  # inf (nothing hit) is beyond range
        noisy[drop] = np.nan
        return noisy
    z = np.minimum(depth.astype(np.float64), 1e6)  # inf (nothing hit) -> far beyond range
    sigma = cfg.sigma_base_m + cfg.sigma_quadratic_per_m * z**2
    noisy = z + rng.standard_normal(z.shape) * sigma
    step = np.zeros_like(z)
    step[:, 1:] = np.maximum(step[:, 1:], np.abs(np.diff(z, axis=1)))
    step[:, :-1] = np.maximum(step[:, :-1], np.abs(np.diff(z, axis=1)))
    step[1:, :] = np.maximum(step[1:, :], np.abs(np.diff(z, axis=0)))
    step[:-1, :] = np.maximum(step[:-1, :], np.abs(np.diff(z, axis=0)))
    drop = (step > cfg.edge_threshold_m) & (rng.random(z.shape) < cfg.edge_dropout_prob)
    drop |= rng.random(z.shape) < cfg.random_dropout_prob
    drop |= (z < cfg.min_range_m) | (z > cfg.max_range_m)
    noisy[drop] = np.nan
    return noisy.astype(np.float32)


class SimCamera:
    """Renders the RGB-D camera of the twin through PyBullet."""

    def __init__(self, client: BulletClient, cfg: CameraConfig, stereo: StereoDepthConfig | None = None):
        self.client = client
        self.cfg = cfg
        self.stereo = stereo  # the d435i profile's depth model; None: camera.yaml's
        self.egl_plugin: int | None = None
        if cfg.renderer in ("auto", "egl"):
            self.egl_plugin = load_egl(client)
            if self.egl_plugin is None and cfg.renderer == "egl":
                raise RuntimeError("camera.renderer is 'egl' but PyBullet's EGL renderer plugin did not load")
        self.renderer = "egl" if self.egl_plugin is not None else "tiny"

    def close(self) -> None:
        if self.egl_plugin is not None:
            with quiet_stdout():
                self.client.unloadPlugin(self.egl_plugin)
            self.egl_plugin = None

    def render(
        self,
        camera: PinholeCamera,
        optical2world: np.ndarray,
        stamp: float,
        rng: np.random.Generator,
        lighting: Lighting = Lighting(),
        depth_noise: bool = True,
        segmentation: bool = True,
    ) -> tuple[RgbdImage, RenderTruth]:
        """Render one frame from the optical frame pose ``optical2world`` ``(4, 4)``.

        ``depth_noise=False`` skips the sensor model (the image's depth is then the true depth),
        for renders that only serve ground truth. ``segmentation=False`` skips the segmentation
        pass (a sixth of the render on the CPU): the truth's ``segmentation`` is then None.
        """
        world2optical = np.linalg.inv(optical2world)
        view = optical2gl @ world2optical
        proj = projection_matrix(camera, self.cfg.near_m, self.cfg.far_m)
        kwargs = {}
        if self.renderer == "tiny":
            kwargs = {
                "lightAmbientCoeff": lighting.ambient,
                "lightDiffuseCoeff": lighting.diffuse,
                "lightSpecularCoeff": lighting.specular,
                "shadow": int(lighting.shadows),
            }
        with quiet_stdout():  # the EGL renderer prints its vendor on every call
            _, _, rgba, depth_buffer, seg = self.client.getCameraImage(
                camera.width,
                camera.height,
                viewMatrix=view.T.flatten().tolist(),
                projectionMatrix=proj.T.flatten().tolist(),
                lightDirection=list(lighting.direction),
                lightColor=list(lighting.colour),
                renderer=pybullet.ER_BULLET_HARDWARE_OPENGL if self.renderer == "egl" else pybullet.ER_TINY_RENDERER,
                flags=0 if segmentation else pybullet.ER_NO_SEGMENTATION_MASK,
                **kwargs,
            )
        rgb = np.asarray(rgba, dtype=np.uint8).reshape(camera.height, camera.width, 4)[:, :, :3].copy()
        # the buffer is float32 (24 bits of depth): linearised in float32, it loses nothing
        d = np.asarray(depth_buffer, dtype=np.float32).reshape(camera.height, camera.width)
        near, far = np.float32(self.cfg.near_m), np.float32(self.cfg.far_m)
        depth_true = far * near / (far - (far - near) * d)
        depth_true[d >= 1.0] = np.inf
        seg = np.asarray(seg, dtype=np.int32).reshape(camera.height, camera.width) if segmentation else None
        depth = add_depth_noise(depth_true, self.cfg.depth, rng, self.stereo, float(camera.K[0, 0])) if depth_noise else depth_true
        return RgbdImage(rgb, depth, stamp), RenderTruth(seg, depth_true, world2optical)
