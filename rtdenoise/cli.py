"""The one CLI: ``rtdenoise {render, validate, denoise, eval, train, tune, export, bench, info}``.

Each subcommand lives in the stage that owns it as a module with ``add_arguments(parser)`` and ``run(args) -> int``.
A subcommand whose stage is not built yet says so and exits 2.
"""

from __future__ import annotations

import argparse
import importlib
import logging
import sys

# subcommand -> (module implementing it, one-line help)
COMMANDS: dict[str, tuple[str, str]] = {
    "render": ("rtdenoise.data_gen.cli", "render noisy/reference sequences with Mitsuba 3 from a config"),
    "validate": ("rtdenoise.validate", "check a sequence folder against format v1; exit 1 on a problem"),
    "denoise": ("rtdenoise.methods", "run a denoiser (classical, neural or ONNX) over a sequence"),
    "eval": ("rtdenoise.evaluate", "score a denoiser output folder against a sequence's references"),
    "train": ("rtdenoise.training.cli", "train the recurrent denoise+upscale network from a YAML config"),
    "tune": ("rtdenoise.training.tune_cli", "tune a classical filter's parameters by gradient descent"),
    "export": ("rtdenoise.export.cli", "export a network or a classical filter step to ONNX"),
    "bench": ("rtdenoise.bench", "measure every method's cost and quality side by side; HTML report"),
    "info": ("rtdenoise.info", "print versions, Mitsuba variants, torch threads, what is built"),
}


def _load(name: str):
    module, _ = COMMANDS[name]
    try:
        return importlib.import_module(module)
    except ModuleNotFoundError as e:
        if e.name and (e.name == module or module.startswith(e.name + ".")):
            return None
        raise


def build_parser() -> tuple[argparse.ArgumentParser, dict]:
    parser = argparse.ArgumentParser(prog="rtdenoise", description=__doc__.splitlines()[0])
    parser.add_argument("-v", "--verbose", action="store_true", help="debug logging")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    modules = {}
    for name, (_, help_) in COMMANDS.items():
        mod = _load(name)
        p = sub.add_parser(name, help=help_ + ("" if mod else " [not built yet]"), description=help_)
        if mod is not None:
            mod.add_arguments(p)
        else:
            p.add_argument("rest", nargs=argparse.REMAINDER, help=argparse.SUPPRESS)
        modules[name] = mod
    return parser, modules


def main(argv: list[str] | None = None) -> int:
    parser, modules = build_parser()
    args = parser.parse_args(argv)
    logging.basicConfig(level=logging.DEBUG if args.verbose else logging.INFO, format="%(levelname)s %(name)s: %(message)s")
    if args.command is None:
        parser.print_help()
        return 2
    mod = modules[args.command]
    if mod is None:
        print(f"rtdenoise {args.command}: not built yet (see the open issues); nothing was done", file=sys.stderr)
        return 2
    from .errors import ConfigError, FormatError, TrainingCollapsed

    try:
        return int(mod.run(args) or 0)
    except (FormatError, ConfigError, FileNotFoundError, TrainingCollapsed) as e:
        # bad input at the edge: one line that names the file/key, no traceback
        print(f"rtdenoise {args.command}: error: {e}", file=sys.stderr)
        return 1


if __name__ == "__main__":
    sys.exit(main())
