"""Bit-identity check for refactors: a sha256 of every method's outputs on real sequences, and its knob gradients.

    rtdenoise render configs/data/smoke.yaml --out out/data/smoke                  # seconds: smoke_x1, smoke_x2
    python benchmarks/output_hashes.py out/data/smoke/* --json before.json          # at the base commit
    python benchmarks/output_hashes.py out/data/smoke/* --compare before.json       # after the change

Per method and sequence: the sha256 of the output tensors' bytes, frame after frame (``Denoiser.run_sequence``,
float32, each method with its shipped defaults); ``asvgf-fixed`` is A-SVGF with ``adaptive_levels: false``. With
``--grad-frames N`` (default 4) also the gradient of sum_t mean(output_t) over the first N frames with respect
to every knob (BPTT through all of them), on the sequences no larger than ``--grad-max-pixels``. ``--compare``
exits non-zero unless every hash is the same and every gradient is within ``--atol`` (1e-6, relative to
max(1, |g|)) of the recorded one.
"""

from __future__ import annotations

import argparse
import hashlib
import json
import sys
from pathlib import Path

import torch

from rtdenoise.denoise.runner import Denoiser
from rtdenoise.sequence import Sequence

METHODS = {"bilateral": {}, "svgf": {}, "asvgf": {}, "asvgf-fixed": {"adaptive_levels": False}, "relax": {}}


def denoiser(name: str) -> Denoiser:
    from rtdenoise.denoise import method as method_module

    base = name.split("-")[0]
    return Denoiser(base, method_module(base).Params().replace(**METHODS[name]) if METHODS[name] else None)


def output_hash(den: Denoiser, seq: Sequence) -> str:
    h = hashlib.sha256()
    for _, out, _ in den.run_sequence(seq):
        h.update(out.contiguous().numpy().tobytes())
    return h.hexdigest()


def knob_gradients(den: Denoiser, seq: Sequence, frames: int) -> dict[str, float]:
    names = den.channels(seq)
    fs = []
    for i in range(min(frames, len(seq))):
        f = seq.frame(i, channels=names, finite_gbuffers=False)
        f.extras.update(seq.frame_extras())
        fs.append(f)
    outputs, _ = den(fs)
    sum(o.mean() for o in outputs).backward()
    return {k: float(p.grad) if p.grad is not None else 0.0 for k, p in den.knobs.items()}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("sequences", nargs="+", type=Path)
    ap.add_argument("--methods", nargs="+", default=list(METHODS), choices=list(METHODS))
    ap.add_argument("--grad-frames", type=int, default=4)
    ap.add_argument("--grad-max-pixels", type=int, default=64 * 64)
    ap.add_argument("--json", type=Path, help="write the hashes and gradients here")
    ap.add_argument("--compare", type=Path, help="compare with a file written by --json")
    ap.add_argument("--atol", type=float, default=1e-6)
    a = ap.parse_args(argv)
    torch.set_num_threads(1)
    result: dict[str, dict] = {}
    for path in a.sequences:
        if not (path / "sequence.json").exists():
            continue
        seq = Sequence(path)
        w, h = seq.meta.input_size
        for name in a.methods:
            key = f"{name} {path.name}"
            entry = {"output_sha256": output_hash(denoiser(name), seq)}
            if a.grad_frames > 0 and w * h <= a.grad_max_pixels:
                entry["gradients"] = knob_gradients(denoiser(name), seq, a.grad_frames)
            result[key] = entry
            print(f"{key:40s} {entry['output_sha256']}" + ("  (+ gradients)" if "gradients" in entry else ""),
                  flush=True)
    if a.json:
        a.json.write_text(json.dumps(result, indent=1, sort_keys=True))
    if a.compare:
        want = json.loads(a.compare.read_text())
        bad = []
        for key, entry in result.items():
            if key not in want:
                bad.append(f"{key}: not in {a.compare}")
                continue
            if entry["output_sha256"] != want[key]["output_sha256"]:
                bad.append(f"{key}: output hash differs")
            for k, g in entry.get("gradients", {}).items():
                g0 = want[key].get("gradients", {}).get(k)
                if g0 is None or abs(g - g0) > a.atol * max(1.0, abs(g0)):
                    bad.append(f"{key}: d/d{k} {g!r} vs {g0!r}")
        print(f"compared {len(result)} method/sequence pairs with {a.compare}: "
              + ("all identical" if not bad else f"{len(bad)} differences"))
        for b in bad:
            print("  " + b)
        return 1 if bad else 0
    return 0


if __name__ == "__main__":
    sys.exit(main())
