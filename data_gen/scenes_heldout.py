"""Held-out test families (configs/data/test.yaml): scene types that neither the six val families nor the
randomised training generators build, so a test score measures generalisation and not a memorised family.

| family | stresses |
|---|---|
| ``fence`` | thin geometry: 1-2 px slats and rails before a lit, textured wall, with parallax |
| ``rolling_ball`` | a textured ball rolling over a high-frequency tiled floor; a textured-roughness metal plate |
| ``sky_exterior`` | outdoor light: a procedural sky envmap, a sun-like tiny bright emitter, a moving body, open background |
| ``light_corridor`` | many small lights (some switching) along a long glossy corridor, dolly forward |
| ``glass_shelf`` | glass-heavy: smooth and rough dielectrics, tinted glass, a moving light behind them |
| ``camera_cut`` | a fast camera turn, then a hard cut to an unrelated viewpoint |

Registered in ``scenes.FAMILIES`` (scenes.py imports this module). Each family takes ``seed`` (scene variation where
it has any) and the documented params; unknown params are errors.
"""

from __future__ import annotations

import math

import numpy as np

from . import textures as tx
from .animation import ALWAYS_ON, CameraCuts, CameraPath, LightCurve, Motion, rotate, scale, translate
from .scenes import (FAMILIES, GLASS, WHITE, SceneObject, SceneSpec, _box, _room, _sphere, _take, diffuse, rough_conductor,
                     rough_plastic)


# ------------------------------------------------------------------------------------- materials on top of scenes.py
def textured_diffuse(rgb_map: np.ndarray, repeat: float = 1.0) -> dict:
    return {"type": "diffuse", "reflectance": tx.bitmap(rgb_map, repeat)}


def textured_plastic(rgb_map: np.ndarray, roughness: float, repeat: float = 1.0) -> dict:
    """Rough plastic with a bitmap diffuse albedo (Mitsuba's roughplastic takes no roughness texture)."""
    return {"type": "roughplastic", "distribution": "ggx", "alpha": roughness**2,
            "diffuse_reflectance": tx.bitmap(rgb_map, repeat)}


def textured_conductor(alpha_map: np.ndarray, material: str = "Al", repeat: float = 1.0) -> dict:
    """GGX conductor whose alpha (= roughness^2) is a bitmap: per-pixel roughness in the G-buffer."""
    return {"type": "roughconductor", "material": material, "distribution": "ggx", "alpha": tx.bitmap(alpha_map, repeat)}


def conductor(material: str = "Ag") -> dict:
    """A smooth (delta) conductor of a named metal."""
    return {"type": "conductor", "material": material}


def rough_glass(roughness: float, tint=(1.0, 1.0, 1.0)) -> dict:
    return {"type": "roughdielectric", "distribution": "ggx", "alpha": roughness**2, "int_ior": 1.5, "ext_ior": 1.0,
            "specular_transmittance": {"type": "rgb", "value": list(tint)}}


def tinted_glass(tint) -> dict:
    return {**GLASS, "specular_transmittance": {"type": "rgb", "value": list(tint)}}


def _panel(name, centre, half_x, half_y, yaw, bsdf, motion=Motion(), radiance=None, light=ALWAYS_ON) -> SceneObject:
    """A rectangle of half size (half_x, half_y) standing upright, facing +z rotated by ``yaw`` degrees about y."""
    return SceneObject(name, "rectangle", translate(centre) @ rotate((0, 1, 0), yaw) @ scale((half_x, half_y, 1)),
                       bsdf, motion, radiance, light)


# ----------------------------------------------------------------------------------------------------- families
def fence(seed: int = 0, **params) -> SceneSpec:
    """Thin geometry: ``slats`` vertical bars of half width ``width`` (about 1 px at 128x128) and two rails in front
    of a bright textured wall; the camera orbits ``speed`` degrees/frame so the bars slide over the wall (parallax),
    and a ball rolls behind them."""
    p = _take(params, {"slats": 28, "width": 0.012, "speed": 0.8, "light": 14.0}, "fence")
    rng = np.random.default_rng(seed)
    wall = tx.colour_map(tx.value_noise(rng, 128, 6), (0.75, 0.55, 0.3), (0.95, 0.9, 0.75))
    objs = _room(walls={"back": textured_diffuse(wall, 2.0), "floor": diffuse((0.45, 0.45, 0.4))}, size=2.2,
                 light=p["light"], light_size=0.6)
    wood = diffuse((0.25, 0.15, 0.08))
    n = int(p["slats"])
    for i in range(n):
        x = -1.6 + 3.2 * i / max(n - 1, 1)
        objs.append(_box(f"slat{i}", (x, 0.7, 0.6), (p["width"], 0.7, p["width"]), wood))
    for k, y in enumerate((0.35, 1.2)):
        objs.append(_box(f"rail{k}", (0.0, y, 0.62), (1.65, p["width"] * 0.8, p["width"] * 0.8), wood))
    objs.append(_sphere("ball", (-1.0, 0.3, -0.8), 0.3, rough_plastic((0.2, 0.4, 0.8), 0.3), Motion(velocity=(0.06, 0, 0))))
    cam = CameraPath("orbit", origin=(0.3, 1.0, 3.8), target=(0, 0.8, 0), fov_x=50, speed=p["speed"])
    return SceneSpec("fence", objs, cam, params=p)


