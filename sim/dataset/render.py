"""`trolleybot dataset render`: synthetic, labelled trolley images from the twin.

Work is split into blocks of ``block_size`` images. A block builds one stage (the default hall
with a pool of trolleys, people and distractor props, and a few procedural floor and wall
textures, all drawn for that block), then stages and renders each image: camera pose with
height, pitch and roll jitter, 0-3 trolleys, people (some placed on the line of sight as
occluders), props (suitcases, benches, bins, signs, other carts, other robots), lighting and hall
looks. Image ``i`` draws its staging from ``(seed, i)`` only and block ``b``'s pool from
``(seed, b)``, so a dataset is the same whatever the number of workers and however often it was
interrupted. A finished block writes ``blocks/block_NNNNN.json`` atomically; a second run skips
finished blocks (resume) and then merges all blocks into COCO files per split.

It is over 400 lines because the block and image staging, the split rules and the merge share
the dataset spec and its seeds; labels, checks, the viewer and the pack have modules of their own.

Trolleys are procedural builds of the families in ``config/trolley_families.yaml`` (and, for a
quarter of the pool, the config trolley the missions use). A block is either a training block,
whose images go to train / val / test and whose pool draws from every family but the held-out
one, or (a ``unseen_fraction`` of blocks) an unseen-family block: its images form the
``unseen_family`` split and its pool is the held-out family alone.

Sensor noise, blur, exposure, white balance and JPEG loss are not baked into the images: they are
training augmentation (``perception/umcp/data.py``), so each epoch sees them afresh. Images are
JPEG (quality 95).
"""

from __future__ import annotations

import dataclasses
import json
import math
import multiprocessing as mp
import os
import time
from dataclasses import dataclass
from pathlib import Path

import cv2
import numpy as np

from trolleybot.camera_model import PinholeCamera
from trolleybot.frames import Pose2, rotation_z, transform_from, wrap_angle
from trolleybot.settings import (
    KEYPOINT_NAMES,
    PersonConfig,
    Pose2Config,
    SceneConfig,
    TrolleyConfig,
    TrolleyPlacement,
    load_scene,
)
from trolleybot.sim.twin.camera import Lighting
from trolleybot.sim.twin.props import PROP_KINDS, prop_parts, prop_radius_m
from trolleybot.sim.twin.textures import floor_texture, wall_texture
from trolleybot.sim.twin.trolley_build import TrolleyBuild
from trolleybot.sim.twin.trolley_families import load_trolley_families, sample_build
from trolleybot.sim.twin.twin import Twin

SPLITS = ("train", "val", "test", "unseen_family")
CONFIG_BUILD_FRACTION = 0.25  # of a training pool: the config trolley the missions meet
SKELETON = [[1, 2], [1, 3], [2, 4], [3, 4], [3, 5], [4, 6], [5, 6]]  # COCO is 1-based


