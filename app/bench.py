"""``rtdenoise bench CONFIG --out DIR``: every method on the same frames, in one run, quality and cost side by side.

For each sequence and each method that applies to its scale: the metrics of ``rtdenoise eval`` (PSNR, SSIM, relMSE,
HDR-FLIP, temporal error) per frame and mean, ms/frame
(median over every frame of ``repeats`` passes), peak memory (a fresh subprocess per method and input size:
peak RSS of a full pass over the RSS before it, after a warm-up frame), MAC per output pixel where defined. Writes ``results.json``,
``results.csv``, ``tables.md``, ``pareto.png``, ``crops/<sequence>.png`` and ``report.html``. The sequences the
config lists are rendered first where missing (``renders:``, :func:`rtdenoise.data_gen.missing.render_missing`).
"""

from __future__ import annotations

import argparse
import csv
import json
import logging
import math
import platform
import statistics
import subprocess
import sys
import time
from pathlib import Path

import torch
from pydantic import Field

from rtdenoise.config import Strict, load_config
from rtdenoise.atomic import StagedFolder
from rtdenoise.data_gen.missing import RenderSpec, data_problems, render_missing
from rtdenoise.errors import ConfigError
from rtdenoise.evaluate import evaluate_frames
from .methods import METHODS, default_model_path, run_method
from .resources import shipped_model
from rtdenoise.sequence import Sequence, write_json_atomic

log = logging.getLogger("rtdenoise.app.bench")
# OIDN balanced's U-Net: ~0.92 M parameters, ~125k MAC per pixel (docs/MODELS.md size table); fast/high: no figure.
OIDN_MACS = {"oidn-balanced": 125_000}


class MethodSpec(Strict):
    name: str = Field(description="label in tables and plots")
    method: str = Field(description=f"one of {METHODS}")
    params: Path | None = Field(None, description="classical: params YAML (e.g. a tuning result)")
    overrides: dict = Field(default_factory=dict, description="classical: parameter values replacing the defaults; "
                            "neural: the model's runtime settings (models/config.py RUNTIME_SETTINGS)")
    model: Path | None = Field(None, description="neural/onnx: model file; neural without it: the committed default")
    scales: list[float] | None = Field(None, description="run only on sequences of these scales (default: all)")
    full_pipeline: bool = Field(False, description="classical: ignore the sequence's contents flags and run every "
                                "path (specular, emission); paired with the same method run normally in the "
                                "'scene needs' table")
    taa: bool = Field(False, description="follow the method with the engine's temporal anti-aliasing pass "
                      "(rtdenoise.denoise.taa, Falcor's defaults); its time is included")
    compile: bool = Field(False, description="classical: run the step torch.compile'd; ms/frame without the "
                          "compilation, which the results hold as compile_s (docs/ENGINE.md)")


class BenchConfig(Strict):
    sequences: list[Path]
    renders: list[RenderSpec] = Field(default_factory=list, description="render missing sequences first")
    methods: list[MethodSpec] = Field(min_length=1, description="at least one method")
    repeats: int = Field(2, ge=1, description="timing passes over each sequence")
    flip: bool = Field(True, description="compute HDR-FLIP (slowest metric)")
    flip_every: int = Field(1, ge=1, description="HDR-FLIP on every k-th frame only (about 1 s per 96x96 frame)")
    memory: bool = Field(True, description="measure peak memory in a subprocess per method and input size")
    threads: int = Field(1, ge=1, description="torch threads for every method (same for all: a fair comparison)")
    crop_frame: int = Field(-1, description="frame shown in the picture crops (-1: last)")
    live_levels: list[int] = Field([1, 2, 3, 4, 5], description="a-trous level counts of the report's live SVGF "
                                   "panel: one exported graph each (about 1-4 min per export on 2 cores, cached)")
    frame_pngs: bool = Field(True, description="write frames/<sequence>/<method>/NNNN.png (tonemapped) for the report")


def load_bench_config(path: Path, overrides=()) -> BenchConfig:
    return load_config(path, overrides, schema=BenchConfig)


