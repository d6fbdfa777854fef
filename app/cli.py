"""The one CLI: ``rtdenoise {render, render-blender, import, validate, denoise, eval, train, tune, export, bench, info}``.

Each subcommand is a module with ``add_arguments(parser)`` and ``run(args) -> int``; the stage that owns the work
defines it (``rtdenoise.data_gen.cli`` for render, ``rtdenoise.training.cli`` for train, ...), the front-end the
ones that span stages (denoise, bench, info). Modules are imported when the parser is built, and each keeps its
heavy imports (Mitsuba, onnxruntime) inside ``run`` so that ``rtdenoise --help`` stays fast.

Failures at the edge are one line on stderr: bad input, a bad config or a refused write (``rtdenoise.errors``
``USER_ERRORS``) exit 1; Ctrl-C exits 130. ``--debug`` shows the traceback instead.
"""

from __future__ import annotations

import argparse
import importlib
import logging
import sys

# subcommand -> (module implementing it, one-line help)
COMMANDS: dict[str, tuple[str, str]] = {
    "render": ("rtdenoise.data_gen.cli", "render noisy/reference sequences with Mitsuba 3 from a config"),
    "render-blender": ("rtdenoise.data_gen.blender_render", "render a Blender animation with Cycles into a format-v1 sequence"),
    "import": ("rtdenoise.data_gen.exr_import", "convert a folder of Cycles multilayer EXRs + a camera file into format v1"),
    "validate": ("rtdenoise.validate", "check a sequence folder against format v1; exit 1 on a problem"),
    "denoise": ("rtdenoise.app.methods", "run a denoiser (classical, neural or ONNX) over a sequence"),
    "eval": ("rtdenoise.evaluate", "score a denoiser output folder against a sequence's references"),
    "train": ("rtdenoise.training.cli", "train the recurrent denoise+upscale network from a YAML config"),
    "tune": ("rtdenoise.training.tune_cli", "tune a classical filter's parameters by gradient descent"),
    "export": ("rtdenoise.export.cli", "export a network or a classical filter step to ONNX"),
    "bench": ("rtdenoise.app.bench", "measure every method's cost and quality side by side; HTML report"),
    "info": ("rtdenoise.app.info", "print versions, Mitsuba variants, torch threads, the commands"),
}


def command_module(name: str):
    """The module implementing subcommand ``name``."""
    return importlib.import_module(COMMANDS[name][0])


def build_parser() -> tuple[argparse.ArgumentParser, dict]:
    parser = argparse.ArgumentParser(prog="rtdenoise", description=__doc__.splitlines()[0])
    parser.add_argument("-v", "--verbose", action="store_true", help="debug logging")
    parser.add_argument("--debug", action="store_true", help="show the traceback of an error or interruption")
    common = argparse.ArgumentParser(add_help=False)  # --debug after the subcommand too
    common.add_argument("--debug", action="store_true", default=argparse.SUPPRESS,
                        help="show the traceback of an error or interruption")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    modules = {}
    for name, (_, help_) in COMMANDS.items():
        mod = command_module(name)
        mod.add_arguments(sub.add_parser(name, help=help_, description=help_, parents=[common]))
        modules[name] = mod
    return parser, modules


def main(argv: list[str] | None = None) -> int:
    parser, modules = build_parser()
    args = parser.parse_args(argv)
    logging.basicConfig(level=logging.DEBUG if args.verbose else logging.INFO, format="%(levelname)s %(name)s: %(message)s")
    if args.command is None:
        parser.print_help()
        return 2
    from rtdenoise import interrupt
    from rtdenoise.errors import USER_ERRORS

    interrupt.install(args.command)
    try:
        rc = int(modules[args.command].run(args) or 0)
        # a Ctrl-C that a native call consumed (interrupt.py) still ends as one
        return _report_interrupt(args.command) if interrupt.requested() and not args.debug else rc
    except USER_ERRORS as e:
        if args.debug:
            raise
        # bad input at the edge: one line that names the file/key, no traceback
        print(f"rtdenoise {args.command}: error: {e}", file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        if args.debug:
            raise
        return _report_interrupt(args.command)
    except Exception as e:
        if args.debug or not (_interrupted(e) or interrupt.requested()):
            raise
        return _report_interrupt(args.command)


def _interrupted(e: BaseException | None) -> bool:
    """A Ctrl-C that a library re-raised as its own error (Dr.Jit's loops raise RuntimeError from it)."""
    seen = set()
    while e is not None and id(e) not in seen:
        if isinstance(e, KeyboardInterrupt):
            return True
        seen.add(id(e))
        e = e.__cause__ or e.__context__
    return False


def _report_interrupt(command: str) -> int:
    from rtdenoise import interrupt

    print(interrupt.message(command), file=sys.stderr)
    return 130


if __name__ == "__main__":
    sys.exit(main())
