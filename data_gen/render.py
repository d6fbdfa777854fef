"""The render loop: one format-v1 sequence per config entry, frame by frame, resumable and shardable.

Per frame t (time = t): load the scene state at t; trace the jittered primary rays (Halton(2, 3) jitter of
rtdenoise.camera) for the noisy colour, its first-bounce split and hit distances; intersect the same rays for the
G-buffers; derive motion from the rigid transforms of t-1 and t; optionally re-shade frame t-1's rays in the
state of t (``reshade``) and re-shade frame t-1's forward-projected surface points (``gradient_samples``,
data_gen/gradient_samples.py); render the reference at output_size. Files are written through SequenceWriter (temp
file + rename); a frame whose files are complete on disk is skipped, so a rerun resumes. Each sequence folder
records the job its frames come from (``render.json``), so a rerun with another config is refused instead of
mixing frames of two renders.
"""

from __future__ import annotations

import json
import logging
import os
import re
import shutil
from pathlib import Path
from typing import Iterable

import drjit as dr
import mitsuba as mi
import numpy as np

from rtdenoise import interrupt
from rtdenoise.atomic import pid_alive
from rtdenoise.camera import halton_jitter
from rtdenoise.errors import ConfigError
from rtdenoise.exr import read_exr
from rtdenoise.sequence import FORMAT_NAME, FORMAT_VERSION, SequenceMeta, SequenceWriter, frame_name, write_json_atomic

from .gbuffer import CameraState, Material, gbuffer, make_rays, material_of, pixel_grid
from .gradient_samples import PreviousFrame, gradient_samples, previous_frame
from .integrator import Radiance, trace, trace_scalar
from .mitsuba_env import is_vectorized
from .motion import motion_vectors
from .settings import RenderSettings, SequenceJob, TracerParams

log = logging.getLogger(__name__)

BATCH_SAMPLES = 1 << 20  # ~1 M samples per launch: measured fastest on 2 cores (4 M was several times slower)


def camera_at(source, t: float) -> CameraState:
    c = source.camera
    return CameraState(c.to_world(t), c.fov_x, c.near, c.far)


class FrameContext:
    """The Mitsuba scene of one frame time with its object ids and material table."""

    def __init__(self, source, t: float):
        self.scene = source.load(t)
        names = source.object_names()
        self.ids = {n: i + 1 for i, n in enumerate(names)}
        self.materials: dict[int, Material] = {}
        for i, shape in enumerate(self.scene.shapes()):
            oid = self.ids.get(shape.id(), i + 1)
            self.materials[oid] = material_of(shape.bsdf())


def _sampler(seed: int, n: int) -> mi.Sampler:
    s = mi.load_dict({"type": "independent"})
    s.seed(seed, n)
    return s


def shade(ctx: FrameContext, cam: CameraState, size: tuple[int, int], x: np.ndarray, y: np.ndarray, seed: int,
          params: TracerParams) -> dict[str, np.ndarray]:
    """Trace one path per sample position and return per-sample numpy arrays (diffuse, specular, emission: (3, N);
    hit distances and the lobe-sampled masks: (N,))."""
    ray = make_rays(cam, size, x, y)
    if isinstance(ray, list):  # scalar_rgb fallback: one path at a time
        sampler = _sampler(seed, 1)
        res = [trace_scalar(ctx.scene, sampler, r, params) for r in ray]
        return {
            "diffuse": np.array([r[0] for r in res], np.float32).T.copy(),
            "specular": np.array([r[1] for r in res], np.float32).T.copy(),
            "emission": np.array([r[2] for r in res], np.float32).T.copy(),
            "diffuse_hitdist": np.array([r[3] for r in res], np.float32),
            "specular_hitdist": np.array([r[4] for r in res], np.float32),
        }
    r: Radiance = trace(ctx.scene, _sampler(seed, len(x)), ray, params)
    dr.eval(r.diffuse, r.specular, r.emission, r.diffuse_hitdist, r.specular_hitdist)
    return {
        "diffuse": np.array(r.diffuse, dtype=np.float32),
        "specular": np.array(r.specular, dtype=np.float32),
        "emission": np.array(r.emission, dtype=np.float32),
        "diffuse_hitdist": np.array(r.diffuse_hitdist, dtype=np.float32),
        "specular_hitdist": np.array(r.specular_hitdist, dtype=np.float32),
    }


