"""The bench's self-contained HTML report: ``write_report(out_dir, doc)`` writes ``out_dir/report.html``.

The page holds the tables (from results.json), the Pareto plot, an image comparer over ``frames/<sequence>/<method>``
and a live panel in which the exported SVGF step (params as graph inputs, one graph per a-trous level count 1..5)
runs in the browser with onnxruntime-web on a small crop of the bench's first sequence.

Nothing is fetched at view time and everything works from ``file://``: Chromium blocks ``fetch`` and module imports
of ``file://`` URLs, so the ONNX graphs, the frame data, the wasm binary and onnxruntime's wasm glue module are
embedded in classic ``<script src>`` files under ``report_assets/`` (base64 / strings). The page hands the wasm to
onnxruntime as ``env.wasm.wasmBinary`` and the glue as a ``blob:`` URL in ``env.wasm.wasmPaths.mjs`` (see
:func:`blob_glue`), one thread, no proxy worker. onnxruntime-web comes from the npm registry at build time (report/package.json + lock, ``npm ci`` into the cache
folder).
"""

from __future__ import annotations

import base64
import dataclasses
import hashlib
import html
import json
import logging
import shutil
import subprocess
from pathlib import Path

import numpy as np

from .resources import REPORT_ASSETS, cache_dir

log = logging.getLogger("rtdenoise.app.report")
ASSETS = REPORT_ASSETS
LIVE_SIZE = 64  # live panel crop (W = H), input pixels
LIVE_FRAMES = 4  # frames of recurrence the page runs (the first one has no history)
LIVE_LEVELS = (1, 2, 3, 4, 5)
# the live panel's sliders: SVGF knobs (the paper's phi_color, phi_normal and alpha), named as in svgf.Params
SLIDERS = ("sigma_l", "sigma_n", "alpha_color")
METRICS = (("psnr", "PSNR dB", "{:.2f}"), ("ssim", "SSIM", "{:.3f}"), ("flip", "FLIP", "{:.3f}"),
           ("temporal", "temporal", "{:.4f}"), ("energy", "energy", "{:.3f}"))


def write_report(out_dir: str | Path, doc: dict) -> Path:
    """Write ``out_dir/report.html`` (+ ``report_assets/``) for a bench results document; returns the path."""
    out = Path(out_dir)
    assets = out / "report_assets"
    assets.mkdir(parents=True, exist_ok=True)
    comparer = comparer_index(out, doc)
    live_note = ""
    try:
        live = build_live(doc, assets)
    except (OSError, RuntimeError, KeyError, ValueError) as e:  # no npm / no sequence: the rest of the page stands
        live = None
        live_note = f"live panel unavailable: {e}"
        log.warning("report: %s", live_note)
    page = (ASSETS / "template.html").read_text()
    fill = {
        "TITLE": html.escape(f"rtdenoise bench — {doc.get('date', '')}"),
        "MACHINE": html.escape(machine_line(doc)),
        "CSS": (ASSETS / "report.css").read_text(),
        "JS": (ASSETS / "report.js").read_text(),
        "TABLES": tables_html(doc),
        "PARETO": '<img src="pareto.png" alt="ms/frame vs quality">' if (out / "pareto.png").exists() else "",
        "DATA": json.dumps({"comparer": comparer, "live": live is not None, "live_note": live_note,
                            "sliders": SLIDERS}).replace("</", "<\\/"),
        "LIVE_SCRIPTS": "" if live is None else "\n".join(
            f'<script src="report_assets/{n}"></script>' for n in live),
    }
    for k, v in fill.items():
        page = page.replace("{{" + k + "}}", v)
    path = out / "report.html"
    path.write_text(page)
    return path


def machine_line(doc: dict) -> str:
    m = doc.get("machine", {})
    return (f"{m.get('platform', '?')}, {m.get('processor') or 'cpu'}, torch {m.get('torch', '?')}, "
            f"{m.get('threads', '?')} thread(s); bench wall time {doc.get('wall_s', 0):.0f} s")


