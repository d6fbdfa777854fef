"""The real-scene path (Bitterli's scenes in Mitsuba XML) on a small scene written here with the plugin types those
scenes use: the preparation step, materials behind wrapper BSDFs, textured albedo, the camera from the file's own
sensor, and a rendered sequence that validates with motion that reprojects. The real scene files are data and not
in the repository; nothing here needs them."""

from __future__ import annotations

import math

import numpy as np
import pytest
import torch

from rtdenoise.camera import pixel_centres, project
from rtdenoise.data_gen.mitsuba_env import init_mitsuba
from rtdenoise.sequence import Sequence

# two texels: left half red-ish, right half blue-ish (nearest filter, so every albedo pixel is one of the two)
TEXELS = np.array([[[0.8, 0.2, 0.1], [0.1, 0.3, 0.7]]], dtype=np.float32)

# A version-0.5 file as Bitterli distributes them: camelCase names, a film with Mitsuba 0.6 options, twosided
# materials, a bitmap texture, a dielectric, a mask, a blend, area, point and spot lights, an environment map, and a
# mesh and an envmap that are absent (as in public mirrors of the scenes).
SCENE_05 = """<?xml version="1.0" encoding="utf-8"?>
<scene version="0.5.0">
  <integrator type="path"><integer name="maxDepth" value="8"/></integrator>
  <sensor type="perspective">
    <float name="fov" value="60"/>
    <transform name="toWorld"><lookat origin="0, 1.2, 3.5" target="0, 0.4, 0" up="0, 1, 0"/></transform>
    <sampler type="independent"><integer name="sampleCount" value="16"/></sampler>
    <film type="hdrfilm">
      <integer name="width" value="160"/><integer name="height" value="90"/>
      <boolean name="banner" value="false"/><boolean name="high_quality_edges" value="true"/>
      <rfilter type="tent"/>
    </film>
  </sensor>
  <bsdf type="twosided" id="Floor">
    <bsdf type="roughplastic">
      <float name="alpha" value="0.16"/><string name="distribution" value="ggx"/>
      <float name="intIOR" value="1.5"/><float name="extIOR" value="1"/><boolean name="nonlinear" value="true"/>
      <texture name="diffuseReflectance" type="bitmap">
        <string name="filename" value="textures/checker.exr"/><string name="filterType" value="nearest"/>
      </texture>
    </bsdf>
  </bsdf>
  <bsdf type="twosided" id="Chrome">
    <bsdf type="roughconductor">
      <float name="alpha" value="0.09"/><string name="distribution" value="ggx"/>
      <rgb name="eta" value="4.37, 2.92, 1.65"/><rgb name="k" value="5.21, 4.23, 3.75"/>
    </bsdf>
  </bsdf>
  <bsdf type="dielectric" id="Glass"><float name="intIOR" value="1.5"/><float name="extIOR" value="1"/></bsdf>
  <bsdf type="mask" id="Leaf">
    <spectrum name="opacity" value="0.5"/>
    <bsdf type="twosided"><bsdf type="diffuse"><rgb name="reflectance" value="0.2, 0.6, 0.2"/></bsdf></bsdf>
  </bsdf>
  <bsdf type="blendbsdf" id="Varnish">
    <float name="weight" value="0.5"/>
    <bsdf type="diffuse"><rgb name="reflectance" value="0.5, 0.5, 0.5"/></bsdf>
    <bsdf type="roughconductor"><float name="alpha" value="0.25"/><string name="material" value="Al"/></bsdf>
  </bsdf>
  <shape type="rectangle" id="floor">
    <transform name="toWorld"><scale value="2"/><rotate x="1" angle="-90"/></transform>
    <ref id="Floor"/>
  </shape>
  <shape type="sphere" id="chrome_ball">
    <point name="center" x="-0.7" y="0.4" z="0"/><float name="radius" value="0.4"/><ref id="Chrome"/>
  </shape>
  <shape type="sphere" id="glass_ball">
    <point name="center" x="0.7" y="0.4" z="0"/><float name="radius" value="0.4"/><ref id="Glass"/>
  </shape>
  <shape type="cube" id="leaf">
    <transform name="toWorld"><scale value="0.2"/><translate x="0" y="0.2" z="0.8"/></transform>
    <ref id="Leaf"/>
  </shape>
  <shape type="cube" id="varnished">
    <transform name="toWorld"><scale value="0.25"/><translate x="0" y="0.25" z="-0.9"/></transform>
    <ref id="Varnish"/>
  </shape>
  <shape type="obj" id="absent_mesh">
    <string name="filename" value="models/Mesh000.obj"/><ref id="Chrome"/>
  </shape>
  <shape type="rectangle" id="light">
    <transform name="toWorld"><scale value="0.5"/><rotate x="1" angle="90"/><translate x="0" y="2.5" z="0"/></transform>
    <bsdf type="diffuse"><rgb name="reflectance" value="0, 0, 0"/></bsdf>
    <emitter type="area"><rgb name="radiance" value="10, 10, 10"/></emitter>
  </shape>
  <emitter type="point"><point name="position" x="1.5" y="2" z="1.5"/><rgb name="intensity" value="4, 4, 4"/></emitter>
  <emitter type="spot">
    <transform name="toWorld"><lookat origin="-1.5, 2, 1.5" target="0, 0, 0" up="0, 1, 0"/></transform>
    <rgb name="intensity" value="6, 6, 6"/><float name="cutoffAngle" value="30"/>
  </emitter>
  <emitter type="envmap"><string name="filename" value="textures/sky.exr"/><float name="scale" value="0.5"/></emitter>
</scene>
"""


