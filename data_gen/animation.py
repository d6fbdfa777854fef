"""Camera paths and rigid object / light animation, all as functions of the frame time t (t = frame index).

Transforms are 4x4 float64 numpy matrices (column vectors, p' = M p). Camera matrices follow Mitsuba's
``look_at`` convention (+z forward, +x left, +y up), the one sequence.json stores.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from rtdenoise.camera import look_at

CAMERA_PATHS = ("static", "orbit", "dolly", "pan")


def translate(v) -> np.ndarray:
    m = np.eye(4)
    m[:3, 3] = v
    return m


def scale(s) -> np.ndarray:
    return np.diag([*np.broadcast_to(np.asarray(s, dtype=np.float64), (3,)), 1.0])


def rotate(axis, degrees: float) -> np.ndarray:
    """Rotation about ``axis`` by ``degrees`` (right-handed; Rodrigues' formula)."""
    a = np.asarray(axis, dtype=np.float64)
    a = a / np.linalg.norm(a)
    th = math.radians(degrees)
    k = np.array([[0, -a[2], a[1]], [a[2], 0, -a[0]], [-a[1], a[0], 0]])
    m = np.eye(4)
    m[:3, :3] = np.eye(3) + math.sin(th) * k + (1 - math.cos(th)) * (k @ k)
    return m


@dataclass(frozen=True)
class CameraPath:
    """A camera over time.

    ``kind``: static; orbit (origin circles the target about ``up``, ``speed`` degrees per frame); dolly (moves
    along the view direction, ``speed`` units per frame, the target moves with it); pan (turns about ``up`` at the
    origin, ``speed`` degrees per frame). ``shake`` adds hand-held jitter on top of any of them: a smooth
    rotation of up to ``shake`` degrees (three sinusoids per axis with random phases from ``shake_seed``).
    """

    kind: str = "static"
    origin: tuple[float, float, float] = (0.0, 1.0, 4.0)
    target: tuple[float, float, float] = (0.0, 1.0, 0.0)
    up: tuple[float, float, float] = (0.0, 1.0, 0.0)
    fov_x: float = 45.0
    speed: float = 0.0
    shake: float = 0.0
    shake_seed: int = 0
    near: float = 0.01
    far: float = 1000.0

    def __post_init__(self):
        if self.kind not in CAMERA_PATHS:
            raise ValueError(f"camera path {self.kind!r} is not one of {CAMERA_PATHS}")

    def to_world(self, t: float) -> np.ndarray:
        o, tg, up = (np.asarray(v, dtype=np.float64) for v in (self.origin, self.target, self.up))
        if self.kind == "orbit":
            o = tg + (rotate(up, self.speed * t) @ np.append(o - tg, 0.0))[:3]
        elif self.kind == "dolly":
            d = (tg - o) / np.linalg.norm(tg - o)
            o, tg = o + d * self.speed * t, tg + d * self.speed * t
        elif self.kind == "pan":
            tg = o + (rotate(up, self.speed * t) @ np.append(tg - o, 0.0))[:3]
        m = np.array(look_at(o.tolist(), tg.tolist(), up.tolist()), dtype=np.float64)
        if self.shake > 0:
            m = m @ self._shake(t)
        return m

    def _shake(self, t: float) -> np.ndarray:
        rng = np.random.default_rng(self.shake_seed)
        phases = rng.uniform(0, 2 * math.pi, size=(3, 3))
        freqs = np.array([0.11, 0.23, 0.37])  # cycles per frame: slow drift plus a faster tremor
        angles = [self.shake * float(np.mean(np.sin(2 * math.pi * freqs * t + phases[i]))) for i in range(3)]
        # rotations in camera space: yaw about y, pitch about x, a smaller roll about z
        return rotate((0, 1, 0), angles[0]) @ rotate((1, 0, 0), angles[1]) @ rotate((0, 0, 1), 0.3 * angles[2])

    def moves(self, frames: int) -> bool:
        m0 = self.to_world(0)
        return any(not np.array_equal(m0, self.to_world(t)) for t in range(1, frames))


@dataclass(frozen=True)
class CameraCuts:
    """Shots joined by hard cuts: shot k runs from frame ``starts[k]`` on, evaluated at its own time t - starts[k].

    At a cut the previous frame's camera belongs to another shot, unrelated to this one; motion vectors stay
    defined as everywhere (docs/FORMAT.md): the surface point projected with the previous camera. One field of
    view for all shots (the renderer reads one ``fov_x`` per sequence); ``near`` / ``far`` of the first shot.
    """

    shots: tuple[CameraPath, ...]
    starts: tuple[float, ...]  # starts[0] == 0, increasing

    def __post_init__(self):
        if len(self.shots) != len(self.starts) or not self.shots or self.starts[0] != 0 or list(self.starts) != sorted(set(self.starts)):
            raise ValueError(f"camera cuts: {len(self.shots)} shots need as many increasing starts from 0, got {self.starts}")

    @property
    def kind(self) -> str:
        return "cuts"

    @property
    def fov_x(self) -> float:
        return self.shots[0].fov_x

    @property
    def near(self) -> float:
        return self.shots[0].near

    @property
    def far(self) -> float:
        return self.shots[0].far

    def shot(self, t: float) -> int:
        return max(k for k, s in enumerate(self.starts) if s <= t)

    def to_world(self, t: float) -> np.ndarray:
        k = self.shot(t)
        return self.shots[k].to_world(t - self.starts[k])

    def cuts(self, frames: int) -> list[int]:
        """The frames whose previous frame belongs to another shot."""
        return [int(s) for s in self.starts[1:] if s < frames]

    def moves(self, frames: int) -> bool:
        m0 = self.to_world(0)
        return any(not np.array_equal(m0, self.to_world(t)) for t in range(1, frames))


@dataclass(frozen=True)
class SensorPath:
    """A camera that starts at a scene's own sensor (``start``: its to_world, row-major 4x4) and moves.

    At frame t the sensor is rotated by ``orbit`` * t degrees about the world ``up`` axis through the pivot (the
    point ``pivot_distance`` ahead of the start along its view, where the central ray hits), then moved along its
    rotated view direction by ``dolly`` * pivot_distance * t (towards the pivot when > 0). Being a rigid motion of
    the start matrix, it keeps the sensor's pitch and roll, and frame 0 is the scene's own view.
    """

    start: tuple[tuple[float, ...], ...]
    fov_x: float
    pivot_distance: float
    orbit: float = 0.0  # degrees per frame
    dolly: float = 0.0  # fraction of pivot_distance per frame
    up: tuple[float, float, float] = (0.0, 1.0, 0.0)
    near: float = 0.01
    far: float = 1000.0

    def to_world(self, t: float) -> np.ndarray:
        m0 = np.array(self.start, dtype=np.float64)
        pivot = m0[:3, 3] + m0[:3, 2] * self.pivot_distance
        m = translate(pivot) @ rotate(self.up, self.orbit * t) @ translate(-pivot) @ m0
        m[:3, 3] += m[:3, 2] * self.dolly * self.pivot_distance * t
        return m

    def moves(self, frames: int) -> bool:
        return frames > 1 and (self.orbit != 0 or self.dolly != 0)


def orthonormal_camera(m: np.ndarray) -> np.ndarray:
    """A sensor to_world with its scale removed: z (view) kept, y made orthogonal to it, x = y cross z (Mitsuba's
    look_at handedness: +x to the viewer's left)."""
    m = np.asarray(m, dtype=np.float64)
    z = m[:3, 2] / np.linalg.norm(m[:3, 2])
    y = m[:3, 1] - z * (m[:3, 1] @ z)
    y = y / np.linalg.norm(y)
    out = np.eye(4)
    out[:3, 0], out[:3, 1], out[:3, 2], out[:3, 3] = np.cross(y, z), y, z, m[:3, 3]
    return out


@dataclass(frozen=True)
class Motion:
    """Rigid animation applied on top of an object's placement: M(t) = A(t) @ placement.

    A(t) = translate(velocity t + amplitude sin(2 pi t / period)) @ (rotation about ``pivot`` by spin t).
    """

    velocity: tuple[float, float, float] = (0.0, 0.0, 0.0)  # units per frame
    spin_axis: tuple[float, float, float] = (0.0, 1.0, 0.0)
    spin: float = 0.0  # degrees per frame about spin_axis through pivot
    pivot: tuple[float, float, float] = (0.0, 0.0, 0.0)
    amplitude: tuple[float, float, float] = (0.0, 0.0, 0.0)  # oscillation, units
    period: float = 8.0  # frames

    def matrix(self, t: float) -> np.ndarray:
        offset = np.asarray(self.velocity) * t + np.asarray(self.amplitude) * math.sin(2 * math.pi * t / self.period)
        spin = translate(self.pivot) @ rotate(self.spin_axis, self.spin * t) @ translate(-np.asarray(self.pivot))
        return translate(offset) @ spin

    @property
    def static(self) -> bool:
        return not any(self.velocity) and self.spin == 0 and not any(self.amplitude)


@dataclass(frozen=True)
class LightCurve:
    """Emitted-radiance scale over time: on during [on_from, off_from) (frames), ``1`` elsewhere when always on."""

    on_from: float = -math.inf
    off_from: float = math.inf

    def scale(self, t: float) -> float:
        return 1.0 if self.on_from <= t < self.off_from else 0.0

    def changes(self, frames: int) -> bool:
        return len({self.scale(t) for t in range(frames)}) > 1


ALWAYS_ON = LightCurve()