def method_problems(k: int, spec: MethodSpec) -> list[str]:
    """What would stop ``spec`` when the bench reaches it: an unknown method, a params file or override the method
    does not take, a model file that is not there."""
    from rtdenoise.denoise import METHODS as CLASSICAL
    from rtdenoise.denoise.runner import load_params

    where = f"methods.{k}({spec.name})"
    if spec.method not in METHODS:
        return [f"{where}.method: {spec.method!r} is not one of {', '.join(METHODS)}"]
    problems = []
    if spec.method in CLASSICAL:
        if spec.params is not None and not Path(spec.params).is_file():
            problems.append(f"{where}.params: {spec.params}: no such params file")
        else:
            try:
                p = load_params(spec.method, spec.params)
                if spec.overrides:
                    type(p).from_dict({**p.to_dict(), **spec.overrides}, where=f"{where}.overrides")
            except ValueError as e:
                problems.append(str(e))
    else:
        if spec.method == "neural" and spec.overrides:
            from rtdenoise.models.config import RUNTIME_SETTINGS

            bad = sorted(set(spec.overrides) - set(RUNTIME_SETTINGS))
            if bad:
                problems.append(f"{where}.overrides: {', '.join(bad)}: a trained model takes its runtime settings "
                                f"only ({', '.join(RUNTIME_SETTINGS)})")
        for key in ("params", "compile") + (() if spec.method == "neural" else ("overrides",)):
            if getattr(spec, key):
                problems.append(f"{where}.{key}: only the classical methods ({', '.join(CLASSICAL)}) take {key}")
    if spec.method == "onnx" and spec.model is None:
        problems.append(f"{where}.model: method onnx needs a model (an exported .onnx file)")
    if spec.model is not None and not shipped_model(spec.model).exists():
        problems.append(f"{where}.model: {spec.model}: no such model file")
    return problems


def _disjoint(scale_lists: list[list[float] | None]) -> bool:
    if any(s is None for s in scale_lists):
        return False
    flat = [round(x, 6) for s in scale_lists for x in s]
    return len(flat) == len(set(flat))


def config_problems(cfg: BenchConfig) -> list[str]:
    """Every problem of a bench config, found before the first method runs."""
    problems = data_problems(cfg.renders, cfg.sequences)
    for k, spec in enumerate(cfg.methods):
        problems += method_problems(k, spec)
    # one name is one row: specs may share it only when each serves its own scales (unet_x1 at 1x, unet_x2 at 2x)
    by_name: dict[str, list] = {}
    for m in cfg.methods:
        by_name.setdefault(m.name, []).append(m.scales)
    dup = sorted(n for n, scales in by_name.items() if len(scales) > 1 and not _disjoint(scales))
    if dup:
        problems.append(f"methods: names {dup} are used twice on the same scales (each name is one row of the "
                        f"tables; give each spec its own `scales:` or its own name)")
    return problems


def _applies(spec: MethodSpec, seq: Sequence) -> bool:
    if spec.scales is not None and not any(abs(s - seq.meta.scale) < 1e-6 for s in spec.scales):
        return False
    if spec.method == "neural" and spec.model is None:
        return default_model_path(seq.meta.scale).exists()
    return True


def macs_of(spec: MethodSpec, seq: Sequence) -> float | None:
    if spec.method == "neural":
        from rtdenoise.models.affinity import AffinityDenoiser, macs_per_output_pixel as affinity_macs
        from rtdenoise.models.infer import load_model
        from rtdenoise.models.network import macs_per_output_pixel

        m = load_model(shipped_model(spec.model) if spec.model else default_model_path(seq.meta.scale))
        if isinstance(m, AffinityDenoiser):
            return affinity_macs(m, tuple(seq.meta.input_size), seq.meta.scale)["total"]
        return macs_per_output_pixel(m, tuple(seq.meta.input_size))
    return OIDN_MACS.get(spec.method)


def spec_frames(spec: MethodSpec, seq: Sequence):
    """``run_method`` with everything the spec sets (the timed run and the memory probe must run the same thing)."""
    return run_method(spec.method, seq, spec.params, spec.model, spec.overrides, spec.full_pipeline, spec.taa,
                      compile_step=spec.compile)


def run_one(spec: MethodSpec, seq: Sequence, repeats: int, with_flip: bool, flip_every: int = 1) -> tuple[dict, list[torch.Tensor]]:
    times, outputs, desc = [], [], {}
    for r in range(repeats):
        frames, desc = spec_frames(spec, seq)
        for i, out, ms in frames:
            times.append(ms)
            if r == 0:
                outputs.append(out.float())
    res = evaluate_frames(outputs, seq, with_flip=with_flip, flip_every=flip_every)
    return {"mean": res["mean"], "per_frame": res["per_frame"], "ms_per_frame_median": statistics.median(times),
            "ms_per_frame": times, "desc": {k: v for k, v in desc.items() if k != "onnx_metadata"}}, outputs