def _pixel_means(s: dict[str, np.ndarray], pixels: int, spp: int) -> dict[str, np.ndarray]:
    """Average ``spp`` consecutive samples per pixel; a hit distance averages only the samples that hit."""
    out = {k: s[k].reshape(3, pixels, spp).mean(-1, dtype=np.float64).astype(np.float32) for k in ("diffuse", "specular", "emission")}
    for k in ("diffuse_hitdist", "specular_hitdist"):
        d = s[k].reshape(pixels, spp).astype(np.float64)
        hits = (d > 0).sum(-1)
        out[k] = np.where(hits > 0, d.sum(-1) / np.maximum(hits, 1), 0.0).astype(np.float32)
    return out


def render_noisy(ctx: FrameContext, cam: CameraState, size: tuple[int, int], jitter: tuple[float, float], spp: int,
                 seed: int, params: TracerParams) -> dict[str, np.ndarray]:
    """Noisy radiance of every pixel, ``spp`` paths through pixel_centre + jitter: (C, N) arrays."""
    pixels = size[0] * size[1]
    x, y = pixel_grid(size, jitter, repeat=spp)
    out = _pixel_means(shade(ctx, cam, size, x, y, seed, params), pixels, spp)
    # the split is exact by construction: colour is defined as its sum, in the stored float32
    out["color"] = out["diffuse"] + out["specular"] + out["emission"]
    return out


