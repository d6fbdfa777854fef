"""``random_v2``: the randomised training generator (configs/data/train_random*.yaml), everything drawn from ``seed``.

What one scene holds (probabilities per draw; see ``random_v2`` for every range):
- setting: an open-front room (70 %; walls/floor: bitmap textures, checkers or plain colours; through the open
  front a black, constant or sky background) or an exterior (30 %; textured ground, procedural sky envmap, a
  sun-like small emitter in 70 % of them);
- 3-8 objects: spheres, boxes, thin bars, standing panels; materials diffuse (plain / bitmap albedo), rough plastic
  (plain / bitmap albedo), rough conductor (constant / bitmap roughness), smooth conductor, mirror, smooth and rough
  glass; half of them move (velocity, spin, oscillation);
- lights: a ceiling area light (rooms), 0-4 more: small spheres, tiny very bright spheres (radius ~1 cm, radiance
  up to 2e4), wall panels; some move, some switch on or off mid-clip;
- camera: static, orbit, dolly, pan or a fast turn (4-10 degrees/frame), hand-held shake in 30 %, a hard cut to an
  unrelated second shot in 25 % (params["cuts"] lists the cut frames).

Deterministic: the same seed gives the same scene (numpy Generator seeded with (seed, 2), so ``random`` and
``random_v2`` of one seed are unrelated). The renderer's per-frame seeds (seed * 10000 + t) do the rest.
"""

from __future__ import annotations

import numpy as np

from . import textures as tx
from .animation import ALWAYS_ON, CameraCuts, CameraPath, LightCurve, Motion, rotate, scale, translate
from .scenes import FAMILIES, GLASS, MIRROR, SceneObject, SceneSpec, _box, _room, _sphere, _take, checker, diffuse, rough_conductor, rough_plastic
from .scenes_heldout import conductor, rough_glass, textured_conductor, textured_diffuse, textured_plastic

MATERIALS = ("diffuse", "diffuse_texture", "plastic", "plastic_texture", "conductor", "conductor_texture",
             "smooth_conductor", "mirror", "glass", "rough_glass")
MATERIAL_P = (0.14, 0.16, 0.1, 0.1, 0.1, 0.14, 0.06, 0.04, 0.1, 0.06)
METALS = ("Au", "Ag", "Cu", "Al", "Cr")


class _Draw:
    """The scene's random draws, one Generator."""

    def __init__(self, seed: int):
        self.rng = np.random.default_rng([seed, 2])

    def u(self, lo, hi) -> float:
        return float(self.rng.uniform(lo, hi))

    def rgb(self, lo=0.05, hi=0.9) -> tuple[float, float, float]:
        return tuple(float(x) for x in self.rng.uniform(lo, hi, 3))

    def chance(self, p: float) -> bool:
        return bool(self.rng.random() < p)

    def pick(self, options, p=None):
        return options[int(self.rng.choice(len(options), p=p))]

    def colour_texture(self, size: int) -> np.ndarray:
        kind = self.pick(tx.PATTERNS)
        return tx.colour_map(tx.pattern(self.rng, kind, size), self.rgb(0.02, 0.5), self.rgb(0.3, 0.95))

    def roughness_texture(self, size: int) -> np.ndarray:
        lo = self.u(0.03, 0.3)
        return tx.roughness_to_alpha_map(tx.pattern(self.rng, self.pick(tx.PATTERNS), size), lo, self.u(lo + 0.1, 0.9))

    def material(self) -> tuple[str, dict]:
        kind = self.pick(MATERIALS, MATERIAL_P)
        repeat = float(self.rng.integers(1, 4))
        if kind == "diffuse":
            return kind, diffuse(self.rgb())
        if kind == "diffuse_texture":
            return kind, textured_diffuse(self.colour_texture(64), repeat)
        if kind == "plastic":
            return kind, rough_plastic(self.rgb(), self.u(0.05, 0.6))
        if kind == "plastic_texture":
            return kind, textured_plastic(self.colour_texture(64), self.u(0.05, 0.6), repeat)
        if kind == "conductor":
            return kind, rough_conductor(self.u(0.03, 0.7), self.pick(METALS))
        if kind == "conductor_texture":
            return kind, textured_conductor(self.roughness_texture(64), self.pick(METALS), repeat)
        if kind == "smooth_conductor":
            return kind, conductor(self.pick(METALS))
        if kind == "mirror":
            return kind, MIRROR
        if kind == "glass":
            return kind, GLASS
        return kind, rough_glass(self.u(0.05, 0.4))

    def surface(self) -> dict:
        """A wall or floor: bitmap texture, checker, textured plastic or plain colour."""
        kind = self.pick(("texture", "checker", "plastic_texture", "plain"), (0.45, 0.15, 0.15, 0.25))
        repeat = float(self.rng.integers(1, 5))
        if kind == "texture":
            return textured_diffuse(self.colour_texture(128), repeat)
        if kind == "checker":
            return checker(self.rgb(), self.rgb(), self.u(2, 20))
        if kind == "plastic_texture":
            return textured_plastic(self.colour_texture(128), self.u(0.1, 0.5), repeat)
        return diffuse(self.rgb(0.15, 0.85))

    def motion(self, centre) -> Motion:
        kind = self.pick(("static", "slide", "spin", "oscillate"), (0.5, 0.2, 0.15, 0.15))
        if kind == "slide":
            return Motion(velocity=tuple(float(v) for v in self.rng.uniform(-0.12, 0.12, 3) * (1, 0, 1)),
                          spin=self.u(-6, 6), pivot=centre)
        if kind == "spin":
            axis = tuple(float(v) for v in self.rng.normal(size=3))
            return Motion(spin_axis=axis, spin=self.u(-12, 12), pivot=centre)
        if kind == "oscillate":
            return Motion(amplitude=tuple(float(v) for v in self.rng.uniform(-0.4, 0.4, 3) * (1, 0.5, 1)),
                          period=self.u(6, 20))
        return Motion()

    def light_curve(self, p_switch: float) -> LightCurve:
        if not self.chance(p_switch):
            return ALWAYS_ON
        k = float(self.rng.integers(2, 12))
        return LightCurve(off_from=k) if self.chance(0.5) else LightCurve(on_from=k)