@pytest.fixture(scope="module")
def prepared(tmp_path_factory):
    """(prepared scene.xml, edits): the version-0.5 file above run through prepare_scene."""
    init_mitsuba()
    import mitsuba as mi

    from rtdenoise.data_gen.prepare_scenes import Recipe, prepare_scene

    src = tmp_path_factory.mktemp("src") / "toy"
    (src / "textures").mkdir(parents=True)
    (src / "scene.xml").write_text(SCENE_05)
    mi.Bitmap(TEXELS).write(str(src / "textures" / "checker.exr"))
    dst = tmp_path_factory.mktemp("dst") / "toy"
    edits = prepare_scene(src, dst, Recipe("toy", "test", "CC0", absent_envmaps={"textures/sky.exr": (0.3, 0.4, 0.5)}))
    return dst / "scene.xml", edits


def test_prepare_scenes_lists_every_edit_and_mitsuba_3_loads_the_result(prepared):
    import mitsuba as mi

    path, edits = prepared
    assert edits == [
        "film: dropped 'banner' (unknown to Mitsuba 3)",
        "film: dropped 'high_quality_edges' (unknown to Mitsuba 3)",
        "shape absent_mesh models/Mesh000.obj: dropped (mesh absent)",
        "envmap textures/sky.exr: absent -> constant emitter, radiance (0.3, 0.4, 0.5)",
    ]
    assert (path.parent / "textures" / "checker.exr").is_file()  # what the file names is next to it
    scene = mi.load_file(str(path), optimize=False)
    assert [s.id() for s in scene.shapes()] == ["floor", "chrome_ball", "glass_ball", "leaf", "varnished", "light"]
    assert sorted(str(e).split("[")[0] for e in scene.emitters()) == ["AreaLight", "ConstantBackgroundEmitter", "PointLight", "SpotLight"]


def test_prepare_scenes_refuses_an_absent_file_it_has_no_replacement_for(tmp_path):
    from rtdenoise.data_gen.prepare_scenes import Recipe, prepare_scene

    (tmp_path / "src").mkdir()
    (tmp_path / "src" / "scene.xml").write_text(SCENE_05)  # checker.exr absent, no replacement listed
    with pytest.raises(FileNotFoundError, match="checker.exr"):
        prepare_scene(tmp_path / "src", tmp_path / "dst", Recipe("toy", "test", "CC0", absent_envmaps={"textures/sky.exr": (1, 1, 1)}))


