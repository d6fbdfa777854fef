"""`rtdenoise bench` on a tiny real sequence: every method of the smoke config lands in results.json with finite
metrics and timings, side by side."""

from __future__ import annotations

import csv
import json
import math

import pytest

from rtdenoise.app.bench import bench, load_bench_config

ROOT = __import__("pathlib").Path(__file__).resolve().parents[1]


@pytest.mark.slow
def test_tiny_bench_holds_every_method_with_finite_numbers(tmp_path, conformance_dir):
    cfg = load_bench_config(ROOT / "configs/bench/smoke.yaml", [
        f"sequences=[{conformance_dir / 'room_x1'}]", "renders=[]", "memory=true", "frame_pngs=false"])
    cfg.methods.append(cfg.methods[0].model_copy(update={"name": "svgf-tuned", "method": "svgf",
                                                          "params": ROOT / "configs/tuned/svgf.yaml"}))
    doc = bench(cfg, tmp_path)
    got = json.loads((tmp_path / "results.json").read_text())["sequences"]["room_x1"]["methods"]
    assert set(got) == {m.name for m in cfg.methods}  # neural included: the committed default serves every scale
    for name, r in got.items():
        for k in ("psnr", "ssim", "relmse", "flip", "temporal"):
            assert math.isfinite(r["mean"][k]), (name, k)
        assert r["ms_per_frame_median"] > 0 and len(r["ms_per_frame"]) == 4
        assert r["peak_mib"] is not None and r["peak_mib"] >= 0
    assert got["neural"]["macs_per_px"] == pytest.approx(19874, rel=0.01)  # the committed affinity network at 1x
    assert got["svgf"]["mean"]["psnr"] > got["noisy"]["mean"]["psnr"] + 5
    assert "taa" in got["svgf+taa"]["desc"] and "taa" not in got["svgf"]["desc"]
    assert got["svgf+taa"]["per_frame"][0]["psnr"] == pytest.approx(got["svgf"]["per_frame"][0]["psnr"])  # no history yet
    rows = list(csv.DictReader(open(tmp_path / "results.csv")))
    assert len(rows) == len(cfg.methods)
    assert (tmp_path / "pareto.png").stat().st_size > 10_000 and (tmp_path / "tables.md").exists()
    assert doc["machine"]["threads"] == cfg.threads
    assert {n["method"] for n in doc["scene_needs"]} == {"svgf", "relax"}  # the room needs every path: no saving


def test_bench_pairs_each_method_with_its_full_pipeline_on_a_diffuse_scene(tmp_path, render_sequence):
    """A real diffuse-only render: ReLAX run normally reads no specular inputs (its specular path is skipped),
    its full-pipeline twin reads and runs them; both land in the scene-needs table with their timings."""
    seq = render_sequence("diffuse_box", frames=3, output_size=(32, 32))
    assert json.loads((seq / "sequence.json").read_text())["contents"]["specular"] is False
    cfg = load_bench_config(ROOT / "configs/bench/smoke.yaml", [
        f"sequences=[{seq}]", "renders=[]", "memory=false", "flip=false", "frame_pngs=false", "live_levels=[]"])
    cfg.methods = [m for m in cfg.methods if m.method in ("svgf", "relax")]
    doc = bench(cfg, tmp_path)
    got = doc["sequences"][seq.name]["methods"]
    needs = {n["method"]: n for n in doc["scene_needs"]}
    assert set(needs) == {"svgf", "relax"}
    assert all(n["ms_needed"] > 0 and n["ms_full"] > 0 and math.isfinite(n["saving"]) for n in needs.values())
    assert not {"specular", "specular_hitdist"} & set(got["relax"]["desc"]["channels_read"])
    assert {"specular", "specular_hitdist"} <= set(got["relax-full"]["desc"]["channels_read"])
    # the skipped path carried nothing: the specular signal of a diffuse scene is zero
    assert abs(needs["relax"]["psnr_needed"] - needs["relax"]["psnr_full"]) < 0.05
    assert "what modelling only the scene's needs saves" in (tmp_path / "tables.md").read_text()


def test_a_bench_without_methods_is_refused_naming_the_key():
    from rtdenoise.errors import ConfigError

    with pytest.raises(ConfigError, match="methods"):
        load_bench_config(ROOT / "configs/bench/smoke.yaml", ["methods=[]"])


def test_a_network_method_takes_overrides_of_its_runtime_settings_only(conformance_dir):
    """methods.overrides on the network: a runtime setting (models/config.py RUNTIME_SETTINGS) is checked at load
    and reaches the model it runs; a weight-shaping key is refused, at load and at run."""
    from rtdenoise.app.bench import MethodSpec, method_problems
    from rtdenoise.app.methods import run_method
    from rtdenoise.errors import ConfigError
    from rtdenoise.sequence import Sequence

    ok = MethodSpec(name="a", method="neural", overrides={"emission_surface_motion": 1e9})
    bad = MethodSpec(name="b", method="neural", overrides={"width": 8})
    assert method_problems(0, ok) == []
    (problem,) = method_problems(1, bad)
    assert "methods.1(b).overrides: width" in problem and "emission_hold_clamp" in problem
    seq = Sequence(conformance_dir / "room_x1")
    frames, desc = run_method("neural", seq, overrides={"emission_surface_motion": 1e9})
    assert desc["model_config"]["emission_surface_motion"] == 1e9
    assert len([f for f in frames]) == seq.meta.frames
    with pytest.raises(ConfigError, match="overrides width"):
        run_method("neural", seq, overrides={"width": 8})