def memory_probe(spec: MethodSpec, seq_dir: Path, threads: int) -> float | None:
    """Peak RSS (MiB) a method adds over the loaded frames, in a fresh process (CPU has no allocator counter)."""
    cmd = [sys.executable, "-m", "rtdenoise.app.bench", "--probe", spec.model_dump_json(), str(seq_dir), str(threads)]
    r = subprocess.run(cmd, capture_output=True, text=True, timeout=900)
    if r.returncode != 0:
        log.warning("memory probe of %s failed: %s", spec.name, r.stderr[-500:])
        return None
    return json.loads(r.stdout.strip().splitlines()[-1])["peak_mib"]


def _status_kib(field: str) -> int:
    for line in Path("/proc/self/status").read_text().splitlines():
        if line.startswith(field + ":"):
            return int(line.split()[1])
    raise KeyError(field)


def _probe_main(spec_json: str, seq_dir: str, threads: int) -> None:
    """Peak resident memory of one pass, over the memory held before it (Linux: VmHWM reset via clear_refs)."""
    torch.set_num_threads(int(threads))
    spec = MethodSpec.model_validate_json(spec_json)
    seq = Sequence(seq_dir)
    it, _ = spec_frames(spec, seq)
    next(iter(it))  # warm-up: imports, weights, first-frame allocations
    del it
    Path("/proc/self/clear_refs").write_text("5")  # reset the high-water mark to the current RSS
    base = _status_kib("VmRSS")
    it, _ = spec_frames(spec, seq)
    for _ in it:
        pass
    print(json.dumps({"peak_mib": max(0, _status_kib("VmHWM") - base) / 1024}))


def save_crops(path: Path, seq: Sequence, outs: dict[str, list[torch.Tensor]], frame: int) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from rtdenoise.metrics import tonemap

    frame = frame % len(seq)
    ref = seq.reference(frame).color
    h, w = ref.shape[-2:]
    c = min(h, w, 96)
    y0, x0 = (h - c) // 2, (w - c) // 2
    panels = [("reference", ref)] + [(n, o[frame]) for n, o in outs.items()]
    fig, axes = plt.subplots(1, len(panels), figsize=(1.6 * len(panels), 1.9), dpi=100)
    for ax, (name, img) in zip(axes, panels):
        ax.imshow(tonemap(img[..., y0:y0 + c, x0:x0 + c])[0].permute(1, 2, 0).numpy(), interpolation="nearest")
        ax.set_title(name, fontsize=7)
        ax.axis("off")
    fig.suptitle(f"{seq.path.name} frame {frame} (centre {c}x{c})", fontsize=8)
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path)
    plt.close(fig)


def save_frame_pngs(folder: Path, seq: Sequence, outs: dict[str, list[torch.Tensor]]) -> None:
    """Tonemapped PNG of every output frame and reference: frames/<sequence>/<method|reference>/NNNN.png."""
    from rtdenoise.output import save_png

    for i in range(len(seq)):
        save_png(folder / "reference" / f"{i:04d}.png", seq.reference(i).color)
        for name, o in outs.items():
            save_png(folder / name / f"{i:04d}.png", o[i])


def pareto_plot(path: Path, rows: list[dict]) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    scales = sorted({r["scale"] for r in rows})
    fig, axes = plt.subplots(len(scales), 2, figsize=(10, 4 * len(scales)), squeeze=False)
    for si, scale in enumerate(scales):
        agg: dict[str, list[dict]] = {}
        for r in rows:
            if r["scale"] == scale:
                agg.setdefault(r["method"], []).append(r)
        for ax, key, label in ((axes[si][0], "psnr", "PSNR (dB, higher better)"),
                               (axes[si][1], "temporal", "temporal error (lower better)")):
            for name, rs in agg.items():
                ms = statistics.median(r["ms_per_frame"] for r in rs)
                v = statistics.fmean(r[key] for r in rs)
                ax.scatter(ms, v)
                ax.annotate(name, (ms, v), fontsize=7, xytext=(3, 3), textcoords="offset points")
            ax.set_xscale("log")
            ax.set_xlabel("ms/frame (median, CPU)")
            ax.set_ylabel(label)
            ax.set_title(f"scale {scale:g}x: mean over {len({r['sequence'] for r in rows if r['scale'] == scale})} sequences")
            ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def _pair_key(spec: MethodSpec) -> str:
    """Same method, params and overrides: a full-pipeline row and its normal twin share it."""
    return json.dumps([spec.method, str(spec.params), spec.overrides, str(spec.model), spec.taa], sort_keys=True)


def _contents_label(seq: Sequence) -> str:
    c = seq.meta.contents
    return ", ".join(f"{k} {'yes' if getattr(c, k) else 'no'}" for k in ("specular", "emission") if hasattr(c, k))


