"""Scenes: six procedural families (each aimed at a known failure of real-time denoisers), a randomised
generator for training data, and user XML scenes.

A scene is a :class:`SceneSpec`: objects with a placement, a rigid :class:`~.animation.Motion` and optionally an
area light with a :class:`~.animation.LightCurve`, plus a camera path. ``mitsuba_dict(t)`` gives the state at
frame time t for ``mi.load_dict``; ``transform(object_id, t)`` is the rigid transform the motion vectors (and the
tests, independently) use. Object ids are 1-based in object order; 0 is the background.

Mitsuba's primitives: ``rectangle`` spans [-1, 1]^2 in the local xy plane facing +z, ``cube`` is [-1, 1]^3,
``sphere`` has radius 1 at the origin; placements scale and move them. World: y up, floor at y = 0.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any, Callable

import numpy as np

from .animation import ALWAYS_ON, CameraPath, LightCurve, Motion, SensorPath, orthonormal_camera, rotate, scale, translate


@dataclass
class SceneObject:
    name: str
    shape: str  # "rectangle" | "cube" | "sphere"
    placement: np.ndarray
    bsdf: dict
    motion: Motion = field(default_factory=Motion)
    radiance: tuple[float, float, float] | None = None  # an area light when set
    light: LightCurve = ALWAYS_ON

    def to_world(self, t: float) -> np.ndarray:
        return self.motion.matrix(t) @ self.placement


@dataclass
class SceneSpec:
    family: str
    objects: list[SceneObject]
    camera: CameraPath
    environment: tuple[float, float, float] | None = None  # constant environment radiance
    params: dict = field(default_factory=dict)
    envmap: np.ndarray | None = None  # (H, W, 3) float32 lat-long environment radiance (textures.sky), replaces environment

    # --- what the render loop and the tests ask of a scene
    def object_names(self) -> list[str]:
        return [o.name for o in self.objects]

    def transform(self, object_id: int, t: float) -> np.ndarray:
        """World transform of object ``object_id`` (1-based) at frame time t."""
        return self.objects[object_id - 1].to_world(t)

    def mitsuba_dict(self, t: float, film: tuple[int, int] | None = None) -> dict:
        import mitsuba as mi

        d: dict[str, Any] = {"type": "scene"}
        for o in self.objects:
            s: dict[str, Any] = {"type": o.shape, "to_world": mi.ScalarTransform4f(o.to_world(t).tolist()), "bsdf": _mitsuba_values(o.bsdf)}
            if o.radiance is not None:
                k = o.light.scale(t)
                s["emitter"] = {"type": "area", "radiance": {"type": "rgb", "value": [k * c for c in o.radiance]}}
            d[o.name] = s
        if self.envmap is not None:
            d["environment"] = {"type": "envmap", "bitmap": mi.Bitmap(np.ascontiguousarray(self.envmap, dtype=np.float32))}
        elif self.environment is not None:
            d["environment"] = {"type": "constant", "radiance": {"type": "rgb", "value": list(self.environment)}}
        if film is not None:
            d["sensor"] = sensor_dict(self.camera.to_world(t), self.camera.fov_x, film, self.camera.near, self.camera.far)
        return d

    def load(self, t: float, film: tuple[int, int] | None = None):
        import mitsuba as mi

        # optimize=False: Mitsuba 3.9 would merge shapes with equal BSDFs (issue #1796) and lose their ids/transforms
        return mi.load_dict(self.mitsuba_dict(t, film), optimize=False)

    def moving_objects(self, frames: int) -> bool:
        return any(not o.motion.static for o in self.objects) and frames > 1

    def changing_lights(self, frames: int) -> bool:
        return any(o.radiance is not None and o.light.changes(frames) for o in self.objects)

    def describe(self) -> dict:
        return {"family": self.family, "objects": self.object_names(), "params": self.params}


def sensor_dict(to_world: np.ndarray, fov_x: float, film: tuple[int, int], near: float, far: float, spp: int = 1) -> dict:
    """A Mitsuba perspective sensor equal to our camera (box filter: one pixel's footprint, as our rays)."""
    import mitsuba as mi

    return {
        "type": "perspective",
        "fov": fov_x,
        "fov_axis": "x",
        "near_clip": near,
        "far_clip": far,
        "to_world": mi.ScalarTransform4f(np.asarray(to_world).tolist()),
        "sampler": {"type": "independent", "sample_count": spp},
        "film": {"type": "hdrfilm", "width": film[0], "height": film[1], "rfilter": {"type": "box"}, "pixel_format": "rgb"},
    }


class XmlScene:
    """A user scene file: static geometry and lights from the XML; the camera path from the config, or built from
    the file's own sensor (:meth:`sensor_path`)."""

    def __init__(self, path: str | Path, camera: CameraPath | SensorPath | None = None):
        from .mitsuba_env import init_mitsuba

        init_mitsuba()  # loading a file needs a variant: keep the one set, else llvm_ad_rgb / scalar_rgb
        import mitsuba as mi

        self.path = Path(path)
        if not self.path.is_file():
            raise FileNotFoundError(f"{self.path}: no such scene file")
        self.family = "xml"
        self.camera = camera
        self._scene = mi.load_file(str(self.path), optimize=False)
        self.params = {"file": str(self.path)}

    def sensor_path(self, aspect: float, orbit: float = 0.0, dolly: float = 0.0,
                    up: tuple[float, float, float] = (0.0, 1.0, 0.0)) -> SensorPath:
        """The camera of the file's first sensor, moving by ``orbit`` / ``dolly`` (see SensorPath).

        to_world without its scale; the field of view cropped to the output aspect W/H ``aspect``: the centre of
        the sensor's own frame, never wider than it (a 16:9 sensor rendered square keeps its vertical field); its
        clip planes; the pivot where the central ray first hits (1 unit ahead where it escapes).
        """
        import mitsuba as mi

        sensors = self._scene.sensors()
        if not sensors:
            raise ValueError(f"{self.path}: camera from_scene needs a sensor in the file")
        sensor = sensors[0]
        p = mi.traverse(sensor)
        m = orthonormal_camera(np.array(sensor.world_transform().matrix, dtype=np.float64).reshape(4, 4))
        fov_x = float(np.array(p["x_fov"]).reshape(-1)[0])
        w, h = (int(v) for v in sensor.film().size())
        if aspect < w / h:
            fov_x = float(np.degrees(2 * np.arctan(np.tan(np.radians(fov_x) / 2) * aspect / (w / h))))
        near, far = (float(np.array(p[k]).reshape(-1)[0]) for k in ("near_clip", "far_clip"))
        ray = mi.Ray3f(mi.Point3f(*(float(v) for v in m[:3, 3])), mi.Vector3f(*(float(v) for v in m[:3, 2])))
        hit = float(np.array(self._scene.ray_intersect(ray).t).reshape(-1)[0])
        pivot = hit if np.isfinite(hit) else 1.0
        return SensorPath(tuple(tuple(float(v) for v in row) for row in m), fov_x, pivot, orbit, dolly, up, near, far)

    def object_names(self) -> list[str]:
        return [s.id() or f"shape{i}" for i, s in enumerate(self._scene.shapes())]

    def transform(self, object_id: int, t: float) -> np.ndarray:
        return np.eye(4)

    def load(self, t: float, film=None):
        return self._scene

    def moving_objects(self, frames: int) -> bool:
        return False

    def changing_lights(self, frames: int) -> bool:
        return False

    def describe(self) -> dict:
        return {"family": "xml", "file": str(self.path), "objects": self.object_names()}


# ----------------------------------------------------------------------------------------------------- materials
def diffuse(rgb) -> dict:
    return {"type": "diffuse", "reflectance": {"type": "rgb", "value": list(rgb)}}


def checker(c0, c1, tiles: float) -> dict:
    """A diffuse checkerboard; ``tiles`` checker periods across the shape's uv square (high frequency when large)."""
    return {"type": "diffuse", "reflectance": {
        "type": "checkerboard", "color0": {"type": "rgb", "value": list(c0)}, "color1": {"type": "rgb", "value": list(c1)},
        "to_uv": scale((tiles, tiles, 1.0))}}


def _mitsuba_values(d):
    """Scene specs are plain data (numpy 4x4 for transforms, (H, W, C) for bitmap data); Mitsuba wants
    ScalarTransform4f and TensorXf."""
    import mitsuba as mi

    if isinstance(d, dict):
        return {k: _mitsuba_values(v) for k, v in d.items()}
    if isinstance(d, np.ndarray) and d.shape == (4, 4):
        return mi.ScalarTransform4f(d.tolist())
    if isinstance(d, np.ndarray) and d.ndim == 3:
        return mi.TensorXf(np.ascontiguousarray(d, dtype=np.float32))
    return d


def rough_conductor(roughness: float, material: str = "Au") -> dict:
    """GGX conductor; ``roughness`` is linear (perceptual), Mitsuba's alpha = roughness^2 (format v1's convention)."""
    return {"type": "roughconductor", "material": material, "distribution": "ggx", "alpha": roughness**2}


def rough_plastic(rgb, roughness: float) -> dict:
    return {"type": "roughplastic", "distribution": "ggx", "alpha": roughness**2,
            "diffuse_reflectance": {"type": "rgb", "value": list(rgb)}}


MIRROR = {"type": "conductor", "material": "none"}  # Mitsuba's perfect mirror: eta 0, k 1, reflectance 1
GLASS = {"type": "dielectric", "int_ior": 1.5, "ext_ior": 1.0}
WHITE, RED, GREEN = (0.73, 0.73, 0.73), (0.63, 0.065, 0.05), (0.14, 0.45, 0.091)


# ---------------------------------------------------------------------------------------------------- builders
def _room(walls: dict | None = None, size: float = 2.0, height: float = 2.5, light: float = 12.0,
          light_size: float = 0.5, light_curve: LightCurve = ALWAYS_ON) -> list[SceneObject]:
    """An open-front box: floor, ceiling, back, left, right walls (size = half width) and a ceiling area light."""
    w = {"floor": diffuse(WHITE), "ceiling": diffuse(WHITE), "back": diffuse(WHITE),
         "left": diffuse(RED), "right": diffuse(GREEN), **(walls or {})}
    s, h = size, height
    objs = [
        SceneObject("floor", "rectangle", translate((0, 0, 0)) @ rotate((1, 0, 0), -90) @ scale((s, s, 1)), w["floor"]),
        SceneObject("ceiling", "rectangle", translate((0, h, 0)) @ rotate((1, 0, 0), 90) @ scale((s, s, 1)), w["ceiling"]),
        SceneObject("back", "rectangle", translate((0, h / 2, -s)) @ scale((s, h / 2, 1)), w["back"]),
        SceneObject("left", "rectangle", translate((-s, h / 2, 0)) @ rotate((0, 1, 0), 90) @ scale((s, h / 2, 1)), w["left"]),
        SceneObject("right", "rectangle", translate((s, h / 2, 0)) @ rotate((0, 1, 0), -90) @ scale((s, h / 2, 1)), w["right"]),
    ]
    if light > 0:
        objs.append(SceneObject("light", "rectangle", translate((0, h - 1e-3, 0)) @ rotate((1, 0, 0), 90)
                                @ scale((light_size, light_size, 1)), diffuse((0, 0, 0)), radiance=(light,) * 3,
                                light=light_curve))
    return objs


def _sphere(name, centre, radius, bsdf, motion=Motion(), radiance=None, light=ALWAYS_ON) -> SceneObject:
    return SceneObject(name, "sphere", translate(centre) @ scale(radius), bsdf, motion, radiance, light)


def _box(name, centre, half, bsdf, yaw=0.0, motion=Motion()) -> SceneObject:
    return SceneObject(name, "cube", translate(centre) @ rotate((0, 1, 0), yaw) @ scale(half), bsdf, motion)


def _take(params: dict, defaults: dict, family: str) -> dict:
    unknown = sorted(set(params) - set(defaults))
    if unknown:
        raise KeyError(f"scene family {family!r}: unknown params {unknown}; it takes {sorted(defaults)}")
    return {**defaults, **params}


# ----------------------------------------------------------------------------------------------------- families
def smoke(seed: int = 0, **params) -> SceneSpec:
    """The smallest scene with everything: camera orbit, a moving rough-gold sphere, a diffuse box, an area light."""
    p = _take(params, {"speed": 0.15, "roughness": 0.3}, "smoke")
    objs = _room() + [
        _sphere("sphere", (0.6, 0.5, -0.3), 0.5, rough_conductor(p["roughness"]), Motion(velocity=(-p["speed"], 0, 0))),
        _box("box", (-0.9, 0.4, -0.8), 0.4, diffuse((0.6, 0.6, 0.8)), yaw=20),
    ]
    cam = CameraPath("orbit", origin=(0, 1.2, 4.2), target=(0, 0.9, 0), fov_x=50, speed=1.5)
    return SceneSpec("smoke", objs, cam, params=p)


def diffuse_box(seed: int = 0, **params) -> SceneSpec:
    """(1) Cornell-like diffuse box with an area light: the baseline (noise only, no specular)."""
    p = _take(params, {"speed": 0.05, "light": 12.0}, "diffuse_box")
    objs = _room(light=p["light"]) + [
        _box("tall_box", (-0.7, 0.75, -0.6), (0.4, 0.75, 0.4), diffuse(WHITE), yaw=18, motion=Motion(spin=2.0, pivot=(-0.7, 0, -0.6))),
        _box("short_box", (0.7, 0.35, 0.3), 0.35, diffuse(WHITE), yaw=-17, motion=Motion(velocity=(0, 0, -p["speed"]))),
    ]
    cam = CameraPath("pan", origin=(0, 1.25, 5.0), target=(0, 1.2, 0), fov_x=45, speed=0.4)
    return SceneSpec("diffuse_box", objs, cam, params=p)


def glossy_gallery(seed: int = 0, **params) -> SceneSpec:
    """(2) Rough-conductor spheres (roughness 0.02-0.6) before a textured wall: specular lag, moving reflections."""
    p = _take(params, {"roughness": [0.02, 0.15, 0.35, 0.6], "speed": 0.08, "tiles": 8.0}, "glossy_gallery")
    objs = _room(walls={"back": checker((0.8, 0.8, 0.8), (0.1, 0.1, 0.15), p["tiles"]), "floor": diffuse((0.5, 0.5, 0.5))},
                 light=10.0, light_size=0.8)
    n = len(p["roughness"])
    for i, r in enumerate(p["roughness"]):
        x = -1.35 + 2.7 * i / max(n - 1, 1)
        objs.append(_sphere(f"sphere{i}", (x, 0.4, -0.4), 0.38, rough_conductor(r, "Ag" if i % 2 else "Au")))
    objs.append(_sphere("mover", (1.2, 0.25, 0.7), 0.25, diffuse((0.8, 0.2, 0.1)), Motion(velocity=(-p["speed"] * 3, 0, 0))))
    cam = CameraPath("dolly", origin=(0, 1.1, 4.5), target=(0, 0.6, 0), fov_x=50, speed=p["speed"])
    return SceneSpec("glossy_gallery", objs, cam, params=p)


def mirror_glass(seed: int = 0, **params) -> SceneSpec:
    """(3) A mirror wall and a glass sphere (roughness 0): ghosting of moving objects seen in mirrors."""
    p = _take(params, {"speed": 0.1}, "mirror_glass")
    objs = _room(walls={"left": MIRROR}) + [
        _sphere("glass", (0.5, 0.55, -0.2), 0.55, GLASS),
        _box("mover", (-0.8, 0.3, 0.3), 0.3, diffuse((0.2, 0.3, 0.8)), motion=Motion(velocity=(0, 0, -p["speed"]), spin=4.0, pivot=(-0.8, 0, 0.3))),
        _sphere("ball", (1.1, 0.25, -1.2), 0.25, diffuse((0.9, 0.6, 0.1))),
    ]
    cam = CameraPath("pan", origin=(0.6, 1.2, 4.5), target=(-0.2, 1.0, 0), fov_x=50, speed=-0.5)
    return SceneSpec("mirror_glass", objs, cam, params=p)


def small_lights(seed: int = 0, **params) -> SceneSpec:
    """(4) Small, very bright lights over a glossy floor with a glass ball: fireflies and caustic paths."""
    p = _take(params, {"lights": 4, "power": 400.0, "speed": 1.0}, "small_lights")
    rng = np.random.default_rng(seed)
    objs = _room(walls={"floor": rough_plastic((0.4, 0.4, 0.45), 0.2)}, light=0)
    for i in range(p["lights"]):
        c = (rng.uniform(-1.5, 1.5), rng.uniform(1.6, 2.3), rng.uniform(-1.5, 0.5))
        tint = rng.uniform(0.5, 1.0, 3)
        objs.append(_sphere(f"lamp{i}", c, 0.03, diffuse((0, 0, 0)), radiance=tuple(p["power"] * tint)))
    objs += [
        _sphere("glass", (0.0, 0.5, -0.3), 0.5, GLASS, Motion(amplitude=(0.3, 0, 0), period=12)),
        _box("box", (-1.0, 0.3, -1.0), 0.3, rough_plastic((0.7, 0.7, 0.7), 0.4), yaw=30),
    ]
    cam = CameraPath("orbit", origin=(0, 1.3, 4.3), target=(0, 0.8, -0.3), fov_x=50, speed=p["speed"])
    return SceneSpec("small_lights", objs, cam, params=p)


def disocclusion(seed: int = 0, **params) -> SceneSpec:
    """(5) A fast occluder in front of a high-frequency texture: disocclusion and history rejection."""
    p = _take(params, {"speed": 0.25, "tiles": 24.0, "shake": 0.3}, "disocclusion")
    objs = _room(walls={"back": checker((0.9, 0.9, 0.9), (0.05, 0.05, 0.05), p["tiles"]),
                        "floor": checker((0.7, 0.6, 0.5), (0.2, 0.15, 0.1), p["tiles"] / 2)}, light=14.0) + [
        _box("occluder", (0.9, 1.0, 0.3), (0.25, 0.6, 0.25), diffuse((0.8, 0.3, 0.2)),
             motion=Motion(velocity=(-p["speed"], 0, 0), spin=3.0, pivot=(0.9, 0, 0.3))),
    ]
    cam = CameraPath("static", origin=(0, 1.2, 4.0), target=(0, 1.1, 0), fov_x=50, shake=p["shake"], shake_seed=seed)
    return SceneSpec("disocclusion", objs, cam, params=p)


def light_switch(seed: int = 0, **params) -> SceneSpec:
    """(6) The ceiling light turns off and a side light turns on mid-sequence: temporal lag after a change."""
    p = _take(params, {"switch_at": 2, "shake": 0.2}, "light_switch")
    k = float(p["switch_at"])
    objs = _room(light_curve=LightCurve(off_from=k), walls={"floor": rough_plastic((0.5, 0.5, 0.5), 0.3)}) + [
        SceneObject("side_light", "rectangle", translate((-1.99, 1.2, -0.5)) @ rotate((0, 1, 0), 90) @ scale((0.3, 0.3, 1)),
                    diffuse((0, 0, 0)), radiance=(18.0, 14.0, 9.0), light=LightCurve(on_from=k)),
        _sphere("ball", (0.4, 0.45, -0.4), 0.45, rough_conductor(0.25, "Cu")),
        _box("box", (-0.8, 0.35, 0.0), 0.35, diffuse(WHITE), yaw=25),
    ]
    cam = CameraPath("static", origin=(0, 1.2, 4.3), target=(0, 1.0, 0), fov_x=50, shake=p["shake"], shake_seed=seed)
    return SceneSpec("light_switch", objs, cam, params=p)


def random_scene(seed: int = 0, **params) -> SceneSpec:
    """Randomised training scene: materials, textures, lights, object motion and camera path all from ``seed``."""
    p = _take(params, {"objects": 5, "lights": 2}, "random")
    rng = np.random.default_rng(seed)

    def rgb(lo=0.05, hi=0.9):
        return tuple(float(x) for x in rng.uniform(lo, hi, 3))

    def material():
        kind = rng.choice(["diffuse", "checker", "conductor", "plastic", "glass", "mirror"], p=[0.3, 0.2, 0.2, 0.15, 0.1, 0.05])
        if kind == "diffuse":
            return diffuse(rgb())
        if kind == "checker":
            return checker(rgb(), rgb(), float(rng.uniform(2, 20)))
        if kind == "conductor":
            return rough_conductor(float(rng.uniform(0.02, 0.7)), str(rng.choice(["Au", "Ag", "Cu", "Al"])))
        if kind == "plastic":
            return rough_plastic(rgb(), float(rng.uniform(0.05, 0.6)))
        return GLASS if kind == "glass" else MIRROR

    walls = {w: (checker(rgb(), rgb(), float(rng.uniform(2, 16))) if rng.random() < 0.4 else diffuse(rgb(0.2, 0.8)))
             for w in ("floor", "back", "left", "right")}
    objs = _room(walls=walls, light=float(rng.uniform(6, 16)), light_size=float(rng.uniform(0.2, 0.8)),
                 light_curve=LightCurve(off_from=float(rng.integers(2, 8))) if rng.random() < 0.15 else ALWAYS_ON)
    for i in range(p["lights"] - 1):
        objs.append(_sphere(f"lamp{i}", (rng.uniform(-1.5, 1.5), rng.uniform(1.2, 2.2), rng.uniform(-1.5, 0.5)),
                            float(rng.uniform(0.04, 0.15)), diffuse((0, 0, 0)), radiance=tuple(float(rng.uniform(20, 200)) * np.array(rgb(0.5, 1)))))
    for i in range(p["objects"]):
        r = float(rng.uniform(0.2, 0.5))
        c = (float(rng.uniform(-1.4, 1.4)), r, float(rng.uniform(-1.5, 0.8)))
        motion = Motion()
        if rng.random() < 0.5:
            motion = Motion(velocity=tuple(float(v) for v in rng.uniform(-0.1, 0.1, 3) * (1, 0, 1)),
                            spin=float(rng.uniform(-5, 5)), pivot=c)
        if rng.random() < 0.5:
            objs.append(_sphere(f"obj{i}", c, r, material(), motion))
        else:
            objs.append(_box(f"obj{i}", c, r, material(), yaw=float(rng.uniform(0, 90)), motion=motion))
    kind = str(rng.choice(["static", "orbit", "dolly", "pan"]))
    speed = {"static": 0.0, "orbit": float(rng.uniform(-2, 2)), "dolly": float(rng.uniform(-0.1, 0.1)), "pan": float(rng.uniform(-1, 1))}[kind]
    cam = CameraPath(kind, origin=(float(rng.uniform(-0.8, 0.8)), float(rng.uniform(0.8, 1.6)), float(rng.uniform(3.8, 4.8))),
                     target=(0.0, float(rng.uniform(0.5, 1.0)), -0.3), fov_x=float(rng.uniform(40, 60)), speed=speed,
                     shake=float(rng.uniform(0, 0.4)) if rng.random() < 0.3 else 0.0, shake_seed=seed)
    return SceneSpec("random", objs, cam, params={**p, "seed": seed})


FAMILIES: dict[str, Callable[..., SceneSpec]] = {
    "smoke": smoke,
    "diffuse_box": diffuse_box,
    "glossy_gallery": glossy_gallery,
    "mirror_glass": mirror_glass,
    "small_lights": small_lights,
    "disocclusion": disocclusion,
    "light_switch": light_switch,
    "random": random_scene,
}


# the held-out test families and random_v2 build on the helpers above and add themselves to FAMILIES
from . import scenes_heldout, scenes_random_v2  # noqa: E402,F401


def make_scene(family: str, seed: int = 0, params: dict | None = None, camera: CameraPath | None = None) -> SceneSpec:
    """Build a family's scene; ``camera`` replaces the family's own camera path."""
    if family not in FAMILIES:
        raise KeyError(f"unknown scene family {family!r}; families are {sorted(FAMILIES)}")
    spec = FAMILIES[family](seed, **(params or {}))
    return replace(spec, camera=camera) if camera is not None else spec