def rolling_ball(seed: int = 0, **params) -> SceneSpec:
    """A ball with a striped albedo rolls (rotation matched to its speed) over a floor of small tiles (``tiles``
    repeats of a 4x4-tile bitmap, high frequency); a metal plate with noise-textured roughness 0.1-0.7 lies on the
    floor; the camera dollies in."""
    p = _take(params, {"speed": 0.08, "radius": 0.35, "tiles": 3.0, "dolly": 0.04}, "rolling_ball")
    rng = np.random.default_rng(seed)
    floor = tx.colour_map(tx.tiles(rng, 128, 4, 0.08), (0.05, 0.05, 0.05), (0.8, 0.7, 0.55))
    ball = tx.colour_map(tx.stripes(rng, 64, 6), (0.8, 0.15, 0.1), (0.9, 0.85, 0.8))
    plate = tx.roughness_to_alpha_map(tx.value_noise(rng, 64, 4), 0.1, 0.7)
    objs = _room(walls={"floor": textured_plastic(floor, 0.35, p["tiles"])}, size=2.4, light=12.0, light_size=0.7)
    r, v = p["radius"], p["speed"]
    # rolling without slipping along +x: spin about -z at v / r radians per frame
    roll = Motion(velocity=(v, 0, 0), spin_axis=(0, 0, -1), spin=math.degrees(v / r), pivot=(-1.3, r, -0.3))
    objs.append(SceneObject("ball", "sphere", translate((-1.3, r, -0.3)) @ scale(r), textured_diffuse(ball, 1.0), roll))
    objs.append(_box("plate", (0.6, 0.02, 0.5), (0.5, 0.02, 0.35), textured_conductor(plate, "Al"), yaw=15))
    objs.append(_box("crate", (1.4, 0.3, -1.4), 0.3, diffuse((0.5, 0.55, 0.6)), yaw=30))
    cam = CameraPath("dolly", origin=(0.4, 1.4, 4.6), target=(0, 0.3, 0), fov_x=50, speed=p["dolly"])
    return SceneSpec("rolling_ball", objs, cam, params=p)


def sky_exterior(seed: int = 0, **params) -> SceneSpec:
    """Outdoors: a large noise-textured ground under a procedural sky (an ``envmap`` bitmap), a sun-like emitter
    (a sphere subtending ~1 degree, radiance ``sun``), a body (box and glossy cabin) driving across at ``speed``,
    pillars, a chrome ball; the camera orbits slowly. Much of the frame is sky: misses with camera-only motion."""
    p = _take(params, {"sun": 12000.0, "speed": 0.12, "orbit": 0.6, "sun_u": 0.2, "sun_v": 0.3}, "sky_exterior")
    rng = np.random.default_rng(seed)
    ground = tx.colour_map(tx.value_noise(rng, 128, 8), (0.12, 0.16, 0.06), (0.35, 0.32, 0.2))
    objs = [SceneObject("ground", "rectangle", rotate((1, 0, 0), -90) @ scale((30, 30, 1)), textured_diffuse(ground, 12.0))]
    sun = tx.sun_direction(p["sun_u"], p["sun_v"]) * 150.0
    objs.append(_sphere("sun", tuple(sun), 1.3, diffuse((0, 0, 0)), radiance=(p["sun"], 0.92 * p["sun"], 0.8 * p["sun"])))
    drive = Motion(velocity=(-p["speed"], 0, 0))
    objs += [
        _box("body", (1.5, 0.35, 0.0), (0.7, 0.25, 0.35), rough_plastic((0.7, 0.05, 0.05), 0.2), motion=drive),
        _sphere("cabin", (1.4, 0.65, 0.0), 0.3, rough_conductor(0.1, "Al"), drive),
        _box("pillar0", (-1.8, 1.0, -1.5), (0.15, 1.0, 0.15), diffuse((0.7, 0.7, 0.65))),
        _box("pillar1", (0.6, 1.0, -2.5), (0.15, 1.0, 0.15), diffuse((0.7, 0.7, 0.65))),
        _sphere("chrome", (-0.7, 0.4, 0.9), 0.4, conductor("Ag")),
    ]
    cam = CameraPath("orbit", origin=(0.5, 1.3, 5.5), target=(0, 0.6, 0), fov_x=55, speed=p["orbit"])
    sky = tx.sky(256, sun_u=p["sun_u"], sun_v=p["sun_v"])
    return SceneSpec("sky_exterior", objs, cam, params=p, envmap=sky)


