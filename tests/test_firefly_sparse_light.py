"""The firefly clamp in a room lit by sparse 1-spp samples (a project render, Mitsuba).

A closed room lit only through a small hole in its ceiling: about a tenth of the 1-spp pixels find light, the rest
are black, like the real-scene split's dining-room (14 %) and classroom (17 %). A lit sample there has no lit
neighbours, so the neighbour bound alone (the third brightest of 24 neighbours: 0) clipped the light itself: every
classical method kept 0.63-0.66 of its output energy. The clamp must leave such a scene as the clamp-off run
(ratio 1e6) has it, and still cut an injected 1e6 firefly there.
"""

from __future__ import annotations

import dataclasses

import pytest
import torch

from rtdenoise.denoise import METHODS, method as method_module
from rtdenoise.denoise.common import firefly
from rtdenoise.denoise.common.color import luminance
from rtdenoise.denoise.runner import Denoiser
from rtdenoise.sequence import Sequence

pytestmark = pytest.mark.usefixtures("one_thread")

# a 4 x 2 x 4 room (x, z in [-2, 2], y in [0, 2]); a 0.16 x 0.16 hole in the ceiling, a small bright panel above it
SCENE = """<scene version="3.0.0">
  <bsdf type="twosided" id="wall"><bsdf type="diffuse"><rgb name="reflectance" value="0.7, 0.7, 0.7"/></bsdf></bsdf>
  <bsdf type="twosided" id="red"><bsdf type="diffuse"><rgb name="reflectance" value="0.7, 0.2, 0.15"/></bsdf></bsdf>
  <sensor type="perspective"><float name="fov" value="75"/>
    <transform name="to_world"><lookat origin="0.3, 1.2, 1.8" target="0, 0.8, -1" up="0, 1, 0"/></transform></sensor>
  {walls}
  <shape type="rectangle"><transform name="to_world"><scale x="0.1" y="0.1"/><rotate x="1" angle="90"/>
    <translate y="2.35" z="-1.35"/></transform><emitter type="area"><rgb name="radiance" value="4000, 3600, 3000"/>
    </emitter></shape>
</scene>
"""
# (scale x, scale y, rotation axis, angle, translation, bsdf): floor, back, front, left, right; the ceiling around
# the hole x in [-0.08, 0.08], z in [-1.43, -1.27]
PANELS = [
    (2, 2, "x", -90, (0, 0, 0), "wall"), (2, 1, "y", 0, (0, 1, -2), "wall"), (2, 1, "y", 180, (0, 1, 2), "wall"),
    (2, 1, "y", 90, (-2, 1, 0), "red"), (2, 1, "y", -90, (2, 1, 0), "wall"),
    (2, 1.635, "x", 90, (0, 2, 0.365), "wall"), (2, 0.285, "x", 90, (0, 2, -1.715), "wall"),
    (0.96, 0.08, "x", 90, (-1.04, 2, -1.35), "wall"), (0.96, 0.08, "x", 90, (1.04, 2, -1.35), "wall"),
]


def panel_xml(sx, sy, axis, angle, t, bsdf) -> str:
    return (f'<shape type="rectangle"><transform name="to_world"><scale x="{sx}" y="{sy}"/>'
            f'<rotate {axis}="1" angle="{angle}"/><translate x="{t[0]}" y="{t[1]}" z="{t[2]}"/></transform>'
            f'<ref id="{bsdf}"/></shape>')


@pytest.fixture(scope="module")
def sparse_room(tmp_path_factory):
    from rtdenoise.data_gen.config import SequenceConfig
    from rtdenoise.data_gen.mitsuba_env import init_mitsuba
    from rtdenoise.data_gen.render import render_jobs

    root = tmp_path_factory.mktemp("sparse_room")
    (root / "scene.xml").write_text(SCENE.replace("{walls}", "\n  ".join(panel_xml(*p) for p in PANELS)))
    init_mitsuba()
    cfg = SequenceConfig(name="room", family="xml", scene_file=str(root / "scene.xml"), frames=6,
                         output_size=(48, 48), reference_spp=4, max_depth=5, seed=1, reshade=True,
                         camera={"from_scene": True, "orbit": 0.5, "dolly": 0.01})
    render_jobs([cfg.job()], root, progress=False)
    seq = Sequence(root / "room")
    return [seq.frame(i) for i in range(len(seq))]


def energy(method, frames, **overrides) -> float:
    params = dataclasses.replace(method_module(method).Params(),
                                 **{k: torch.tensor(v) for k, v in overrides.items()})
    with torch.no_grad():
        outs, _ = Denoiser(method, params)(frames)
    return sum(float(o.mean()) for o in outs)


def test_the_room_is_lit_by_sparse_samples(sparse_room):
    """The premise: most pixels are black at 1 spp and most lit ones have fewer than half of their neighbours lit."""
    lum = luminance(sparse_room[0].color)
    lit = (lum > 0).float()
    assert 0.03 < float(lit.mean()) < 0.25
    share = firefly.neighbour_bound(lum)[1]
    assert float(((share < firefly.SPARSE_LIT).float() * lit).sum() / lit.sum()) > 0.5


@pytest.mark.parametrize("method", METHODS)
def test_sparse_light_is_not_clipped(method, sparse_room):
    """Every method's output energy with the clamp is within 3 % of the clamp-off run."""
    off = energy(method, sparse_room, firefly_ratio=1e6)
    assert abs(energy(method, sparse_room) / off - 1) < 0.03


@pytest.mark.parametrize("method", METHODS)
def test_the_neighbour_bound_alone_clipped_it(method, sparse_room, monkeypatch):
    """The same run without the sparse-neighbourhood bound loses a quarter or more of the energy: the room
    exercises that bound (what the test above guards)."""
    off = energy(method, sparse_room, firefly_ratio=1e6)
    monkeypatch.setattr(firefly, "SPARSE_LIT", 0.0)
    assert energy(method, sparse_room) / off < 0.75


@pytest.mark.parametrize("method", METHODS)
def test_an_injected_firefly_is_still_cut_in_a_sparse_room(method, sparse_room):
    """A 1e6 sample on a black wall pixel every frame: the output's energy rises by less than a fifth, and no output
    pixel comes near 1e6 (clamp off: the firefly alone would carry ~40x the frame's energy)."""
    frames = []
    for f in sparse_room:
        changed = {}
        for name in ("color", "diffuse", "reshade"):
            t = getattr(f, name).clone()
            t[..., 30, 10] = 1e6
            changed[name] = t
        frames.append(dataclasses.replace(f, **changed))
    with torch.no_grad():
        outs, _ = Denoiser(method)(frames)
    assert sum(float(o.mean()) for o in outs) < 1.2 * energy(method, sparse_room)
    assert max(float(o.max()) for o in outs) < 1e3