def test_materials_are_read_through_twosided_mask_and_blend(prepared):
    """mi.traverse prefixes a wrapped BSDF's parameters (brdf_0., nested_bsdf., bsdf_1.): read without them, a
    twosided rough conductor had roughness 0 and the dielectric default F0 0.04."""
    import mitsuba as mi

    from rtdenoise.data_gen.gbuffer import material_of

    scene = mi.load_file(str(prepared[0]), optimize=False)
    m = {s.id(): material_of(s.bsdf()) for s in scene.shapes()}
    assert m["chrome_ball"].roughness == pytest.approx(0.3)  # alpha 0.09
    eta, k = np.array([4.37, 2.92, 1.65]), np.array([5.21, 4.23, 3.75])
    np.testing.assert_allclose(m["chrome_ball"].f0, ((eta - 1) ** 2 + k**2) / ((eta + 1) ** 2 + k**2), rtol=1e-5)
    assert not m["chrome_ball"].has_diffuse
    assert m["floor"].roughness == pytest.approx(0.4) and m["floor"].has_diffuse  # twosided roughplastic, alpha 0.16
    np.testing.assert_allclose(m["floor"].f0, 0.04, rtol=1e-5)  # ((1.5 - 1) / (1.5 + 1))^2
    assert m["glass_ball"].transmissive and m["glass_ball"].roughness == 0.0
    # a mask's pass-through (Null) lobe: specular and transmissive as glass is (specular albedo 1), roughness 0
    assert m["leaf"].has_diffuse and m["leaf"].transmissive and m["leaf"].roughness == 0.0
    assert m["varnished"].roughness == pytest.approx(0.5) and m["varnished"].has_diffuse  # the blend's conductor


def test_textured_roughness_is_found_behind_a_twosided(tmp_path):
    """A bitmap alpha on a roughconductor wrapped in twosided: the per-pixel roughness texture is the wrapped one."""
    init_mitsuba()
    import mitsuba as mi

    from rtdenoise.data_gen.gbuffer import material_of

    mi.Bitmap(np.array([[0.04, 0.36]], np.float32)).write(str(tmp_path / "alpha.exr"))
    bsdf = mi.load_dict({"type": "twosided", "bsdf": {"type": "roughconductor", "material": "Au",
                                                      "alpha": {"type": "bitmap", "filename": str(tmp_path / "alpha.exr")}}})
    m = material_of(bsdf)
    assert m.roughness_texture is not None and isinstance(m.roughness_texture, mi.Texture)
    assert m.f0[0] > 0.5  # gold's F0, read through the twosided


def test_camera_from_the_sensor_starts_at_its_view_and_crops_its_frame(prepared):
    from rtdenoise.camera import look_at
    from rtdenoise.data_gen.scenes import XmlScene

    scene = XmlScene(prepared[0])
    path = scene.sensor_path(1.0, orbit=2.0, dolly=0.05)
    np.testing.assert_allclose(path.to_world(0), np.array(look_at([0, 1.2, 3.5], [0, 0.4, 0], [0, 1, 0])), atol=1e-6)
    # a 160x90 sensor with fov_x 60 rendered square: its vertical field, 2 atan(tan 30 deg * 9 / 16)
    assert path.fov_x == pytest.approx(math.degrees(2 * math.atan(math.tan(math.radians(30)) * 90 / 160)), rel=1e-6)
    assert scene.sensor_path(2.0).fov_x == pytest.approx(60.0, rel=1e-6)  # wider than the sensor: its own fov_x
    # the pivot is where the central ray (from (0, 1.2, 3.5) towards (0, 0.4, 0)) first hits: the front face
    # z = -0.65 of the varnished cube behind the target
    view = np.array([0, -0.8, -3.5]) / np.linalg.norm([0, -0.8, -3.5])
    assert path.pivot_distance == pytest.approx((3.5 + 0.65) / -view[2], rel=1e-5)
    pivot = np.array([0, 1.2, 3.5]) + view * path.pivot_distance
    for t in (1, 5):
        m = path.to_world(t)
        # orbit about the vertical through the pivot: the distance to the pivot's vertical axis shrinks only by the dolly
        r = lambda p: np.hypot(p[0] - pivot[0], p[2] - pivot[2])  # noqa: E731
        assert r(m[:3, 3]) == pytest.approx(r(np.array([0, 1.2, 3.5])) * (1 - 0.05 * t), rel=1e-6)
        assert math.degrees(math.atan2(m[0, 3] - pivot[0], m[2, 3] - pivot[2])) == pytest.approx(2.0 * t, rel=1e-6)
        np.testing.assert_allclose(m[:3, :3] @ m[:3, :3].T, np.eye(3), atol=1e-12)