def scene_needs_rows(rows: list[dict]) -> list[dict]:
    """Each full-pipeline row next to its twin on the same sequence: ms/frame both ways and the saving."""
    out = []
    for r in rows:
        if not r.get("full_pipeline"):
            continue
        twin = next((t for t in rows if t["sequence"] == r["sequence"] and not t.get("full_pipeline")
                     and t.get("pair_key") == r.get("pair_key")), None)
        if twin is None:
            continue
        out.append({"sequence": r["sequence"], "method": twin["method"], "contents": r.get("contents", ""),
                    "ms_needed": twin["ms_per_frame"], "ms_full": r["ms_per_frame"],
                    "saving": 1 - twin["ms_per_frame"] / r["ms_per_frame"] if r["ms_per_frame"] > 0 else 0.0,
                    "psnr_needed": twin["psnr"], "psnr_full": r["psnr"]})
    return out


def tables_md(rows: list[dict]) -> str:
    out = []
    needs = scene_needs_rows(rows)
    if needs:
        out.append("\n### what modelling only the scene's needs saves\n")
        out.append("Each method run normally (reads and runs only what the sequence's `contents` need) and with "
                   "`full_pipeline` (every path, as if the scene had specular surfaces and emission), same run.\n")
        out.append("| sequence | method | contents | ms/frame needed | ms/frame full | saving | PSNR needed | PSNR full |")
        out.append("|---|---|---|---|---|---|---|---|")
        for n in needs:
            out.append(f"| {n['sequence']} | {n['method']} | {n['contents']} | {n['ms_needed']:.1f} | "
                       f"{n['ms_full']:.1f} | {100 * n['saving']:.0f}% | {n['psnr_needed']:.2f} | {n['psnr_full']:.2f} |")
    for scale in sorted({r["scale"] for r in rows}):
        rs = [r for r in rows if r["scale"] == scale]
        methods = list(dict.fromkeys(r["method"] for r in rs))
        seqs = list(dict.fromkeys(r["sequence"] for r in rs))
        for key, fmt in (("psnr", "{:.2f}"), ("temporal", "{:.4f}"), ("ssim", "{:.3f}"), ("flip", "{:.3f}"),
                         ("energy", "{:.3f}"), ("halo_db", "{:.2f}"), ("edge_hue", "{:.2f}")):
            if not any(key in r for r in rs):
                continue
            out.append(f"\n### {key} at {scale:g}x\n")
            out.append("| sequence | " + " | ".join(methods) + " |")
            out.append("|---|" + "---|" * len(methods))
            for s in seqs + ["mean"]:
                cells = []
                for m in methods:
                    vals = [r[key] for r in rs if r["method"] == m and (s == "mean" or r["sequence"] == s)
                            and key in r and math.isfinite(r[key])]  # halo_db: NaN without emitters
                    cells.append(fmt.format(statistics.fmean(vals)) if vals else "")
                out.append(f"| {s} | " + " | ".join(cells) + " |")
        out.append(f"\n### cost at {scale:g}x\n")
        out.append("| method | ms/frame (median) | peak MiB | MAC/px |")
        out.append("|---|---|---|---|")
        for m in methods:
            mr = [r for r in rs if r["method"] == m]
            mem = [r["peak_mib"] for r in mr if r.get("peak_mib") is not None]
            mac = [r["macs_per_px"] for r in mr if r.get("macs_per_px") is not None]
            out.append(f"| {m} | {statistics.median(r['ms_per_frame'] for r in mr):.1f} | "
                       f"{max(mem):.0f} | " if mem else f"| {m} | {statistics.median(r['ms_per_frame'] for r in mr):.1f} | | ")
            out[-1] += (f"{mac[0]:.0f} |" if mac else " |")
    return "\n".join(out) + "\n"


def bench(cfg: BenchConfig, out: Path, overwrite: bool = False, source: str = "bench config") -> dict:
    """Run the bench of ``cfg`` into ``out``. The whole config is checked first (:func:`config_problems`, every
    problem listed); the results are written to ``out.partial`` and moved to ``out`` when complete, so a failed
    or interrupted bench leaves nothing. A non-empty ``out`` is refused unless ``overwrite``."""
    staged = StagedFolder(out, overwrite, what="bench result")
    staged.check()
    problems = config_problems(cfg)
    if problems:
        raise ConfigError(f"{source}: " + "; ".join(problems))
    torch.set_num_threads(cfg.threads)
    render_missing(cfg.renders, cfg.sequences)
    with staged as work:
        doc = _bench(cfg, work)
    return doc


