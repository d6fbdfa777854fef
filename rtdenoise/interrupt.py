"""Ctrl-C that native code never sees.

Python turns SIGINT into ``KeyboardInterrupt`` at the next bytecode of the main thread. A native library that
checks for signals inside a long call (Dr.Jit's kernel launches do) then receives that exception inside its own
C++ frames: it may consume it, re-raise it as its own error, or leave its state half torn down, which shows up as
a segfault later in the call or at exit. So :func:`install` (the CLI calls it once) records the signal, and
inside a :func:`deferred` block the record is all it does: the block's loop calls :func:`check` between work
items (frames) and stops at the next one. A second Ctrl-C inside a deferred block ends the process at once, exit
130 (temporary files are left, and the next run removes them). Outside a deferred block the first Ctrl-C raises
``KeyboardInterrupt`` as usual.
"""

from __future__ import annotations

import contextlib
import os
import signal
import sys
from collections.abc import Iterator

_requested = False  # the process's SIGINT record: set by the handler, read by check() and requested()
_deferring = 0  # depth of deferred() blocks on the main thread
_command = "rtdenoise"  # the command named in the interrupt message


def message(command: str) -> str:
    """The one line an interrupted command prints on stderr."""
    return (f"rtdenoise {command}: interrupted (files under their final names are complete; "
            f"docs/ARCHITECTURE.md \"Failure behaviour\")")


def _handler(signum, frame) -> None:
    global _requested
    if _deferring and _requested:  # the second Ctrl-C: do not wait for the work item
        print(message(_command), file=sys.stderr, flush=True)
        os._exit(130)
    _requested = True
    if not _deferring:
        raise KeyboardInterrupt


def install(command: str) -> None:
    """Route SIGINT through the recording handler (main thread only, as :func:`signal.signal` requires)."""
    global _command
    _command = command
    signal.signal(signal.SIGINT, _handler)


@contextlib.contextmanager
def deferred() -> Iterator[None]:
    """A block whose Ctrl-C is only recorded; the block calls :func:`check` between work items."""
    global _deferring
    _deferring += 1
    try:
        yield
    finally:
        _deferring -= 1


def requested() -> bool:
    """Whether SIGINT arrived since :func:`install`."""
    return _requested


def check() -> None:
    """Raise ``KeyboardInterrupt`` if SIGINT arrived: call between work items (frames, steps)."""
    if _requested:
        raise KeyboardInterrupt