@dataclass(frozen=True)
class DatasetSpec:
    """What to render."""

    count: int  # images
    seed: int
    block_size: int = 50  # images per stage (luggage and looks are redrawn per block)
    val_fraction: float = 0.1
    test_fraction: float = 0.1
    min_visible_px: int = 40  # a trolley with fewer visible pixels gets no annotation
    pool_idle: int = 3
    pool_occupied: int = 3
    pool_people: int = 5
    pool_props: int = 10
    textures_per_block: int = 3  # floor and wall textures each, drawn per block
    unseen_fraction: float = 0.08  # of blocks: held-out family only, the unseen_family split

    def block_is_unseen(self, block: int) -> bool:
        """Whether block ``block`` renders the held-out family (its images: ``unseen_family``)."""
        return bool(np.random.default_rng([self.seed, block, 11]).random() < self.unseen_fraction)

    def split_of(self, index: int) -> str:
        """Deterministic split of image ``index`` (interleaved, so every range is mixed)."""
        if self.block_is_unseen(index // self.block_size):
            return "unseen_family"
        u = np.random.default_rng([self.seed, index, 7]).random()
        if u < self.test_fraction:
            return "test"
        if u < self.test_fraction + self.val_fraction:
            return "val"
        return "train"


def _stage_scene(base: SceneConfig, spec: DatasetSpec, rng: np.random.Generator, variants: list[str]) -> SceneConfig:
    """The default hall with the block's pool of trolleys and people (parked; staged per image)."""
    trolleys = []
    n = spec.pool_idle + spec.pool_occupied
    for i in range(n):
        state = "idle" if i < spec.pool_idle else "occupied"
        xy = (-8.0 + 1.0 * i, -6.0)
        trolleys.append(TrolleyPlacement(Pose2Config(xy, 0.0), state, variants[int(rng.integers(len(variants)))]))
    people = []
    for i in range(spec.pool_people):
        shirt = tuple(float(v) for v in rng.uniform(0.05, 0.9, 3)) + (1.0,)
        people.append(PersonConfig(((-8.0 + i, 6.0),), 0.0, float(rng.uniform(1.1, 1.95)), shirt))
    return dataclasses.replace(base, name="dataset_stage", trolleys=tuple(trolleys), people=tuple(people), demo_route_m=())


def _free(xy: np.ndarray, radius: float, scene: SceneConfig, taken: list[tuple[np.ndarray, float]]) -> bool:
    hx, hy = scene.hall.size_m[0] / 2 - radius, scene.hall.size_m[1] / 2 - radius
    if not (-hx < xy[0] < hx and -hy < xy[1] < hy):
        return False
    for p in scene.pillars:
        if np.hypot(*(xy - p.xy_m)) < p.radius_m + radius:
            return False
    for b in scene.benches:
        if np.hypot(*(xy - b.pose.xy_m)) < b.size_m[0] / 2 + radius:
            return False
    return all(np.hypot(*(xy - q)) >= r + radius for q, r in taken)


def _room_ahead(xy: np.ndarray, yaw: float, scene: SceneConfig) -> float:
    """Distance (m) from ``xy`` along ``yaw`` to the hall's walls."""
    hx, hy = scene.hall.size_m[0] / 2, scene.hall.size_m[1] / 2
    c, s = math.cos(yaw), math.sin(yaw)
    tx = (hx - xy[0]) / c if c > 1e-9 else (-hx - xy[0]) / c if c < -1e-9 else math.inf
    ty = (hy - xy[1]) / s if s > 1e-9 else (-hy - xy[1]) / s if s < -1e-9 else math.inf
    return min(tx, ty)


def pool_builds(spec: DatasetSpec, block: int, n: int, cfg: TrolleyConfig, rng: np.random.Generator) -> list[TrolleyBuild]:
    """The block's ``n`` trolley builds: the held-out family alone in an unseen-family block;
    otherwise the training families, with a share of config trolleys in its colour variants."""
    families = load_trolley_families()
    if spec.block_is_unseen(block):
        return [sample_build(families.family(families.held_out), cfg, rng) for _ in range(n)]
    training = families.training()
    builds = []
    for _ in range(n):
        if rng.random() < CONFIG_BUILD_FRACTION:
            builds.append(TrolleyBuild.from_config(cfg, cfg.variants[int(rng.integers(len(cfg.variants)))]))
        else:
            builds.append(sample_build(training[int(rng.integers(len(training)))], cfg, rng))
    return builds


@dataclass(frozen=True)
class BlockLooks:
    """What a block draws once and its images pick from: textures and distractor props."""

    floor_textures: tuple[int, ...]
    wall_textures: tuple[int, ...]
    props: tuple[int, ...]  # body ids
    prop_radii_m: tuple[float, ...]


def block_looks(twin: Twin, spec: DatasetSpec, rng: np.random.Generator) -> BlockLooks:
    """Procedural textures and a pool of props for one block (loaded into ``twin``)."""
    floors = tuple(twin.load_texture(floor_texture(rng), f"floor{k}") for k in range(spec.textures_per_block))
    walls = tuple(twin.load_texture(wall_texture(rng), f"wall{k}") for k in range(spec.textures_per_block))
    parts = [prop_parts(PROP_KINDS[int(rng.integers(len(PROP_KINDS)))], rng) for _ in range(spec.pool_props)]
    bodies = twin.add_props(parts)
    return BlockLooks(floors, walls, bodies, tuple(prop_radius_m(p) for p in parts))


@dataclass(frozen=True)
class StagedImage:
    camera: PinholeCamera
    robot: Pose2
    trolleys: tuple[int, ...]  # pool indices in view
    lighting: Lighting


def stage_image(twin: Twin, spec: DatasetSpec, index: int, pool_states: list[str], looks: BlockLooks | None = None) -> StagedImage:
    """Place camera, trolleys, people and props for image ``index``; returns what was staged."""
    rng = np.random.default_rng([spec.seed, index])
    scene = twin.scene
    robot_cfg = twin.robot_cfg
    mount = dataclasses.replace(
        robot_cfg.camera_mount,
        z_m=robot_cfg.camera_mount.z_m + float(rng.uniform(-0.05, 0.05)),
        pitch_rad=robot_cfg.camera_mount.pitch_rad + math.radians(float(rng.uniform(-4.0, 4.0))),
    )
    camera = PinholeCamera.from_config(twin.camera_cfg, mount)
    # roll about the optical axis: a robot on an uneven floor or a camera mounted slightly off
    roll = transform_from(rotation_z(math.radians(float(rng.uniform(-2.0, 2.0)))), np.zeros(3))
    camera = dataclasses.replace(camera, optical2base=camera.optical2base @ roll)
    half_fov = math.atan2(camera.width / 2, camera.K[0, 0])
    props = looks.props if looks is not None else ()
    twin.hide_bodies(list(twin.trolley_bodies()) + list(twin.people_bodies()) + list(props))
    for _ in range(200):
        robot_xy = np.array([rng.uniform(-1, 1) * (scene.hall.size_m[0] / 2 - 1.0), rng.uniform(-1, 1) * (scene.hall.size_m[1] / 2 - 1.0)])
        yaw = float(rng.uniform(-math.pi, math.pi))
        # look into the hall, not at a wall an arm's length away
        if _free(robot_xy, 0.4, scene, []) and _room_ahead(robot_xy, yaw, scene) > 5.0:
            break
    robot = Pose2(float(robot_xy[0]), float(robot_xy[1]), yaw)
    twin.place_robot(robot)
    cam_xy = robot.transform_points(np.array([[mount.x_m, mount.y_m]]))[0]
    count = int(rng.choice(4, p=[0.08, 0.37, 0.30, 0.25]))
    taken: list[tuple[np.ndarray, float]] = [(cam_xy, 0.6)]
    free_idle = [i for i, s in enumerate(pool_states) if s == "idle"]
    free_occ = [i for i, s in enumerate(pool_states) if s == "occupied"]
    placed: list[tuple[int, np.ndarray, float]] = []
    for _ in range(count):
        pool = free_occ if (rng.random() < 0.5 and free_occ) or not free_idle else free_idle
        if not pool:
            break
        for _ in range(30):
            distance = float(rng.uniform(1.0, 12.0))
            bearing = robot.yaw + float(rng.uniform(-1, 1)) * (half_fov + math.radians(6))
            xy = cam_xy + distance * np.array([math.cos(bearing), math.sin(bearing)])
            if _free(xy, 0.5, scene, taken):
                break
        else:
            continue
        i = pool.pop(int(rng.integers(len(pool))))
        yaw = float(rng.uniform(-math.pi, math.pi))
        twin.place_trolley(i, Pose2(float(xy[0]), float(xy[1]), yaw), tuple(rng.uniform(-math.pi, math.pi, 4)))
        taken.append((xy, 0.5))
        placed.append((i, xy, distance))
    people = list(range(len(twin.people_bodies())))
    rng.shuffle(people)
    n_people = int(rng.choice(4, p=[0.3, 0.35, 0.25, 0.1]))
    for k in people[:n_people]:
        for _ in range(20):
            if placed and rng.random() < 0.6:
                _, txy, d = placed[int(rng.integers(len(placed)))]
                frac = float(rng.uniform(0.25, 0.85))
                ray = (txy - cam_xy) / max(d, 1e-6)
                lateral = np.array([-ray[1], ray[0]]) * float(rng.uniform(-0.45, 0.45))
                xy = cam_xy + frac * (txy - cam_xy) + lateral
            else:
                bearing = robot.yaw + float(rng.uniform(-1, 1)) * half_fov * 1.2
                xy = cam_xy + float(rng.uniform(1.0, 10.0)) * np.array([math.cos(bearing), math.sin(bearing)])
            if _free(xy, 0.3, scene, taken[1:]) and np.hypot(*(xy - cam_xy)) > 1.3:
                twin.place_person(k, Pose2(float(xy[0]), float(xy[1]), float(rng.uniform(-math.pi, math.pi))))
                taken.append((xy, 0.3))
                break
    if looks is not None:
        order = rng.permutation(len(looks.props))
        for k in order[: int(rng.integers(0, 6))]:
            radius = looks.prop_radii_m[k]
            for _ in range(20):
                if placed and rng.random() < 0.35:  # beside a trolley, often overlapping it in view
                    _, txy, _ = placed[int(rng.integers(len(placed)))]
                    angle = float(rng.uniform(-math.pi, math.pi))
                    xy = txy + (0.55 + radius + float(rng.uniform(0.0, 0.6))) * np.array([math.cos(angle), math.sin(angle)])
                else:
                    bearing = robot.yaw + float(rng.uniform(-1, 1)) * half_fov * 1.2
                    xy = cam_xy + float(rng.uniform(1.5, 12.0)) * np.array([math.cos(bearing), math.sin(bearing)])
                if _free(xy, radius, scene, taken[1:]) and np.hypot(*(xy - cam_xy)) > 1.0 + radius:
                    twin.place_prop(looks.props[k], Pose2(float(xy[0]), float(xy[1]), float(rng.uniform(-math.pi, math.pi))))
                    taken.append((xy, radius))
                    break
    elevation = math.radians(float(rng.uniform(20, 88)))
    azimuth = float(rng.uniform(-math.pi, math.pi))
    warm = float(rng.uniform(-0.15, 0.15))
    lighting = Lighting(
        direction=(math.cos(elevation) * math.cos(azimuth), math.cos(elevation) * math.sin(azimuth), math.sin(elevation)),
        colour=(1.0 + warm, 1.0, 1.0 - warm),
        ambient=float(rng.uniform(0.3, 0.8)),
        diffuse=float(rng.uniform(0.2, 0.65)),
        specular=float(rng.uniform(0.0, 0.35)),
        shadows=bool(rng.random() < 0.8),
    )
    twin.lighting = lighting
    floor_tint = rng.uniform(0.55, 1.0, 3)
    wall = rng.uniform(0.55, 0.95) * (1 + rng.uniform(-0.08, 0.08, 3))
    floor_tex = wall_tex = None
    if looks is not None and rng.random() < 0.8:  # else the scene's own tiles, tinted
        floor_tex = looks.floor_textures[int(rng.integers(len(looks.floor_textures)))]
        wall_tex = looks.wall_textures[int(rng.integers(len(looks.wall_textures)))]
        floor_tint = rng.uniform(0.8, 1.0, 3)
        wall = rng.uniform(0.85, 1.0, 3)
    twin.set_hall_colours(
        tuple(float(v) for v in floor_tint) + (1.0,), tuple(float(np.clip(v, 0, 1)) for v in wall) + (1.0,), floor_tex, wall_tex
    )
    return StagedImage(camera, robot, tuple(i for i, _, _ in placed), lighting)


def camera_ground_frame(camera: PinholeCamera, robot: Pose2) -> Pose2:
    """The camera's ground frame in the map: below the optical centre, x along the camera's
    horizontal viewing direction, z up."""
    optical2world = robot.to_transform() @ camera.optical2base
    forward = optical2world[:3, 2]
    return Pose2(float(optical2world[0, 3]), float(optical2world[1, 3]), math.atan2(forward[1], forward[0]))


def annotate(twin: Twin, spec: DatasetSpec, staged: StagedImage, image_id: int, first_ann_id: int) -> list[dict]:
    """COCO annotations for the trolleys in view, with yaw, observation angle and visibility."""
    truth = twin.frame_truth()
    seg = truth.render.segmentation
    ground = camera_ground_frame(staged.camera, staged.robot)
    world_truth = twin.truth()
    bodies = twin.trolley_bodies()
    anns = []
    for i in staged.trolleys:
        body = bodies[i]
        mask = seg == body
        visible_px = int(mask.sum())
        if visible_px < spec.min_visible_px:
            continue
        others = [b for b in bodies if b != body] + list(twin.people_bodies()) + list(twin.static_bodies()) + list(twin.prop_bodies())
        saved = twin.hide_bodies(others)
        alone = twin.render_truth(staged.camera)
        twin.restore_bodies(saved)
        alone_px = int((alone.segmentation == body).sum())
        rows, cols = np.nonzero(mask)
        x0, y0, x1, y1 = int(cols.min()), int(rows.min()), int(cols.max()) + 1, int(rows.max()) + 1
        labels = truth.keypoints[i]
        kps = []
        for (u, v), vis in zip(labels.uv, labels.visibility, strict=True):
            kps += [float(u), float(v), int(vis)] if vis > 0 else [0.0, 0.0, 0]
        tpose = world_truth.trolleys[i].pose
        rel = ground.inverse().compose(tpose)
        ray = math.atan2(rel.y, rel.x)
        anns.append(
            {
                "id": first_ann_id + len(anns),
                "image_id": image_id,
                "category_id": 1,
                "bbox": [x0, y0, x1 - x0, y1 - y0],
                "area": visible_px,
                "iscrowd": 0,
                "keypoints": kps,
                "num_keypoints": int((labels.visibility > 0).sum()),
                "yaw_deg": math.degrees(rel.yaw),
                "observation_angle_deg": math.degrees(float(wrap_angle(rel.yaw - ray))),
                "visibility": visible_px / max(alone_px, 1),
                "state": world_truth.trolleys[i].state,
                "variant": world_truth.trolleys[i].variant,
                "family": world_truth.trolleys[i].family,
                "distance_m": math.hypot(rel.x, rel.y),
                "position_in_ground_m": [rel.x, rel.y],
            }
        )
    return anns


def open_block_stage(twin: Twin, spec: DatasetSpec, block: int) -> tuple[list[str], BlockLooks]:
    """Reset ``twin`` to block ``block``'s stage: its trolley builds, people, textures and props.

    Returns the pool's trolley states and the looks its images pick from.
    """
    rng = np.random.default_rng([spec.seed, block, 1])
    variants = [v.name for v in twin.trolley_cfg.variants]
    scene = _stage_scene(load_scene("default"), spec, rng, variants)
    builds = pool_builds(spec, block, len(scene.trolleys), twin.trolley_cfg, rng)
    twin.reset(int(rng.integers(2**31)), scene, builds)
    looks = block_looks(twin, spec, rng)
    return [t.state for t in scene.trolleys], looks


def render_block(out: Path, spec: DatasetSpec, block: int) -> dict:
    """Render one block of images into ``out/images`` and write its labels; returns them."""
    first, last = block * spec.block_size, min(spec.count, (block + 1) * spec.block_size)
    images, anns = [], []
    t0 = time.perf_counter()
    with Twin() as twin:
        pool_states, looks = open_block_stage(twin, spec, block)
        for index in range(first, last):
            staged = stage_image(twin, spec, index, pool_states, looks)
            image = twin.render(staged.camera)
            name = f"images/{index:06d}.jpg"
            cv2.imwrite(str(out / name), cv2.cvtColor(image.rgb, cv2.COLOR_RGB2BGR), [cv2.IMWRITE_JPEG_QUALITY, 95])
            new = annotate(twin, spec, staged, index, index * 10)
            anns += new
            optical2world = staged.robot.to_transform() @ staged.camera.optical2base
            images.append(
                {
                    "id": index,
                    "file_name": name,
                    "width": staged.camera.width,
                    "height": staged.camera.height,
                    "split": spec.split_of(index),
                    "trolley_count": len(new),
                    "camera": {
                        "K": staged.camera.K.tolist(),
                        "optical2world": optical2world.tolist(),
                        "height_m": float(optical2world[2, 3]),
                        "pitch_deg": math.degrees(math.asin(float(-optical2world[2, 2]))),
                    },
                    "renderer": twin.renderer,
                }
            )
    result = {"block": block, "images": images, "annotations": anns, "seconds": time.perf_counter() - t0}
    tmp = out / "blocks" / f".block_{block:05d}.json.tmp"
    tmp.write_text(json.dumps(result))
    os.replace(tmp, out / "blocks" / f"block_{block:05d}.json")
    return result


def _worker(args: tuple[str, DatasetSpec, int]) -> tuple[int, int, float]:
    out, spec, block = args
    result = render_block(Path(out), spec, block)
    return block, len(result["images"]), result["seconds"]


def coco_category() -> dict:
    return {"id": 1, "name": "trolley", "supercategory": "trolley", "keypoints": list(KEYPOINT_NAMES), "skeleton": SKELETON}


def merge_blocks(out: Path, spec: DatasetSpec) -> dict[str, Path]:
    """Merge finished blocks into ``annotations/{train,val,test}.json`` (COCO keypoints)."""
    n_blocks = math.ceil(spec.count / spec.block_size)
    per_split: dict[str, dict] = {s: {"images": [], "annotations": []} for s in SPLITS}
    for b in range(n_blocks):
        data = json.loads((out / "blocks" / f"block_{b:05d}.json").read_text())
        split_of = {}
        for img in data["images"]:
            per_split[img["split"]]["images"].append(img)
            split_of[img["id"]] = img["split"]
        for ann in data["annotations"]:
            per_split[split_of[ann["image_id"]]]["annotations"].append(ann)
    (out / "annotations").mkdir(exist_ok=True)
    paths = {}
    for split, d in per_split.items():
        coco = {
            "info": {"description": f"trolleybot synthetic trolleys, split {split}", "seed": spec.seed, "count": spec.count, "version": 1},
            "licenses": [],
            "categories": [coco_category()],
            "images": d["images"],
            "annotations": d["annotations"],
        }
        paths[split] = out / "annotations" / f"{split}.json"
        paths[split].write_text(json.dumps(coco))
    return paths


def render_dataset(out: Path, spec: DatasetSpec, workers: int = 2, progress: bool = True) -> dict:
    """Render (or resume rendering) a dataset into ``out``; returns a summary with throughput.

    Raises
    ------
    ValueError
        When ``out`` already holds a dataset rendered with another spec (nothing is touched).
    """
    if spec.count < 1 or spec.block_size < 1 or workers < 1:
        raise ValueError(f"count, block_size and workers must be >= 1, got {spec.count}, {spec.block_size}, {workers}")
    out.mkdir(parents=True, exist_ok=True)
    manifest = out / "dataset.json"
    spec_dict = dataclasses.asdict(spec)
    families = load_trolley_families()
    families_dict = {"held_out": families.held_out, "families": [dataclasses.asdict(f) for f in families.families]}
    if manifest.exists():
        old_manifest = json.loads(manifest.read_text())
        old = old_manifest["spec"]
        if old != spec_dict:
            raise ValueError(f"{out} holds a dataset rendered with {old}; refusing to mix it with {spec_dict}")
        if json.loads(json.dumps(old_manifest.get("families"))) != json.loads(json.dumps(families_dict)):
            raise ValueError(f"{out} was rendered with other trolley families than config/trolley_families.yaml holds now; refusing to mix them")
    (out / "images").mkdir(exist_ok=True)
    (out / "blocks").mkdir(exist_ok=True)
    n_blocks = math.ceil(spec.count / spec.block_size)
    todo = [b for b in range(n_blocks) if not (out / "blocks" / f"block_{b:05d}.json").exists()]
    done_images = spec.count - sum(min(spec.count, (b + 1) * spec.block_size) - b * spec.block_size for b in todo)
    t0 = time.perf_counter()
    rendered = 0
    from tqdm import tqdm

    bar = tqdm(total=spec.count, initial=done_images, unit="img", disable=not progress, desc="render")
    if todo:
        if workers <= 1:
            results = (_worker((str(out), spec, b)) for b in todo)
            for _, n, _ in results:
                rendered += n
                bar.update(n)
        else:
            with mp.get_context("spawn").Pool(workers) as pool:
                for _, n, _ in pool.imap_unordered(_worker, [(str(out), spec, b) for b in todo]):
                    rendered += n
                    bar.update(n)
    bar.close()
    wall = time.perf_counter() - t0
    paths = merge_blocks(out, spec)
    summary = {
        "spec": spec_dict,
        "families": families_dict,
        "workers": workers,
        "rendered_now": rendered,
        "wall_time_s": wall,
        "images_per_s": rendered / wall if rendered else None,
        "annotations": {s: str(p.relative_to(out)) for s, p in paths.items()},
    }
    manifest.write_text(json.dumps(summary, indent=2) + "\n")
    return summary