def test_from_scene_camera_rejects_the_options_of_the_other_paths():
    from rtdenoise.data_gen.config import CameraConfig
    from pydantic import ValidationError

    assert CameraConfig(from_scene=True, orbit=0.5, dolly=0.01).from_scene
    with pytest.raises(ValidationError, match="origin"):
        CameraConfig(from_scene=True, origin=(0, 0, 1))
    with pytest.raises(ValidationError, match="from_scene"):
        CameraConfig(path="orbit", orbit=0.5)


@pytest.fixture(scope="module")
def toy_sequence(prepared, tmp_path_factory):
    """3 frames at 48x48 of the prepared scene with an orbit + dolly from its own sensor, through render_jobs."""
    from rtdenoise.data_gen.config import SequenceConfig
    from rtdenoise.data_gen.render import render_jobs

    out = tmp_path_factory.mktemp("real")
    job = SequenceConfig(name="toy", family="xml", scene_file=str(prepared[0]), frames=3, output_size=(48, 48),
                         reference_spp=4, reshade=True, max_depth=6,
                         camera={"from_scene": True, "orbit": 1.0, "dolly": 0.02}).job()
    render_jobs([job], out, progress=False)
    return out / "toy", job.source


@pytest.mark.slow
def test_real_scene_sequence_validates_with_finite_buffers(toy_sequence):
    from rtdenoise.validate import validate_sequence

    folder, _ = toy_sequence
    report = validate_sequence(folder)
    assert report.ok, report.problems
    seq = Sequence(folder)
    assert seq.meta.contents.moving_camera and seq.meta.contents.specular and seq.meta.contents.emission
    for t in range(len(seq)):
        f = seq.frame(t)
        for name in ("color", "albedo", "normal", "motion", "specular_albedo", "roughness"):
            assert torch.isfinite(getattr(f, name)).all(), f"{name} at frame {t}"


def test_an_environment_map_is_what_the_camera_sees_where_rays_escape(tmp_path):
    """A bitmap envmap (a constant image, so its value is known everywhere) as the only light: background pixels'
    colour and emission are its radiance, surfaces lit by it are finite and positive."""
    import mitsuba as mi

    from rtdenoise.data_gen.animation import CameraPath
    from rtdenoise.data_gen.render import render_frame
    from rtdenoise.data_gen.scenes import XmlScene
    from rtdenoise.data_gen.settings import RenderSettings

    init_mitsuba()
    mi.Bitmap(np.full((8, 16, 3), (0.2, 0.4, 0.6), np.float32)).write(str(tmp_path / "sky.exr"))
    (tmp_path / "scene.xml").write_text("""<scene version="3.0.0">
      <shape type="sphere"><float name="radius" value="0.5"/>
        <bsdf type="twosided"><bsdf type="diffuse"><rgb name="reflectance" value="0.5, 0.5, 0.5"/></bsdf></bsdf></shape>
      <emitter type="envmap"><string name="filename" value="sky.exr"/></emitter>
    </scene>""")
    source = XmlScene(tmp_path / "scene.xml", CameraPath("static", origin=(0, 0, 3), target=(0, 0, 0), fov_x=40))
    channels, _ = render_frame(source, 0, RenderSettings(frames=1, output_size=(24, 24), spp=4, reference_spp=0))
    miss = channels["depth"][0] == 0
    assert 0 < miss.mean() < 1
    for name in ("color", "emission"):
        np.testing.assert_allclose(channels[name][:, miss].T, np.broadcast_to([0.2, 0.4, 0.6], (int(miss.sum()), 3)), rtol=1e-3)
    assert np.isfinite(channels["color"]).all() and (channels["color"][:, ~miss].mean(1) > 0.05).all()


