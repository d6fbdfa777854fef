"""Every denoising method behind one interface, and the ``rtdenoise denoise`` command.

A method yields, per frame, (index, output (1, 3, Ho, Wo) at output_size, milliseconds). Families:
- classical (``rtdenoise.denoise``): bilateral, svgf, asvgf, relax (``--params FILE.yaml``);
- ``neural`` (``rtdenoise.models``): a trained checkpoint (``--model FILE.pt``, default: the committed affinity
  network, ``affinity.pt``, which serves every scale; the U-Net/KPN checkpoints are ``unet_x1.pt``, ``unet_x2.pt``);
- ``onnx``: an exported model run by onnxruntime (``--model FILE.onnx``), carrying its state between frames;
- ``oidn-fast|balanced|high``: Intel Open Image Denoise (+ bicubic when upscaling);
- ``noisy``: the input itself (bicubic when upscaling), the floor every method must beat.
A model path that does not exist but names a shipped checkpoint (``affinity_x1.onnx``) is read from the package
data (:mod:`rtdenoise.app.resources`).
"""

from __future__ import annotations

import argparse
import logging
import platform
import statistics
import time
from pathlib import Path
from typing import Iterator

import torch
import torch.nn.functional as F
from tqdm import tqdm

from rtdenoise.denoise import METHODS as CLASSICAL
from rtdenoise.errors import ConfigError
from rtdenoise.atomic import StagedFolder
from rtdenoise.output import OutputWriter
from rtdenoise.sequence import Sequence

from .resources import CHECKPOINTS, shipped_model

log = logging.getLogger("rtdenoise.app.methods")
OIDN = ("oidn-fast", "oidn-balanced", "oidn-high")
METHODS = ("noisy",) + CLASSICAL + ("neural", "onnx") + OIDN


DEFAULT_MODEL = "affinity.pt"  # the affinity filter network: one model for every scale (docs/MODELS.md)


def default_model_path(scale: float) -> Path:
    """The committed network ``--method neural`` runs without ``--model``: the affinity network at every scale; a
    ``default_x{scale}.pt`` put beside it (a model of one scale) takes precedence at that scale."""
    own = CHECKPOINTS / f"default_x{scale:g}.pt"
    return own if own.exists() else CHECKPOINTS / DEFAULT_MODEL


def available_default_scales() -> list[str]:
    if (CHECKPOINTS / DEFAULT_MODEL).exists():
        return ["every scale"]
    return sorted(p.stem.removeprefix("default_x") for p in CHECKPOINTS.glob("default_x*.pt"))


def _timed(frames, fn) -> Iterator[tuple[int, torch.Tensor, float]]:
    for f in frames:
        t = time.perf_counter()
        out = fn(f)
        yield f.index, out, (time.perf_counter() - t) * 1e3


def _bicubic(x: torch.Tensor, size: tuple[int, int]) -> torch.Tensor:
    if (x.shape[-1], x.shape[-2]) == tuple(size):
        return x
    return F.interpolate(x, size=(size[1], size[0]), mode="bicubic", align_corners=False).clamp_min(0)


def with_taa(frames: Iterator[tuple[int, torch.Tensor, float]], seq: Sequence
             ) -> Iterator[tuple[int, torch.Tensor, float]]:
    """A method's (index, output, ms) stream followed by TAA, driven by the sequence's motion vectors."""
    from rtdenoise.denoise import taa

    p, state = taa.Params(), None
    motions = seq.frames(channels=["motion"]) if seq.has("motion") else None
    for i, out, ms in frames:
        motion = next(motions).motion if motions is not None else None
        t = time.perf_counter()
        with torch.no_grad():
            out, state = taa.step(out, motion, state, p)
        yield i, out, ms + (time.perf_counter() - t) * 1e3


def runtime_overrides(cfg, overrides: dict, where: str):
    """``cfg`` (a trained model's config) with ``overrides`` of its runtime settings (models/config.py
    ``RUNTIME_SETTINGS``, the ones no weight depends on); any other key is refused, naming it."""
    from rtdenoise.models.config import RUNTIME_SETTINGS

    bad = sorted(set(overrides) - set(RUNTIME_SETTINGS)) if hasattr(cfg, "emission_hold_clamp") else sorted(overrides)
    if bad:
        raise ConfigError(f"{where}: overrides {', '.join(bad)}: a trained model takes overrides of its runtime "
                          f"settings only ({', '.join(RUNTIME_SETTINGS)}; the affinity network)")
    return type(cfg).model_validate({**cfg.model_dump(), **overrides})