def render_reference(ctx: FrameContext, cam: CameraState, size: tuple[int, int], spp: int, seed: int,
                     params: TracerParams) -> dict[str, np.ndarray]:
    """Unjittered reference: ``spp`` paths per pixel at uniform random positions over the pixel (box filter)."""
    w, h = size
    pixels = w * h
    rows_per_batch = max(1, BATCH_SAMPLES // (w * spp))
    acc = {k: np.zeros((3, pixels)) for k in ("diffuse", "specular", "emission")}
    rng = np.random.default_rng(seed)
    for b, row0 in enumerate(range(0, h, rows_per_batch)):
        rows = min(rows_per_batch, h - row0)
        ys, xs = np.meshgrid(np.arange(row0, row0 + rows, dtype=np.float64), np.arange(w, dtype=np.float64), indexing="ij")
        n = rows * w * spp
        x = np.repeat(xs.ravel(), spp) + rng.random(n)
        y = np.repeat(ys.ravel(), spp) + rng.random(n)
        s = shade(ctx, cam, size, x, y, (seed * 7919 + b) & 0xFFFFFFFF, params)
        sl = slice(row0 * w, (row0 + rows) * w)
        for k in acc:
            acc[k][:, sl] = s[k].reshape(3, rows * w, spp).mean(-1, dtype=np.float64)
    out = {k: v.astype(np.float32) for k, v in acc.items()}
    out["color"] = out["diffuse"] + out["specular"] + out["emission"]
    return out


def _image(a: np.ndarray, size: tuple[int, int]) -> np.ndarray:
    w, h = size
    return np.ascontiguousarray(a.reshape(-1, h, w), dtype=np.float32)


def check_replayable(names: list[str]) -> None:
    """gradient_samples replay per-pixel random streams: the vectorized tracer's (one stream per sample)."""
    if names and not is_vectorized():
        raise ConfigError(f"{', '.join(names)}: gradient_samples needs the llvm_ad_rgb variant (the scalar tracer "
                          "draws one random stream per frame, which cannot be replayed per pixel)")


def render_frame(source, t: int, st: RenderSettings, with_reference: bool = True,
                 previous: PreviousFrame | None = None) -> tuple[dict[str, np.ndarray], dict[str, np.ndarray] | None]:
    """Input channels (C, H, W) at input_size and the reference channels at output_size (or None).

    ``previous``: frame t-1's colour and primary hits for ``gradient_samples`` (rendered again when None)."""
    size = st.input_size
    ctx = FrameContext(source, t)
    cam = camera_at(source, t)
    jitter = halton_jitter(t)
    x, y = pixel_grid(size, jitter)
    g = gbuffer(ctx.scene, make_rays(cam, size, x, y), cam, ctx.ids, ctx.materials)
    rad = render_noisy(ctx, cam, size, jitter, st.spp, st.frame_seed(t), st.tracer)
    if t == 0:
        motion = np.zeros((2, size[0] * size[1]), np.float32)
    else:
        motion = motion_vectors(g, camera_at(source, t - 1), size, jitter,
                                lambda oid: source.transform(oid, t - 1) @ np.linalg.inv(source.transform(oid, t)))
    channels = {
        "color": rad["color"], "albedo": g.albedo, "specular_albedo": g.specular_albedo, "normal": g.normal,
        "depth": g.depth, "position": g.position, "motion": motion, "roughness": g.roughness,
        "emission": rad["emission"], "diffuse": rad["diffuse"], "specular": rad["specular"],
        "diffuse_hitdist": rad["diffuse_hitdist"], "specular_hitdist": rad["specular_hitdist"],
        "object_id": g.object_id.astype(np.float32),
    }
    if st.reshade:
        if t == 0:
            channels["reshade"] = rad["color"]  # no previous frame: the gradient is 0
        else:
            # frame t-1's camera, jitter and seed in the scene state of t: differs from frame t-1's colour only
            # where something changed, with the same random numbers (A-SVGF's correlated temporal gradient)
            prev = render_noisy(ctx, camera_at(source, t - 1), size, halton_jitter(t - 1), st.spp,
                                st.frame_seed(t - 1), st.tracer)
            channels["reshade"] = prev["color"]
    if st.gradient_samples:
        if t == 0:
            channels["gradient_samples"] = np.zeros((3, size[0] * size[1]), np.float32)  # no previous frame
        else:
            check_replayable(["this sequence"])
            if previous is None:
                previous = previous_frame(FrameContext(source, t - 1), camera_at(source, t - 1), size, t - 1, st)
            channels["gradient_samples"] = gradient_samples(
                ctx, cam, size, previous, lambda oid: source.transform(oid, t) @ np.linalg.inv(source.transform(oid, t - 1)),
                st.frame_seed(t - 1), st.spp, st.tracer)
    channels = {k: _image(v, size) for k, v in channels.items()}
    reference = None
    if st.reference_spp > 0 and with_reference:
        ref = render_reference(ctx, cam, st.output_size, st.reference_spp, st.frame_seed(t) ^ 0x5EED0000, st.tracer)
        keep = ("color", "diffuse", "specular") if st.reference_split else ("color",)
        reference = {k: _image(ref[k], st.output_size) for k in keep}
    return channels, reference


# ------------------------------------------------------------------------------------------------- sequences
def frame_meta(job: SequenceJob, t: int) -> dict:
    jx, jy = halton_jitter(t)
    return {"camera": camera_at(job.source, t).meta(), "jitter": [jx, jy], "seed": job.settings.frame_seed(t), "time": float(t)}


def contents(job: SequenceJob, folder: Path) -> dict:
    """contents flags from the scene and what the frames show (visible object ids)."""
    st, src = job.settings, job.source
    visible: set[int] = set()
    emits = False
    for t in range(st.frames):
        a = read_exr(folder / "input" / f"{t:04d}.exr", ["object_id", "emission"])
        visible |= set(np.unique(a["object_id"]).astype(int).tolist())
        emits |= bool(np.any(a["emission"] > 0))
    ctx = FrameContext(src, 0)
    specular = any(ctx.materials[i].has_specular for i in visible if i in ctx.materials)
    cams = [camera_at(src, t).to_world for t in range(st.frames)]
    return {
        "specular": specular,
        "emission": emits,
        "moving_camera": any(not np.array_equal(cams[0], c) for c in cams[1:]),
        "moving_objects": src.moving_objects(st.frames),
        "changing_lights": src.changing_lights(st.frames),
    }


def sequence_meta(job: SequenceJob, folder: Path) -> SequenceMeta:
    st = job.settings
    return SequenceMeta.model_validate({
        "format": FORMAT_NAME, "version": FORMAT_VERSION, "frames": st.frames,
        "input_size": list(st.input_size), "output_size": list(st.output_size), "scale": st.scale,
        "spp": st.spp, "reference_spp": st.reference_spp, "channels": st.channels,
        "contents": contents(job, folder), "per_frame": [frame_meta(job, t) for t in range(st.frames)],
        "scene": {"producer": "rtdenoise.data_gen", "variant": mi.variant(), **job.description,
                  "max_depth": st.tracer.max_depth, "rr_depth": st.tracer.rr_depth, "reshade": st.reshade,
                  "reference_split": st.reference_split,
                  **({"gradient_samples": True} if st.gradient_samples else {})},
    })


def frame_done(writer: SequenceWriter, st: RenderSettings, t: int) -> bool:
    ref = st.output_size if st.reference_spp > 0 else None
    return writer.is_complete(t, st.channels, st.input_size, ref)


_TEMP = re.compile(r"^(\d{4}\.exr|sequence\.json)\.tmp(\d+)")


def clean_stale_temp_files(folder: Path, frames: Iterable[int]) -> int:
    """Remove what a killed writer left: temp files of ``frames`` (this shard's) and any temp file whose writing
    process is gone. Other shards may be writing their own temp files right now, so not every temp file goes
    (SequenceWriter.clean_temp_files would remove them all)."""
    mine, n = {f"{t:04d}.exr" for t in frames}, 0
    for p in [*folder.glob("*.tmp*"), *folder.glob("input/*.tmp*"), *folder.glob("reference/*.tmp*")]:
        m = _TEMP.match(p.name)
        if m and (m.group(1) in mine or not pid_alive(int(m.group(2)))):
            p.unlink(missing_ok=True)
            n += 1
    return n


def reference_key(job: SequenceJob) -> str | None:
    """Jobs with equal keys have bit-identical references (same scene, seeds, output size, spp, tracer): the
    scale and the input-only options do not enter the reference, so x1 and x2 of one scene can share it."""
    cfg = job.description.get("config")
    if cfg is None:
        return None
    cfg = {k: v for k, v in cfg.items() if k not in ("name", "scale", "spp", "reshade", "gradient_samples")}
    return json.dumps({**job.description, "config": cfg}, sort_keys=True, default=str)


def _copy_atomic(src: Path, dst: Path) -> None:
    tmp = dst.with_name(f"{dst.name}.tmp{os.getpid()}.exr")
    dst.parent.mkdir(parents=True, exist_ok=True)
    shutil.copyfile(src, tmp)
    os.replace(tmp, dst)


JOB_FILE = "render.json"  # in each sequence folder: the description of the job its frames come from


def _plain(v):
    """JSON-normalised, without None entries (sequence.json drops them)."""
    if isinstance(v, dict):
        return {k: _plain(x) for k, x in v.items() if x is not None}
    if isinstance(v, list):
        return [_plain(x) for x in v]
    return v


def job_record(job: SequenceJob) -> dict:
    """What a sequence folder's frames are a function of (scene, seeds, settings), as plain JSON."""
    return _plain(json.loads(json.dumps(job.description, sort_keys=True, default=str)))


def _recorded_job(folder: Path, keys) -> dict | None:
    """The job a folder's frames come from: sequence.json's ``scene`` once complete, else ``render.json``."""
    try:
        if (folder / "sequence.json").is_file():
            scene = json.loads((folder / "sequence.json").read_text()).get("scene") or {}
            return _plain({k: scene.get(k) for k in keys})
        if (folder / JOB_FILE).is_file():
            return _plain(json.loads((folder / JOB_FILE).read_text()))
    except (ValueError, AttributeError):
        return {}
    return None


def _differences(a: dict, b: dict, prefix: str = "") -> list[str]:
    keys = []
    for k in sorted(set(a) | set(b)):
        if isinstance(a.get(k), dict) and isinstance(b.get(k), dict):
            keys += _differences(a[k], b[k], f"{prefix}{k}.")
        elif a.get(k) != b.get(k):
            keys.append(f"{prefix}{k}")
    return keys


def claim_folders(jobs: list[SequenceJob], out: Path, overwrite: bool = False) -> None:
    """Make sure every job's folder holds only its own frames: a folder whose recorded job (``render.json``, or
    sequence.json's ``scene`` once complete) is another one (another config, seed or size) is refused, or with
    ``overwrite`` emptied; an unfinished folder then gets ``render.json``. A rerun of the same config resumes;
    shards of one config write the same file."""
    from rtdenoise.errors import OutputExistsError

    clash = []
    for j in jobs:
        folder = out / j.name
        record = job_record(j)
        before = _recorded_job(folder, record)
        diff = [] if before is None else _differences(before, record)
        if diff and not overwrite:
            clash.append(f"{folder} holds frames of another render (differs in {', '.join(diff[:6])})")
        elif diff:
            log.info("--overwrite: removing %s (rendered with another config)", folder)
            shutil.rmtree(folder)
    if clash:
        raise OutputExistsError("; ".join(clash) + "; give --overwrite to render them again from scratch, or "
                                "choose another --out")
    for j in jobs:
        if not (out / j.name / "sequence.json").exists():
            write_json_atomic(out / j.name / JOB_FILE, job_record(j))


def _render_item(j: SequenceJob, t: int, jobs: list[SequenceJob], writers: dict, keys: dict, out: Path) -> None:
    """Render frame ``t`` of ``j`` (its reference copied from a sequence with the same reference key when done)."""
    donor = None
    if j.settings.reference_spp > 0 and keys[j.name] is not None:
        donor = next((writers[d.name].path / "reference" / frame_name(t) for d in jobs
                      if d is not j and keys[d.name] == keys[j.name] and frame_done(writers[d.name], d.settings, t)), None)
    previous = None
    if j.settings.gradient_samples and t > 0 and frame_done(writers[j.name], j.settings, t - 1):
        # t-1's buffers as written (float32, so equal to rendering them again)
        previous = PreviousFrame.of_channels(read_exr(writers[j.name].path / "input" / frame_name(t - 1),
                                                      ["color", "position", "object_id"]))
    channels, reference = render_frame(j.source, t, j.settings, with_reference=donor is None, previous=previous)
    w = writers[j.name]
    if donor is not None:
        _copy_atomic(donor, w.path / "reference" / frame_name(t))  # the reference is the costly part: render it once
    elif reference is not None:
        w.write_reference(t, reference)
    w.write_input(t, channels)
    if all(frame_done(w, j.settings, k) for k in range(j.settings.frames)):
        w.write_meta(sequence_meta(j, out / j.name))  # usable while the other sequences render


def render_jobs(jobs: list[SequenceJob], out: Path, shard: tuple[int, int] = (0, 1), progress: bool = True,
                overwrite: bool = False) -> dict:
    """Render this shard's share of every (sequence, frame); write sequence.json where a sequence is complete.

    Work item k of the flattened (sequence, frame) list belongs to shard k % n, so shards can run at once on one
    output folder. A sequence folder rendered with another config is refused (``overwrite``: rendered again,
    :func:`claim_folders`). Returns counts {"rendered", "skipped", "sequences_complete"}.
    """
    from tqdm import tqdm

    i, n = shard
    check_replayable([j.name for j in jobs if j.settings.gradient_samples])  # before any frame
    items = [(j, t) for j in jobs for t in range(j.settings.frames)]
    mine = [it for k, it in enumerate(items) if k % n == i]
    claim_folders(jobs, out, overwrite)
    writers = {j.name: SequenceWriter(out / j.name) for j in jobs}
    for j in jobs:
        clean_stale_temp_files(out / j.name, [t for jj, t in mine if jj is j])
    todo = [(j, t) for j, t in mine if not frame_done(writers[j.name], j.settings, t)]
    skipped = len(mine) - len(todo)
    if skipped:
        log.info("resuming: %d of %d frames of this shard are complete on disk", skipped, len(mine))
    keys = {j.name: reference_key(j) for j in jobs}
    bar = tqdm(todo, unit="frame", disable=not progress, desc=f"render shard {i}/{n}", dynamic_ncols=True)
    with interrupt.deferred():  # Ctrl-C never lands inside Mitsuba's kernels: it stops the loop between frames
        for j, t in bar:
            interrupt.check()
            bar.set_postfix_str(f"{j.name}:{t:04d}")
            _render_item(j, t, jobs, writers, keys, out)
    complete = 0
    for j in jobs:
        if all(frame_done(writers[j.name], j.settings, t) for t in range(j.settings.frames)):
            writers[j.name].write_meta(sequence_meta(j, out / j.name))
            complete += 1
    return {"rendered": len(todo), "skipped": skipped, "sequences_complete": complete}
