"""Ctrl-C that a native call cannot swallow.

Python turns SIGINT into ``KeyboardInterrupt`` at the next bytecode of the main thread; a native library that
checks for signals inside a long call (Dr.Jit's kernel launches do) may consume that exception or re-raise it as its
own error. :func:`install` (the CLI calls it once) also records the signal, so loops that call :func:`check`
between work items stop at the next one, and the CLI reports an interrupt even where a library swallowed it.
"""

from __future__ import annotations

import signal

_requested = False  # the process's SIGINT record: set by the handler, read by check() and requested()


def _handler(signum, frame) -> None:
    global _requested
    _requested = True
    raise KeyboardInterrupt


def install() -> None:
    """Route SIGINT through the recording handler (main thread only, as :func:`signal.signal` requires)."""
    signal.signal(signal.SIGINT, _handler)


def requested() -> bool:
    """Whether SIGINT arrived since :func:`install`."""
    return _requested


def check() -> None:
    """Raise ``KeyboardInterrupt`` if SIGINT arrived: call between work items (frames, steps)."""
    if _requested:
        raise KeyboardInterrupt