def tables_html(doc: dict) -> str:
    """One table per sequence: method x (metrics, ms/frame, peak MiB); the best value of each column in bold."""
    parts = []
    for name, seq in doc.get("sequences", {}).items():
        rows = seq.get("methods", {})
        cols = [(k, label, fmt) for k, label, fmt in METRICS if any(k in r.get("mean", {}) for r in rows.values())]
        best = {}
        for k, _, _ in cols:
            vals = [r["mean"][k] for r in rows.values() if _finite(r["mean"].get(k))]
            if vals:
                best[k] = (min(vals, key=lambda v: abs(v - 1.0)) if k == "energy"
                           else min(vals) if k in ("flip", "temporal", "relmse") else max(vals))
        head = "".join(f"<th>{html.escape(label)}</th>" for _, label, _ in cols)
        body = []
        for m, r in rows.items():
            cells = []
            for k, _, fmt in cols:
                v = r["mean"].get(k)
                txt = fmt.format(v) if _finite(v) else "—"
                cells.append(f"<td><b>{txt}</b></td>" if _finite(v) and v == best.get(k) else f"<td>{txt}</td>")
            ms, mib = r.get("ms_per_frame_median"), r.get("peak_mib")
            cells.append(f"<td>{ms:.1f}</td>" if _finite(ms) else "<td>—</td>")
            cells.append(f"<td>{mib:.0f}</td>" if _finite(mib) else "<td>—</td>")
            body.append(f"<tr><th>{html.escape(m)}</th>{''.join(cells)}</tr>")
        size = "x".join(map(str, seq.get("input_size", []))) + " → " + "x".join(map(str, seq.get("output_size", [])))
        parts.append(f'<h3>{html.escape(name)} <small>{html.escape(str(seq.get("family", "")))}, '
                     f'scale {seq.get("scale", 1):g}, {html.escape(size)}, {seq.get("frames", "?")} frames</small></h3>'
                     f'<table class="results"><thead><tr><th>method</th>{head}<th>ms/frame</th><th>peak MiB</th>'
                     f'</tr></thead><tbody>{"".join(body)}</tbody></table>')
    return "\n".join(parts) or "<p>no results</p>"


def _finite(v) -> bool:
    return isinstance(v, (int, float)) and np.isfinite(v)


def comparer_index(out: Path, doc: dict) -> dict:
    """{sequence: {"methods": [... with frame PNGs, "reference" last], "frames": n, "dir": "frames/<seq>"}}."""
    idx = {}
    for name, seq in doc.get("sequences", {}).items():
        d = out / seq.get("frames_dir", f"frames/{name}")
        if not d.is_dir():
            continue
        methods = [m for m in seq.get("methods", {}) if (d / m).is_dir()]
        if (d / "reference").is_dir():
            methods.append("reference")
        n = min((len(list((d / m).glob("*.png"))) for m in methods), default=0)
        if methods and n:
            idx[name] = {"methods": methods, "frames": n, "dir": d.relative_to(out).as_posix()}
    return idx


# --- the live panel ----------------------------------------------------------------------------------------

def _b64(a: np.ndarray | bytes) -> str:
    raw = a if isinstance(a, bytes) else np.ascontiguousarray(a).tobytes()
    return base64.b64encode(raw).decode()


def _js_assign(path: Path, name: str, value) -> None:
    path.write_text(f"window.{name} = {json.dumps(value)};\n")


def node_modules(package: str) -> Path:
    """``package``'s folder, installed with ``npm ci`` from the shipped package-lock.json into the cache
    (:func:`~rtdenoise.app.resources.cache_dir`) when missing or when the lock file changed."""
    root = cache_dir() / "report-npm"
    lock = (ASSETS / "package-lock.json").read_bytes()
    installed = root / "package-lock.json"
    if not (root / "node_modules" / package).exists() or not installed.exists() or installed.read_bytes() != lock:
        if shutil.which("npm") is None:
            raise RuntimeError(f"{package} is not installed and npm is absent")
        root.mkdir(parents=True, exist_ok=True)
        shutil.copy(ASSETS / "package.json", root / "package.json")
        installed.write_bytes(lock)
        subprocess.run(["npm", "ci", "--no-audit", "--no-fund"], cwd=root, check=True, capture_output=True)
    return root / "node_modules" / package


def ort_dist() -> Path:
    """onnxruntime-web's dist folder (:func:`node_modules`)."""
    return node_modules("onnxruntime-web") / "dist"


def live_graphs(levels: tuple[int, ...] = LIVE_LEVELS) -> dict[int, Path]:
    """The SVGF step exported once per level count (params as graph inputs), cached by the exporter's sources."""
    from rtdenoise.denoise.svgf import Params
    from rtdenoise.export.onnx_filters import export_filter

    import rtdenoise.denoise
    import rtdenoise.export

    # the sources the SVGF graph is traced from: a change to any of them re-exports
    src = [p for pkg in (rtdenoise.export, rtdenoise.denoise) for p in sorted(Path(pkg.__file__).parent.rglob("*.py"))]
    key = hashlib.sha256(b"".join(p.read_bytes() for p in src)).hexdigest()[:12]
    cache = cache_dir() / "report"
    cache.mkdir(parents=True, exist_ok=True)
    paths = {}
    for n in levels:
        p = cache / f"svgf_levels{n}_{key}.onnx"
        if not p.exists():
            log.info("report: exporting SVGF with %d level(s)", n)
            tmp = p.with_suffix(".tmp.onnx")
            export_filter("svgf", tmp, params=Params(levels=n, feedback_level=min(1, n - 1)))
            tmp.replace(p)
        paths[n] = p
    return paths


