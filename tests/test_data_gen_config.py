"""The render config and CLI: strict keys with errors that name them, sizes from scales, user XML scenes."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from rtdenoise.errors import ConfigError

REPO = Path(__file__).resolve().parents[1]


def write(tmp_path: Path, text: str) -> Path:
    p = tmp_path / "cfg.yaml"
    p.write_text(text)
    return p


def test_unknown_key_is_an_error_that_names_the_key_and_sequence(tmp_path):
    from rtdenoise.data_gen.config import load_config

    cfg = write(tmp_path, "sequences:\n  - {name: s, family: smoke, frames: 2, output_size: [8, 8], spp_count: 4}\n")
    with pytest.raises(ConfigError, match=r"sequences\.0\(s\)\.spp_count"):
        load_config(cfg)


def test_scale_outside_the_format_list_is_rejected(tmp_path):
    from rtdenoise.data_gen.config import load_config

    cfg = write(tmp_path, "sequences:\n  - {name: s, family: smoke, frames: 2, output_size: [8, 8], scale: 2.5}\n")
    with pytest.raises(ConfigError, match=r"scale.*2.5"):
        load_config(cfg)


def test_unknown_family_parameter_names_the_parameter(tmp_path):
    from rtdenoise.data_gen.config import load_config

    cfg = write(tmp_path, "sequences:\n  - {name: s, family: glossy_gallery, frames: 2, output_size: [8, 8], params: {shininess: 3}}\n")
    with pytest.raises(ConfigError, match="shininess"):
        load_config(cfg).sequences[0].job()


@pytest.mark.parametrize("scale,expected", [(1.0, (64, 48)), (1.3, (49, 37)), (1.5, (43, 32)), (1.7, (38, 28)), (2.0, (32, 24)), (3.0, (21, 16))])
def test_input_size_is_output_size_over_scale_rounded(scale, expected):
    from rtdenoise.data_gen.settings import RenderSettings

    assert RenderSettings(frames=1, output_size=(64, 48), scale=scale).input_size == expected


def test_every_shipped_config_loads():
    from rtdenoise.data_gen.config import load_config
    from rtdenoise.errors import ConfigError

    paths = sorted((REPO / "configs" / "data").glob("*.yaml"))
    assert {p.stem for p in paths} >= {"smoke", "train", "val", "diffuse_box", "glossy_gallery", "mirror_glass",
                                       "small_lights", "disocclusion", "light_switch"}
    for p in paths:
        try:
            cfg = load_config(p)
        except ConfigError as e:  # a real-scene config without its scene files (data, docs/DATA.md): named
            assert "no such file" in str(e) and "data/scenes/" in str(e), e
            continue
        for s in cfg.sequences:
            if s.family == "xml" and not (REPO / s.scene_file).is_file():
                continue  # a real scene (docs/DATA.md): data, not in the repository; its config entry parsed above
            s.job()  # builds the scene: family params are checked here


def test_train_and_val_use_different_seeds():
    from rtdenoise.data_gen.config import load_config

    train = {(s.family, s.seed) for s in load_config(REPO / "configs/data/train.yaml").sequences}
    val = {(s.family, s.seed) for s in load_config(REPO / "configs/data/val.yaml").sequences}
    assert train and val and not train & val


def test_rtdenoise_help_does_not_import_mitsuba():
    code = "import sys; from rtdenoise.app.cli import build_parser; build_parser(); print('mitsuba' in sys.modules)"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout.strip()
    assert out == "False"


XML = """<scene version="3.0.0">
  <shape type="rectangle" id="floor">
    <transform name="to_world"><rotate x="1" angle="-90"/><scale value="3"/></transform>
    <bsdf type="diffuse"><rgb name="reflectance" value="0.6, 0.6, 0.6"/></bsdf>
  </shape>
  <shape type="sphere" id="ball">
    <point name="center" x="0" y="0.5" z="0"/><float name="radius" value="0.5"/>
    <bsdf type="roughconductor"><float name="alpha" value="0.09"/></bsdf>
  </shape>
  <emitter type="constant"><rgb name="radiance" value="1.0"/></emitter>
</scene>
"""


@pytest.mark.slow
def test_user_xml_scene_renders_with_the_config_camera_path(tmp_path):
    scene = tmp_path / "scene.xml"
    scene.write_text(XML)
    cfg = write(tmp_path, """
sequences:
  - name: user
    family: smoke          # replaced by --scene
    frames: 2
    output_size: [24, 24]
    reference_spp: 4
    camera: {path: orbit, origin: [0, 1.5, 3], target: [0, 0.4, 0], speed: 5, fov_x: 50}
""")
    out = tmp_path / "out"
    r = subprocess.run([sys.executable, "-m", "rtdenoise.app.cli", "render", str(cfg), "--out", str(out), "--scene", str(scene),
                        "--no-progress"], capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stdout + r.stderr
    from rtdenoise.sequence import Sequence

    seq = Sequence(out / "user")
    assert seq.meta.scene["family"] == "xml" and seq.meta.scene["objects"] == ["floor", "ball"]
    assert seq.meta.contents.moving_camera and not seq.meta.contents.moving_objects and seq.meta.contents.specular
    f = seq.frame(1)
    assert set(np.unique(f.object_id.numpy())) == {0.0, 1.0, 2.0}
    ball = f.object_id[0, 0] == 2
    assert float(f.roughness[0, 0][ball].mean()) == pytest.approx(0.3, abs=1e-6)  # alpha 0.09 -> linear 0.3
    assert float(f.motion.abs().max()) > 0.5  # the orbit moves the image
