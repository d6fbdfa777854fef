"""ms/frame of one exported step: torch eager vs torch.compile vs onnxruntime (CPU), network and classical filters.

    .venv/bin/python benchmarks/bench_export.py [--sizes 256x256 1280x720] [--models network svgf asvgf relax]
        [--repeats 5] [--no-compile] [--compile-models M ...] [--cache DIR] [--threads 1]
    .venv/bin/python benchmarks/bench_export.py --export-times [--models svgf asvgf relax] [--dynamo]

Sizes are output sizes. The network is a tiny random-weight model at scale 1 (timing only); the filters are their
flat-tensor graph module (:class:`rtdenoise.export.onnx_filters.FilterStep`, the computation the ONNX file holds,
with a valid history so the temporal passes run; A-SVGF with its adaptive levels in the graph's dense form).
Median of ``repeats`` runs after one warm-up; torch.compile's compile time is printed separately and not counted.
The exported filter graphs are cached under ``--cache``, keyed by the exporter's and the filters' sources.
``--export-times`` instead times the export of each filter (TorchScript trace; with ``--dynamo`` also the
torch.export path) and the max abs difference of the two graphs' outputs on one example frame.
"""

from __future__ import annotations

import argparse
import hashlib
import statistics
import tempfile
import time
from pathlib import Path

import numpy as np
import torch


def _median_ms(fn, repeats: int) -> float:
    fn()
    times = []
    for _ in range(repeats):
        t = time.perf_counter()
        fn()
        times.append((time.perf_counter() - t) * 1e3)
    return statistics.median(times)


def network_case(w: int, h: int, cache: Path):
    from rtdenoise.export.onnx_network import NetworkStep, example_inputs, export_network, network_input_names
    from rtdenoise.models.config import ModelConfig
    from rtdenoise.models.network import RecurrentDenoiser

    torch.manual_seed(0)
    model = RecurrentDenoiser(ModelConfig(scale=1.0, inputs=["albedo", "normal", "depth", "motion", "jitter"])).eval()
    path = cache / "network_x1.onnx"
    if not path.exists():
        export_network(model, path)
    args = example_inputs(model, w, h)
    return NetworkStep(model).eval(), args, network_input_names(model), path


ROOT = Path(__file__).resolve().parents[1]


def sources_key() -> str:
    """Hash of what a filter graph is traced from (the exporter, the filters, the camera maths)."""
    src = [ROOT / "export" / "onnx_filters.py", ROOT / "rtdenoise" / "camera.py",
           *sorted((ROOT / "denoise").rglob("*.py"))]
    return hashlib.sha256(b"".join(p.read_bytes() for p in src)).hexdigest()[:12]


def valid_history(method: str, w: int, h: int):
    """(FilterStep, example args, input names): a frame and a history as on a later frame (prev_valid = 1, the
    previous geometry equal to this one, history length 8), so the temporal passes do real work."""
    from rtdenoise.export.onnx_filters import FilterStep, example_inputs, resolve_params

    step = FilterStep(method, resolve_params(method)).eval()
    args = list(example_inputs(step, w, h))
    names = step.input_names()
    args[names.index("prev_valid")] = torch.ones_like(args[names.index("prev_valid")])
    args[names.index("prev_hit")] = torch.ones_like(args[names.index("prev_hit")])
    args[names.index("prev_depth")] = args[names.index("depth")].clone()
    args[names.index("prev_normal")] = args[names.index("normal")].clone()
    if "prev_history" in names:
        args[names.index("prev_history")] = torch.full_like(args[names.index("prev_history")], 8.0)
    for n in ("prev_diffuse", "prev_specular"):  # ReLAX: packed (slow 3, fast 3, moments 2, history length 1)
        if n in names:
            args[names.index(n)][:, 8] = 8.0
    return step, args, names


def filter_case(method: str, w: int, h: int, cache: Path):
    from rtdenoise.export.onnx_filters import export_filter

    path = cache / f"{method}-{sources_key()}.onnx"
    if not path.exists():
        t = time.perf_counter()
        export_filter(method, path)
        print(f"exported {path.name} in {time.perf_counter() - t:.0f} s", flush=True)
    step, args, names = valid_history(method, w, h)
    return step, tuple(args), names, path