def live_inputs(seq_dir: Path, frames: int = LIVE_FRAMES, size: int = LIVE_SIZE) -> dict:
    """The SVGF graph's frame inputs for the first ``frames`` frames, centre crop size x size (float32/64)."""
    from rtdenoise.export.onnx_filters import FRAME_INPUTS
    from rtdenoise.sequence import Sequence

    seq = Sequence(seq_dir)
    w, h = seq.meta.input_size
    s = min(size, w, h)
    x0, y0 = (w - s) // 2, (h - s) // 2
    names = [n for n in FRAME_INPUTS if n in seq.channels]
    out = []
    for i in range(min(frames, len(seq))):
        f = seq.frame(i, channels=names, finite_gbuffers=False)
        t = {n: getattr(f, n)[..., y0:y0 + s, x0:x0 + s].numpy().astype(np.float32) for n in names}
        for n in FRAME_INPUTS:
            if n not in t:  # emission / specular_albedo absent: zeros give the torch result without them
                t[n] = np.zeros((1, 2 if n == "motion" else 3, s, s), np.float32)
        t["jitter"] = f.jitter.numpy().astype(np.float32)
        t["camera_to_world"] = f.camera.to_world.numpy().astype(np.float64)
        t["fov_x"] = f.camera.fov_x.numpy().astype(np.float64)
        out.append(t)
    return {"sequence": seq_dir.name, "width": s, "height": s, "crop": [x0, y0], "frames": out}


def encode_frames(frames: list[dict]) -> list[dict]:
    return [{n: {"dtype": str(a.dtype), "shape": list(a.shape), "b64": _b64(a)} for n, a in f.items()} for f in frames]


def decode_frames(frames: list[dict]) -> list[dict[str, np.ndarray]]:
    """Inverse of :func:`encode_frames` (the test feeds the Python onnxruntime exactly what the page feeds)."""
    return [{n: np.frombuffer(base64.b64decode(v["b64"]), dtype=v["dtype"]).reshape(v["shape"]) for n, v in f.items()}
            for f in frames]


def blob_glue(glue: str) -> str:
    """onnxruntime-web's emscripten glue, made importable from a ``blob:`` URL.

    The glue resolves ``new URL("ort-wasm-simd-threaded.wasm", import.meta.url)`` even when ``wasmBinary`` is given
    (it is then never fetched), and a blob URL is no valid base: "Failed to construct 'URL': Invalid URL". The page's
    own URL is a valid base, so ``import.meta.url`` is replaced by it (only single-threaded use: no workers)."""
    n = glue.count("import.meta.url")
    if n == 0:
        raise RuntimeError("onnxruntime-web glue without import.meta.url: check blob_glue against this version")
    return glue.replace("import.meta.url", "self.location.href")


def build_live(doc: dict, assets: Path) -> list[str]:
    """Write the live panel's scripts into ``assets``; returns their file names in load order."""
    from rtdenoise.denoise.svgf import Params

    seqs = doc.get("config", {}).get("sequences") or []
    if not seqs:
        raise ValueError("no sequence in the bench config")
    seq_dir = Path(seqs[0])
    dist = ort_dist()
    shutil.copy(dist / "ort.wasm.min.js", assets / "ort.wasm.min.js")
    _js_assign(assets / "ort_glue.js", "ORT_GLUE", blob_glue((dist / "ort-wasm-simd-threaded.mjs").read_text()))
    wasm = assets / "ort_wasm.js"
    wasm.write_text("window.ORT_WASM_B64 = \"" + _b64((dist / "ort-wasm-simd-threaded.wasm").read_bytes()) + "\";\n")
    data = live_inputs(seq_dir)
    p = Params()
    knobs = {}
    for k in SLIDERS:
        f = next(f for f in dataclasses.fields(Params) if f.name == k)
        knobs[k] = {"knob": k, "default": float(getattr(p, k)), "range": list(f.metadata["range"]),
                        "doc": f.metadata["doc"]}
    levels = tuple(sorted(doc.get("config", {}).get("live_levels") or LIVE_LEVELS))
    graphs = live_graphs(levels)
    import onnx

    meta = {m.key: m.value for m in onnx.load(str(graphs[levels[0]])).metadata_props}
    live = {**{k: v for k, v in data.items() if k != "frames"}, "frames": encode_frames(data["frames"]),
            "knobs": knobs, "levels": list(levels), "default_levels": min(max(int(p.levels), levels[0]), levels[-1]),
            "models": {str(n): _b64(path.read_bytes()) for n, path in graphs.items()},
            "all_knobs": {k: v["default"] for k, v in json.loads(meta["knobs"]).items()},
            "state_layout": json.loads(meta["state_layout"]), "state_map": json.loads(meta["state"]),
            "ort_version": json.loads((dist.parent / "package.json").read_text())["version"]}
    _js_assign(assets / "live_data.js", "LIVE", live)
    return ["ort.wasm.min.js", "ort_glue.js", "ort_wasm.js", "live_data.js"]
