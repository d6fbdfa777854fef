"""``rtdenoise info``: versions, Mitsuba variants, threads, the commands and where the shipped files are."""

from __future__ import annotations

import argparse
import importlib
import importlib.metadata as md
import platform

import torch

PACKAGES = ("torch", "kornia", "OpenEXR", "numpy", "mitsuba", "drjit", "onnxruntime", "onnx", "pydantic", "flip-evaluator", "pyoidn",
            "bpy")  # bpy: the dev and blender extras (render-blender)


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("--mitsuba", action="store_true", help="also try to load Mitsuba's llvm variant (slow first time)")


def run(args: argparse.Namespace) -> int:
    from rtdenoise import __version__
    from .cli import COMMANDS
    from .resources import CHECKPOINTS, CONFIGS

    print(f"rtdenoise {__version__} on Python {platform.python_version()}, {platform.machine()}")
    for p in PACKAGES:
        try:
            print(f"  {p:<16s} {md.version(p)}")
        except md.PackageNotFoundError:
            print(f"  {p:<16s} not installed")
    print(f"  torch threads    {torch.get_num_threads()}, cuda {torch.cuda.is_available()}")
    if args.mitsuba:
        import mitsuba as mi

        print(f"  mitsuba variants {mi.variants()}")
    print(f"  checkpoints      {CHECKPOINTS} ({len(list(CHECKPOINTS.glob('*.pt')))} .pt, "
          f"{len(list(CHECKPOINTS.glob('*.onnx')))} .onnx)")
    print(f"  configs          {CONFIGS}")
    print("commands: " + ", ".join(COMMANDS))
    return 0