def run_method(method: str, seq: Sequence, params: str | Path | None = None, model: str | Path | None = None,
               overrides: dict | None = None, full_pipeline: bool = False, taa: bool = False,
               compile_step: bool = False) -> tuple[Iterator[tuple[int, torch.Tensor, float]], dict]:
    """Start ``method`` on ``seq``; returns (iterator of (index, output, ms), description for run.json).

    ``taa``: follow every output with the engine's temporal anti-aliasing pass (:mod:`rtdenoise.denoise.taa`,
    Falcor's defaults); its time is added to each frame's ms.

    ``overrides``: classical parameter values replacing those of ``params`` (e.g. {"adaptive_levels": False});
    neural: runtime settings of the model's config (:func:`runtime_overrides`).
    ``full_pipeline``: classical methods ignore the sequence's ``contents`` and run every path (specular,
    emission) as if the scene had it: the cost that modelling only what the scene needs avoids.
    ``compile_step``: classical methods run their step torch.compile'd (:func:`rtdenoise.denoise.runner.compiled_step`);
    the per-frame ms exclude compilation, whose seconds the description holds as ``compile_s`` once the frames
    have been consumed.
    """
    if taa:
        frames, desc = run_method(method, seq, params, model, overrides, full_pipeline, compile_step=compile_step)
        return with_taa(frames, seq), {**desc, "taa": "falcor defaults (rtdenoise.denoise.taa)"}
    size = tuple(seq.meta.output_size)
    if method == "noisy":
        def clean(f):
            return _bicubic(torch.nan_to_num(f.color, nan=0.0, posinf=0.0, neginf=0.0).clamp_min(0), size)

        return _timed(seq.frames(channels=["color"]), clean), {"upsample": "bicubic"}
    if method in CLASSICAL:
        from rtdenoise.denoise.runner import Denoiser, load_params

        p = load_params(method, params)
        if overrides:
            p = type(p).from_dict({**p.to_dict(), **overrides}, where=f"{method} overrides")
        den = Denoiser(method, p, compile=compile_step)
        desc = {"params": p.to_dict(), "params_file": str(params) if params else None,
                "channels_read": den.channels(seq, full_pipeline), "full_pipeline": full_pipeline,
                "compiled": compile_step}

        def frames():
            yield from den.run_sequence(seq, full_pipeline=full_pipeline)
            if compile_step:
                desc["compile_s"] = den.compile_s

        return frames(), desc
    if method == "onnx":
        import numpy as np

        from rtdenoise.export.runtime import OnnxStep

        if model is None:
            raise ConfigError("method onnx needs --model FILE.onnx")
        model = shipped_model(model)
        if not model.exists():
            raise FileNotFoundError(f"{model}: no such ONNX file")
        sess = OnnxStep(model)
        if sess.kind == "filter" and sess.scale != 1 and abs(sess.scale - seq.meta.scale) > 1e-6:
            raise ValueError(f"{model}: a filter graph exported with --scale {sess.scale:g}, sequence {seq.path} has "
                             f"scale {seq.meta.scale:g} (export with --scale 1 to upscale after the graph)")
        if sess.kind == "filter":
            from rtdenoise.denoise.common.upsample import to_output_size

            names = [n for n in sess.frame_inputs if n in seq.channels]

            def filter_step(f):
                arrays = {n: getattr(f, n).numpy() for n in names}
                arrays["camera_to_world"] = f.camera.to_world.numpy()
                arrays["fov_x"] = f.camera.fov_x.numpy()
                arrays["frame_index"] = np.array([f.index], np.int64)  # ReLAX's prepass rotation (others ignore it)
                y = torch.from_numpy(np.asarray(sess.step(arrays, f.jitter.numpy(), size), dtype=np.float32))
                return to_output_size(y, size, f.jitter)  # a --scale 1 graph outputs at input size: upscale it

            return _timed(seq.frames(channels=names, finite_gbuffers=False), filter_step), {
                "model": str(model), "runtime": "onnxruntime", "onnx_metadata": sess.meta}
        if abs(sess.scale - seq.meta.scale) > 1e-6:
            raise ValueError(f"{model}: exported for scale {sess.scale:g}, sequence {seq.path} has scale {seq.meta.scale:g}")

        def onnx_step(f):
            y = sess.step({n: getattr(f, n).numpy() for n in sess.frame_inputs}, f.jitter.numpy(), size)
            return torch.from_numpy(np.asarray(y, dtype=np.float32))

        return _timed(seq.frames(channels=sess.frame_inputs), onnx_step), {"model": str(model), "runtime": "onnxruntime",
                                                                          "onnx_metadata": sess.meta}
    if method == "neural":
        from rtdenoise.models.infer import load_model, sequence_channels

        path = shipped_model(model) if model else default_model_path(seq.meta.scale)
        if model and not path.exists():
            raise FileNotFoundError(f"{model}: no such model file (nor a shipped checkpoint of that name in "
                                    f"{CHECKPOINTS}: {', '.join(sorted(p.name for p in CHECKPOINTS.glob('*.pt')))})")
        if not path.exists():
            have = available_default_scales()
            raise FileNotFoundError(f"{path}: no model for scale {seq.meta.scale:g}; committed defaults exist for "
                                    f"scales {have or 'none yet'} (train one: docs/MODELS.md)")
        net = load_model(path)
        if overrides:
            net.cfg = runtime_overrides(net.cfg, overrides, str(path))
        state = {"s": None}

        @torch.no_grad()
        def step(f):
            out, state["s"] = net(f, state["s"], size)
            return out

        channels = sequence_channels(net.cfg, seq)
        return _timed(seq.frames(channels=channels), step), {"model": str(path), "model_config": net.cfg.model_dump()}
    if method in OIDN:
        from rtdenoise.models.oidn import CHANNELS, oidn_denoise

        quality = method.split("-", 1)[1]
        return _timed(seq.frames(channels=CHANNELS), lambda f: oidn_denoise(f, quality, size)), {"quality": quality, "upsample": "bicubic"}
    raise KeyError(f"unknown method {method!r}; choose from {', '.join(METHODS)}")