def _object(d: _Draw, i: int, spread: tuple[float, float, float, float]) -> SceneObject:
    x0, x1, z0, z1 = spread
    _, bsdf = d.material()
    shape = d.pick(("sphere", "box", "bar", "panel"), (0.4, 0.3, 0.15, 0.15))
    x, z = d.u(x0, x1), d.u(z0, z1)
    if shape == "sphere":
        r = d.u(0.12, 0.55)
        c = (x, r + (d.u(0, 0.8) if d.chance(0.2) else 0.0), z)
        return _sphere(f"obj{i}", c, r, bsdf, d.motion(c))
    if shape == "box":
        half = tuple(float(v) for v in d.rng.uniform(0.1, 0.5, 3))
        c = (x, half[1], z)
        return _box(f"obj{i}", c, half, bsdf, yaw=d.u(0, 90), motion=d.motion(c))
    if shape == "bar":
        t = d.u(0.008, 0.03)
        half = (t, d.u(0.3, 1.0), t)
        c = (x, half[1], z)
        return _box(f"obj{i}", c, half, bsdf, yaw=d.u(0, 90), motion=d.motion(c))
    hx, hy = d.u(0.2, 0.7), d.u(0.2, 0.7)
    c = (x, hy + d.u(0, 0.5), z)
    place = translate(c) @ rotate((0, 1, 0), d.u(-60, 60)) @ scale((hx, hy, 1))
    return SceneObject(f"obj{i}", "rectangle", place, bsdf, d.motion(c))


def _light(d: _Draw, i: int, box: tuple[float, float, float, float, float, float], p_switch: float, always_on: bool) -> SceneObject:
    x0, x1, y0, y1, z0, z1 = box
    kind = d.pick(("small", "tiny", "panel"), (0.45, 0.3, 0.25))
    c = (d.u(x0, x1), d.u(y0, y1), d.u(z0, z1))
    curve = ALWAYS_ON if always_on else d.light_curve(p_switch)
    tint = np.array(d.rgb(0.5, 1.0))
    moving = d.chance(0.3)
    motion = (Motion(amplitude=tuple(float(v) for v in d.rng.uniform(-0.8, 0.8, 3) * (1, 0.3, 1)), period=d.u(8, 24))
              if moving else Motion())
    if kind == "small":
        return _sphere(f"lamp{i}", c, d.u(0.04, 0.15), diffuse((0, 0, 0)), motion, tuple(float(v) for v in d.u(20, 200) * tint), curve)
    if kind == "tiny":
        r = d.u(0.006, 0.02)
        # power ~ radiance * r^2: keep it in the range of the small lights
        return _sphere(f"lamp{i}", c, r, diffuse((0, 0, 0)), motion, tuple(float(v) for v in d.u(0.3, 2.0) / r**2 * tint), curve)
    half = (d.u(0.1, 0.4), d.u(0.1, 0.4))
    place = translate(c) @ rotate((0, 1, 0), d.u(0, 360)) @ scale((*half, 1))
    return SceneObject(f"lamp{i}", "rectangle", place, diffuse((0, 0, 0)), motion, tuple(float(v) for v in d.u(4, 20) * tint), curve)


def _camera(d: _Draw, origin_box, target_box) -> CameraPath:
    origin = tuple(d.u(lo, hi) for lo, hi in origin_box)
    target = tuple(d.u(lo, hi) for lo, hi in target_box)
    kind = d.pick(("static", "orbit", "dolly", "pan", "fast_turn"), (0.15, 0.3, 0.2, 0.2, 0.15))
    speed = {"static": 0.0, "orbit": d.u(-3, 3), "dolly": d.u(-0.12, 0.12), "pan": d.u(-2, 2),
             "fast_turn": d.u(4, 10) * (1 if d.chance(0.5) else -1)}[kind]
    shake = d.u(0.1, 0.5) if d.chance(0.3) else 0.0
    return CameraPath("pan" if kind == "fast_turn" else kind, origin=origin, target=target, fov_x=d.fov,
                      speed=speed, shake=shake, shake_seed=int(d.rng.integers(0, 1 << 30)))