def export_times(models: list[str], dynamo: bool) -> None:
    """Seconds to export each filter (trace, and torch.export with ``dynamo``), and how far the graphs differ."""
    import onnxruntime as ort

    from rtdenoise.export.onnx_filters import export_filter

    with tempfile.TemporaryDirectory() as tmp:
        for method in models:
            _, args, names = valid_history(method, 24, 20)
            feed = {n: a.numpy() for n, a in zip(names, args)}
            outs = {}
            for engine in ["trace"] + (["dynamo"] if dynamo and method != "relax" else []):  # ReLAX: trace only
                path = Path(tmp) / f"{method}-{engine}.onnx"
                t = time.perf_counter()
                export_filter(method, path, dynamo=engine == "dynamo")
                dt = time.perf_counter() - t
                outs[engine] = ort.InferenceSession(str(path), providers=["CPUExecutionProvider"]).run(None, feed)
                print(f"{method:<6s} {engine:<7s} export {dt:6.1f} s  {path.stat().st_size / 1e6:.2f} MB", flush=True)
            if "dynamo" in outs:
                diff = max(float(np.abs(a.astype(np.float64) - b).max()) for a, b in zip(outs["trace"], outs["dynamo"]))
                print(f"{method:<6s} trace vs dynamo graph: max abs difference of all outputs {diff:.2e}", flush=True)


def run(models: list[str], sizes: list[tuple[int, int]], repeats: int, compile_: bool, cache: Path,
        compile_models: list[str] | None = None) -> list[dict]:
    import onnxruntime as ort

    cache.mkdir(parents=True, exist_ok=True)
    rows = []
    for name in models:
        for w, h in sizes:
            step, args, names, path = (network_case(w, h, cache) if name == "network" else filter_case(name, w, h, cache))
            row = {"model": name, "size": f"{w}x{h}"}
            with torch.no_grad():
                row["eager_ms"] = _median_ms(lambda: step(*args), repeats)
                if compile_ and (compile_models is None or name in compile_models):
                    c = torch.compile(step, dynamic=False)
                    t = time.perf_counter()
                    c(*args)
                    row["compile_s"] = time.perf_counter() - t
                    row["compiled_ms"] = _median_ms(lambda: c(*args), repeats)
            opts = ort.SessionOptions()
            opts.intra_op_num_threads = torch.get_num_threads()
            sess = ort.InferenceSession(str(path), opts, providers=["CPUExecutionProvider"])
            feed = {n: a.numpy() for n, a in zip(names, args)}
            row["onnxruntime_ms"] = _median_ms(lambda: sess.run(None, feed), repeats)
            rows.append(row)
            print(f"{name:<8s} {w:>4d}x{h:<4d} eager {row['eager_ms']:9.1f} ms  compiled "
                  f"{row.get('compiled_ms', float('nan')):9.1f} ms (compile {row.get('compile_s', float('nan')):.0f} s)"
                  f"  onnxruntime {row['onnxruntime_ms']:9.1f} ms", flush=True)
    return rows


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--sizes", nargs="+", default=["256x256", "1280x720"])
    ap.add_argument("--models", nargs="+", default=["network", "svgf", "asvgf", "relax"])
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--no-compile", action="store_true")
    ap.add_argument("--compile-models", nargs="+", help="torch.compile only these models (default: all)")
    ap.add_argument("--export-times", action="store_true", help="time the filters' ONNX export instead")
    ap.add_argument("--dynamo", action="store_true", help="with --export-times: also the torch.export path")
    ap.add_argument("--threads", type=int, default=1, help="torch and onnxruntime threads (1 on a shared 2-core box)")
    ap.add_argument("--cache", type=Path, default=Path("out/cache/bench_export"), help="exported .onnx files")
    a = ap.parse_args()
    torch.set_num_threads(a.threads)
    if a.export_times:
        export_times([m for m in a.models if m != "network"], a.dynamo)
        return
    sizes = [tuple(int(v) for v in s.split("x")) for s in a.sizes]
    run(a.models, sizes, a.repeats, not a.no_compile, a.cache, a.compile_models)


if __name__ == "__main__":
    np.set_printoptions(precision=3)
    main()