def light_corridor(seed: int = 0, **params) -> SceneSpec:
    """A 12-unit corridor with ``lights`` small sphere lights (radius 0.03, radiance ~``power``, random tints) along
    the ceiling edges, a quarter of them switching on or off mid-sequence; glossy floor (roughness 0.15); a figure
    walks towards the camera, which dollies forward ``speed`` units/frame."""
    p = _take(params, {"lights": 12, "power": 500.0, "speed": 0.12}, "light_corridor")
    rng = np.random.default_rng(seed)
    length, half_w, h = 12.0, 1.0, 2.4
    wall = tx.colour_map(tx.tiles(rng, 128, 2, 0.04), (0.1, 0.1, 0.1), (0.7, 0.68, 0.6))
    zc = -length / 2 + 2
    objs = [
        SceneObject("floor", "rectangle", translate((0, 0, zc)) @ rotate((1, 0, 0), -90) @ scale((half_w, length / 2, 1)),
                    rough_plastic((0.3, 0.3, 0.32), 0.15)),
        SceneObject("ceiling", "rectangle", translate((0, h, zc)) @ rotate((1, 0, 0), 90) @ scale((half_w, length / 2, 1)),
                    diffuse((0.6, 0.6, 0.6))),
        SceneObject("left", "rectangle", translate((-half_w, h / 2, zc)) @ rotate((0, 1, 0), 90) @ scale((length / 2, h / 2, 1)),
                    textured_diffuse(wall, 6.0)),
        SceneObject("right", "rectangle", translate((half_w, h / 2, zc)) @ rotate((0, 1, 0), -90) @ scale((length / 2, h / 2, 1)),
                    textured_diffuse(wall, 6.0)),
        SceneObject("end", "rectangle", translate((0, h / 2, zc - length / 2)) @ scale((half_w, h / 2, 1)), diffuse((0.5, 0.3, 0.2))),
    ]
    n = int(p["lights"])
    for i in range(n):
        side = -1 if i % 2 else 1
        z = 1.5 - (length - 1) * (i // 2) / max((n - 1) // 2, 1)
        tint = rng.uniform(0.6, 1.0, 3)
        curve = ALWAYS_ON
        if rng.random() < 0.25:
            k = float(rng.integers(2, 12))
            curve = LightCurve(off_from=k) if rng.random() < 0.5 else LightCurve(on_from=k)
        objs.append(_sphere(f"lamp{i}", (side * (half_w - 0.15), h - 0.12, z), 0.03, diffuse((0, 0, 0)),
                            radiance=tuple(float(c) for c in p["power"] * tint), light=curve))
    objs.append(_box("figure", (0.3, 0.85, -6.0), (0.2, 0.85, 0.12), diffuse((0.2, 0.3, 0.5)), motion=Motion(velocity=(0, 0, 0.08))))
    objs.append(_box("bench", (-0.6, 0.25, -2.5), (0.25, 0.25, 0.6), rough_conductor(0.3, "Cu")))
    cam = CameraPath("dolly", origin=(0.0, 1.5, 2.0), target=(0.0, 1.2, -6.0), fov_x=60, speed=p["speed"])
    return SceneSpec("light_corridor", objs, cam, params=p)


def glass_shelf(seed: int = 0, **params) -> SceneSpec:
    """Glass-heavy: ``objects`` glass pieces (smooth, rough 0.05-0.3, tinted; spheres and cubes) on a table before
    a striped wall, lit by an area light and a small light that sweeps behind them (``sweep`` units amplitude);
    the camera orbits slowly. Nearly every path is specular."""
    p = _take(params, {"objects": 6, "sweep": 1.2, "orbit": -0.6}, "glass_shelf")
    rng = np.random.default_rng(seed)
    wall = tx.colour_map(tx.stripes(rng, 128, 10), (0.1, 0.1, 0.3), (0.9, 0.9, 0.8))
    objs = _room(walls={"back": textured_diffuse(wall, 1.0), "floor": diffuse((0.4, 0.4, 0.4))}, light=8.0, light_size=0.5)
    objs.append(_box("table", (0.0, 0.3, -0.6), (1.5, 0.3, 0.5), rough_plastic((0.35, 0.25, 0.15), 0.25)))
    n = int(p["objects"])
    for i in range(n):
        x = -1.25 + 2.5 * i / max(n - 1, 1)
        kind = i % 3
        bsdf = (GLASS if kind == 0 else rough_glass(float(rng.uniform(0.05, 0.3))) if kind == 1
                else tinted_glass(tuple(float(c) for c in rng.uniform(0.3, 0.95, 3))))
        rad = float(rng.uniform(0.14, 0.22))
        centre = (x, 0.6 + rad, -0.6 + float(rng.uniform(-0.25, 0.25)))
        if i % 2 == 0:
            objs.append(_sphere(f"glass{i}", centre, rad, bsdf))
        else:
            objs.append(_box(f"glass{i}", centre, rad * 0.85, bsdf, yaw=float(rng.uniform(0, 90))))
    objs.append(_sphere("lamp", (0.0, 1.3, -1.6), 0.06, diffuse((0, 0, 0)), Motion(amplitude=(p["sweep"], 0, 0), period=16),
                        radiance=(300.0, 260.0, 200.0)))
    cam = CameraPath("orbit", origin=(0.0, 1.3, 3.6), target=(0, 0.7, -0.5), fov_x=45, speed=p["orbit"])
    return SceneSpec("glass_shelf", objs, cam, params=p)


def camera_cut(seed: int = 0, **params) -> SceneSpec:
    """A closed textured room: the camera turns fast (``turn`` degrees/frame) and at frame ``cut_at`` cuts to a
    viewpoint on the other side of the room looking back (most surfaces of the cut frame were behind the previous
    camera: off-screen motion, docs/FORMAT.md); the second shot dollies. The cut frames are listed in
    params["cuts"] (sequence.json scene.params)."""
    p = _take(params, {"turn": 6.0, "cut_at": 8, "dolly": 0.05}, "camera_cut")
    rng = np.random.default_rng(seed)
    walls = {w: textured_diffuse(tx.colour_map(tx.pattern(rng, kind, 128), rng.uniform(0.05, 0.3, 3), rng.uniform(0.5, 0.9, 3)), 2.0)
             for w, kind in (("back", "tiles"), ("left", "noise"), ("right", "stripes"), ("floor", "tiles"))}
    objs = _room(walls=walls, size=2.5, light=10.0, light_size=0.6)
    objs.append(_panel("front", (0, 1.25, 2.5), 2.5, 1.25, 180, diffuse((0.6, 0.55, 0.5))))
    objs += [
        _sphere("ball", (0.8, 0.4, -0.6), 0.4, rough_conductor(0.2, "Au"), Motion(velocity=(-0.05, 0, 0))),
        _box("box", (-1.0, 0.45, 0.8), 0.45, diffuse(WHITE), yaw=20, motion=Motion(spin=3.0, pivot=(-1.0, 0, 0.8))),
        _sphere("lamp", (1.5, 1.8, 1.5), 0.05, diffuse((0, 0, 0)), radiance=(200.0, 180.0, 150.0)),
    ]
    k = int(p["cut_at"])
    shots = (CameraPath("pan", origin=(0.3, 1.3, 1.8), target=(-0.6, 1.1, -1.0), fov_x=55, speed=p["turn"]),
             CameraPath("dolly", origin=(-0.4, 1.1, -2.0), target=(0.6, 0.9, 1.8), fov_x=55, speed=p["dolly"]))
    cam = CameraCuts(shots, (0.0, float(k)))
    return SceneSpec("camera_cut", objs, cam, params={**p, "cuts": [k]})


HELDOUT = {"fence": fence, "rolling_ball": rolling_ball, "sky_exterior": sky_exterior, "light_corridor": light_corridor,
           "glass_shelf": glass_shelf, "camera_cut": camera_cut}
FAMILIES.update(HELDOUT)
