"""``rtdenoise export CHECKPOINT --out model.onnx [--fp16] [--opset N]`` (classical filters: ``--method``)."""

from __future__ import annotations

import argparse
from pathlib import Path


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("checkpoint", nargs="?", type=Path, help="trained network: model.pt or a training checkpoint")
    p.add_argument("--method", choices=["svgf", "asvgf", "relax"], help="export a classical filter step instead")
    p.add_argument("--scale", type=int, default=1,
                   help="classical and the affinity network: output size = scale x input size, remodulated "
                        "there (default 1)")
    p.add_argument("--params", type=Path, help="classical filter params YAML (default: shipped defaults)")
    p.add_argument("--bake-params", action="store_true", help="classical: bake params as constants instead of graph inputs")
    p.add_argument("--out", type=Path, required=True, help="output .onnx file (written beside it under a temporary "
                   "name, renamed when complete)")
    p.add_argument("--overwrite", action="store_true", help="replace an existing --out file (without it, it is "
                   "refused)")
    p.add_argument("--fp16", action="store_true", help="float16 weights and I/O")
    p.add_argument("--opset", type=int, default=18, help="ONNX opset (default 18)")
    p.add_argument("--dynamo", action="store_true",
                   help="SVGF/A-SVGF: export through torch.export instead of TorchScript tracing (same graph, ~10x slower)")


def run(args: argparse.Namespace) -> int:
    from rtdenoise.errors import OutputExistsError

    if args.out.exists() and not args.overwrite:
        raise OutputExistsError(f"{args.out}: exists; give --overwrite to replace it, or choose another --out")
    if args.method:
        from .onnx_filters import export_filter

        path = export_filter(args.method, args.out, params=args.params, bake=args.bake_params, opset=args.opset,
                             fp16=args.fp16, dynamo=args.dynamo, scale=args.scale)
    else:
        if args.checkpoint is None:
            raise SystemExit("rtdenoise export: error: give a CHECKPOINT or --method")
        import torch

        from rtdenoise.models.infer import load_model

        from rtdenoise.models.affinity import AffinityDenoiser

        from .onnx_affinity import export_affinity
        from .onnx_network import export_network

        model = load_model(args.checkpoint)
        blob = torch.load(args.checkpoint, map_location="cpu", weights_only=False)
        train_cfg = (blob.get("meta") or {}).get("config") or blob.get("config")
        if isinstance(model, AffinityDenoiser):  # serves every scale: one graph per --scale
            path = export_affinity(model, args.out, scale=args.scale, opset=args.opset, fp16=args.fp16,
                                   train_config=train_cfg)
        else:
            path = export_network(model, args.out, opset=args.opset, fp16=args.fp16, train_config=train_cfg)
    print(f"exported {path} ({path.stat().st_size / 1024:.0f} KiB)")
    return 0