@pytest.mark.slow
def test_textured_twosided_albedo_is_the_texture(toy_sequence):
    """The floor (twosided roughplastic over a nearest-filtered 2-texel bitmap) shows exactly the two texel colours."""
    folder, source = toy_sequence
    f = Sequence(folder).frame(0)
    floor = source.object_names().index("floor") + 1
    on_floor = (f.object_id[0, 0] == floor).view(-1)
    albedo = f.albedo[0].double().view(3, -1)[:, on_floor]
    assert on_floor.sum() > 200
    dist = torch.stack([(albedo - torch.from_numpy(TEXELS[0, i]).double()[:, None]).abs().max(0).values for i in range(2)])
    assert (dist.min(0).values < 1e-3).double().mean() > 0.99  # every floor pixel is one texel's colour
    assert (dist.argmin(0) == 0).any() and (dist.argmin(0) == 1).any()  # and both are seen


@pytest.mark.slow
def test_static_geometry_reprojects_with_the_sensor_camera_motion(toy_sequence):
    """Frame t-1's position, looked up bilinearly at pixel + motion, is frame t's position (the scene is static)
    within 1e-3 of the scene size on >= 99% of the pixels of planar shapes (floor, cube faces) seen in both frames.
    Not on the spheres: 14 pixels across, a bilinear blend of their positions is off the surface by the curvature."""
    from test_data_gen_sequences import bilinear, taps  # tests/ is on sys.path (pytest's rootdir conftest)

    folder, source = toy_sequence
    seq = Sequence(folder)
    bbox = source.load(0).bbox()
    size = float(np.linalg.norm(np.array(bbox.max) - np.array(bbox.min)))
    w, h = seq.meta.input_size
    planar = torch.tensor([source.object_names().index(n) + 1.0 for n in ("floor", "leaf", "varnished")], dtype=torch.float64)
    for t in (1, 2):
        cur, prev = seq.frame(t), seq.frame(t - 1)
        assert float(cur.motion.abs().max()) > 0.2
        p = cur.position[0].double().view(3, -1)
        oid = cur.object_id[0, 0].view(-1).double()
        xy = (pixel_centres((w, h), cur.jitter, torch.float64) + cur.motion.double())[0].view(2, -1)
        xy = xy - 0.5 - prev.jitter.double().view(2, 1)
        inside = (xy[0] >= 0) & (xy[0] <= w - 1) & (xy[1] >= 0) & (xy[1] <= h - 1)
        same = (taps(prev.object_id[0], xy)[:, 0] == oid).all(0) & (oid > 0)
        tn = taps(prev.normal[0].double(), xy)
        smooth = (tn * tn[:1]).sum(1).min(0).values > 0.95
        cam = seq.camera(t - 1)
        _, z_prev = project(p.view(1, 3, 1, -1), cam.to_world, cam.fov_x, (w, h))
        z_prev = z_prev.view(-1)
        visible = (bilinear(prev.depth[0], xy)[0] - z_prev).abs() < 0.01 * z_prev.abs()  # not occluded in t-1
        err = (bilinear(prev.position[0], xy) - p).norm(dim=0)
        ok = inside & same & smooth & visible & torch.isin(oid, planar)
        assert ok.sum() > 0.3 * w * h
        assert (err[ok] < 1e-3 * size).double().mean() >= 0.99, f"t={t}: median {err[ok].median():.2e}"