def random_v2(seed: int = 0, **params) -> SceneSpec:
    """A randomised scene (see the module docstring). Params: ``objects`` [lo, hi] count range, ``lights`` [lo, hi]
    extra lights, ``exterior`` probability of an outdoor scene, ``cut`` probability of a camera cut, ``cut_frames``
    [lo, hi) range of the cut frame (inside the shortest clip), ``switch`` probability that a light switches."""
    p = _take(params, {"objects": [3, 8], "lights": [0, 4], "exterior": 0.3, "cut": 0.25, "cut_frames": [3, 8],
                       "switch": 0.2}, "random_v2")
    d = _Draw(seed)
    d.fov = d.u(35, 70)
    exterior = d.chance(p["exterior"])
    envmap, environment = None, None
    n_lights = int(d.rng.integers(p["lights"][0], p["lights"][1] + 1))
    if exterior:
        ground = d.colour_texture(128)
        objs = [SceneObject("ground", "rectangle", rotate((1, 0, 0), -90) @ scale((30, 30, 1)),
                            textured_diffuse(ground, float(d.rng.integers(6, 20))))]
        sun_u, sun_v = d.u(0, 1), d.u(0.1, 0.42)
        envmap = tx.sky(256, zenith=d.rgb(0.1, 0.5), horizon=d.rgb(0.6, 1.0), ground=d.rgb(0.1, 0.3),
                        sun_u=sun_u, sun_v=sun_v, glow=d.u(1, 6)) * np.float32(d.u(0.3, 1.5))
        if d.chance(0.7):
            sun = d.u(3000, 15000)
            objs.append(_sphere("sun", tuple(tx.sun_direction(sun_u, sun_v) * 150.0), 1.3, diffuse((0, 0, 0)),
                                radiance=(sun, 0.92 * sun, 0.8 * sun)))
        spread = (-2.5, 2.5, -3.0, 1.5)
        light_box = (-2.5, 2.5, 0.3, 2.5, -3.0, 1.5)
        origin_box, target_box = ((-3, 3), (0.6, 2.5), (4, 8)), ((-0.5, 0.5), (0.2, 1.2), (-1.5, 0))
        first_always_on = False
    else:
        s, h = d.u(1.8, 3.0), d.u(2.2, 3.0)
        walls = {w: d.surface() for w in ("floor", "ceiling", "back", "left", "right")}
        ceiling = d.chance(0.85)
        objs = _room(walls=walls, size=s, height=h, light=d.u(6, 16) if ceiling else 0.0, light_size=d.u(0.2, 0.8),
                     light_curve=d.light_curve(p["switch"] * 0.5))
        background = d.pick(("black", "constant", "sky"), (0.5, 0.3, 0.2))
        if background == "constant":
            environment = d.rgb(0.05, 0.6)
        elif background == "sky":
            envmap = tx.sky(128, sun_u=d.u(0, 1), sun_v=d.u(0.1, 0.42)) * np.float32(d.u(0.2, 1.0))
        spread = (-0.7 * s, 0.7 * s, -0.8 * s, 0.4 * s)
        light_box = (-0.8 * s, 0.8 * s, 0.5, h - 0.2, -0.9 * s, 0.5 * s)
        inside = d.chance(0.3)
        origin_box = (((-0.5 * s, 0.5 * s), (0.6, 1.8), (0.2 * s, 0.8 * s)) if inside
                      else ((-0.8, 0.8), (0.6, 1.8), (s + 1.5, s + 3.0)))
        target_box = ((-0.5, 0.5), (0.3, 1.0), (-0.8 * s, 0.0))
        first_always_on = not ceiling
        n_lights = max(n_lights, 0 if ceiling else 1)
    for i in range(int(d.rng.integers(p["objects"][0], p["objects"][1] + 1))):
        objs.append(_object(d, i, spread))
    for i in range(n_lights):
        objs.append(_light(d, i, light_box, p["switch"], always_on=first_always_on and i == 0))
    cam = _camera(d, origin_box, target_box)
    cuts: list[int] = []
    if d.chance(p["cut"]):
        k = int(d.rng.integers(p["cut_frames"][0], p["cut_frames"][1]))
        cam = CameraCuts((cam, _camera(d, origin_box, target_box)), (0.0, float(k)))
        cuts = [k]
    return SceneSpec("random_v2", objs, cam, environment=environment, envmap=envmap,
                     params={**p, "seed": seed, "setting": "exterior" if exterior else "room", "cuts": cuts})


FAMILIES["random_v2"] = random_v2