def denoise_sequence(method: str, seq_dir: Path, out_dir: Path, params=None, model=None, preview=False,
                     taa: bool = False, overwrite: bool = False, compile_step: bool = False) -> dict:
    """Denoise every frame of ``seq_dir`` into ``out_dir``: frames and ``run.json`` are written to
    ``out_dir.partial`` and moved into place when the last frame is done, so ``out_dir`` is either the previous
    folder or this run's whole output. A non-empty ``out_dir`` is refused unless ``overwrite``."""
    staged = StagedFolder(out_dir, overwrite, what=f"{method} output")
    staged.check()  # before the model loads: a refused folder costs nothing
    seq = Sequence(seq_dir)
    frames, desc = run_method(method, seq, params, model, taa=taa, compile_step=compile_step)
    with staged as work:
        writer = OutputWriter(work, preview=preview)
        times = []
        for i, out, ms in tqdm(frames, total=len(seq), desc=f"denoise {method}", unit="frame", leave=False):
            writer.write(i, out)
            times.append(ms)
        run = {"method": method, **desc, "sequence": str(seq.path), "frames": len(times),
               "input_size": list(seq.meta.input_size), "output_size": list(seq.meta.output_size),
               "timings": {"ms_per_frame": times, "ms_per_frame_median": statistics.median(times),
                           "threads": torch.get_num_threads(), "device": "cpu", "machine": platform.processor()}}
        writer.finish(run)
    return run


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("sequence", type=Path, metavar="SEQ", help="format-v1 sequence folder")
    p.add_argument("--method", default=None, choices=METHODS, help="denoiser (default: neural when --model is given)")
    p.add_argument("--params", type=Path, help="classical methods: params YAML (e.g. written by `rtdenoise tune`)")
    p.add_argument("--model", type=Path, help="neural: checkpoint .pt (default: committed model for the scale)")
    p.add_argument("--out", type=Path, required=True, help="output folder: NNNN.exr, run.json (written as "
                   "OUT.partial, moved to OUT when complete)")
    p.add_argument("--overwrite", action="store_true", help="replace an --out folder that holds files (without it "
                   "such a folder is refused)")
    p.add_argument("--preview", action="store_true", help="also write tonemapped PNG previews")
    p.add_argument("--taa", action="store_true", help="follow the denoiser with temporal anti-aliasing (Falcor's "
                   "TAA pass, as an engine runs it; docs/DENOISERS.md)")
    p.add_argument("--threads", type=int, default=0, help="torch CPU threads (0: torch's default)")
    p.add_argument("--compile", action="store_true", help="classical methods: run the step torch.compile'd "
                   "(CPU: SVGF and A-SVGF about 2x faster per frame at 720p after 4-5 min of compilation, "
                   "measured 2026-12-18; cached on disk by Inductor; run.json's compile_s; docs/ENGINE.md)")


def run(args: argparse.Namespace) -> int:
    if args.threads:
        torch.set_num_threads(args.threads)
    method = args.method or (("onnx" if args.model.suffix == ".onnx" else "neural") if args.model else None)
    if method is None:
        raise SystemExit("rtdenoise denoise: give --method (or --model)")
    if args.compile and method not in CLASSICAL:
        raise SystemExit(f"rtdenoise denoise: --compile applies to the classical methods ({', '.join(CLASSICAL)}), "
                         f"not {method}")
    r = denoise_sequence(method, args.sequence, args.out, args.params, args.model, args.preview, args.taa,
                         overwrite=args.overwrite, compile_step=args.compile)
    compiled = f", compiled in {r['compile_s']:.0f} s" if r.get("compile_s") is not None else ""
    print(f"{method}{' + taa' if args.taa else ''}: {len(r['timings']['ms_per_frame'])} frames -> {args.out} "
          f"({r['timings']['ms_per_frame_median']:.1f} ms/frame median{compiled})")
    return 0