def _bench(cfg: BenchConfig, out: Path) -> dict:
    rows, results = [], {}
    mem_cache: dict[tuple, float | None] = {}
    t0 = time.perf_counter()
    for p in cfg.sequences:
        seq = Sequence(p)
        fam = (seq.meta.scene or {}).get("family", p.name)
        entry = {"family": fam, "scale": seq.meta.scale, "input_size": list(seq.meta.input_size),
                 "output_size": list(seq.meta.output_size), "frames": len(seq), "contents": seq.meta.contents.model_dump(),
                 "methods": {}}
        outs = {}
        for spec in cfg.methods:
            if not _applies(spec, seq):
                continue
            log.info("%s: %s", p.name, spec.name)
            res, o = run_one(spec, seq, cfg.repeats, cfg.flip, cfg.flip_every)
            key = (spec.name, tuple(seq.meta.input_size), seq.meta.scale)
            if cfg.memory and key not in mem_cache:
                mem_cache[key] = memory_probe(spec, p, cfg.threads)
            res["peak_mib"] = mem_cache.get(key)
            res["macs_per_px"] = macs_of(spec, seq)
            entry["methods"][spec.name] = res
            outs[spec.name] = o
            rows.append({"sequence": p.name, "family": fam, "scale": seq.meta.scale, "method": spec.name,
                         **res["mean"], "ms_per_frame": res["ms_per_frame_median"], "peak_mib": res["peak_mib"],
                         "macs_per_px": res["macs_per_px"], "full_pipeline": spec.full_pipeline,
                         "pair_key": _pair_key(spec), "contents": _contents_label(seq)})
            print(f"{p.name:<24s} {spec.name:<18s} psnr {res['mean']['psnr']:6.2f}  temporal {res['mean']['temporal']:.4f}  "
                  f"energy {res['mean']['energy']:.3f}  "
                  f"{res['ms_per_frame_median']:8.1f} ms/frame", flush=True)
        save_crops(out / "crops" / f"{p.name}.png", seq, outs, cfg.crop_frame)
        if cfg.frame_pngs:
            save_frame_pngs(out / "frames" / p.name, seq, outs)
            entry["frames_dir"] = f"frames/{p.name}"
        results[p.name] = entry
    doc = {"machine": {"platform": platform.platform(), "processor": platform.processor(), "torch": torch.__version__,
                       "threads": cfg.threads, "cuda": torch.cuda.is_available()},
           "date": time.strftime("%Y-%m-%d %H:%M:%S"), "wall_s": time.perf_counter() - t0,
           "config": cfg.model_dump(mode="json"), "sequences": results, "scene_needs": scene_needs_rows(rows)}
    write_json_atomic(out / "results.json", doc)
    keys = ["sequence", "family", "scale", "method", "psnr", "ssim", "relmse", "flip", "temporal", "energy", "halo_db",
            "edge_hue", "ms_per_frame", "peak_mib", "macs_per_px"]
    with open(out / "results.csv", "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=keys, extrasaction="ignore")
        w.writeheader()
        w.writerows(rows)
    (out / "tables.md").write_text(tables_md(rows))
    if rows:
        pareto_plot(out / "pareto.png", rows)
    try:
        from .report import write_report
    except ModuleNotFoundError:
        write_report = None
    if write_report is not None:
        write_report(out, doc)
    return doc


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("config", type=Path, help="bench YAML (configs/bench/)")
    p.add_argument("--out", type=Path, required=True, help="results folder (written as OUT.partial, moved to OUT "
                   "when complete)")
    p.add_argument("--set", dest="overrides", action="append", default=[], metavar="KEY=VALUE",
                   help="override a config value (YAML), e.g. --set repeats=1 or --set sequences=[out/data/a_x1] "
                        "(repeatable)")
    p.add_argument("--overwrite", action="store_true", help="replace an --out folder that holds files (without it "
                   "such a folder is refused)")


def run(args: argparse.Namespace) -> int:
    cfg = load_bench_config(args.config, args.overrides)
    doc = bench(cfg, args.out, overwrite=args.overwrite, source=str(args.config))
    print(f"bench: {len(doc['sequences'])} sequences in {doc['wall_s']:.0f} s -> {args.out}/results.json, tables.md, "
          f"pareto.png" + (", report.html" if (args.out / "report.html").exists() else ""))
    return 0


if __name__ == "__main__" and len(sys.argv) > 1 and sys.argv[1] == "--probe":
    _probe_main(*sys.argv[2:5])
