"""Writes that are never seen half done (docs/ARCHITECTURE.md "Failure behaviour").

A file is written to a temporary sibling (``NAME.tmp<pid>``) and renamed into place with ``os.replace``; a folder
of results (a denoiser output, a bench) is built as ``NAME.partial`` beside its final name and moved there when
complete (:class:`StagedFolder`). A killed writer leaves at most a temporary sibling, which the next run removes;
a file or folder under its final name is always whole.

    with StagedFolder(out, overwrite=args.overwrite, what="denoiser output") as work:
        ...  # write into work; on success it becomes out, on an exception it is removed
"""

from __future__ import annotations

import glob
import json
import os
import re
import shutil
from contextlib import contextmanager
from pathlib import Path
from typing import Any, Iterator

from .errors import OutputExistsError


def write_bytes_atomic(path: str | os.PathLike, data: bytes) -> None:
    """Write ``data`` to ``path`` through a temporary sibling and a rename."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(path.name + f".tmp{os.getpid()}")
    tmp.write_bytes(data)
    os.replace(tmp, path)


def write_text_atomic(path: str | os.PathLike, text: str) -> None:
    write_bytes_atomic(path, text.encode())


def write_json_atomic(path: str | os.PathLike, obj: Any) -> None:
    write_text_atomic(path, json.dumps(obj, indent=1))


def pid_alive(pid: int) -> bool:
    """Whether process ``pid`` is running (a temporary file named after a dead one is stale)."""
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return True


def describe_folder(path: Path) -> str:
    """A few words on what a results folder holds, for the message that refuses to write over it."""
    run = path / "run.json"
    if run.is_file():
        try:
            r = json.loads(run.read_text())
            n = r.get("frames", len((r.get("timings") or {}).get("ms_per_frame", [])))
            return f"a denoiser output (run.json: method {r.get('method')!r}, {n} frames)"
        except (ValueError, AttributeError):
            pass
    if (path / "results.json").is_file():
        return "a bench result (results.json)"
    names = sorted(p.name for p in path.iterdir())
    return f"{len(names)} entries ({', '.join(names[:4])}{', ...' if len(names) > 4 else ''})"


def is_empty_folder(path: Path) -> bool:
    return path.is_dir() and not any(path.iterdir())


class StagedFolder:
    """A results folder built beside its final name and moved into place when complete.

    ``final`` that exists and is not empty is refused (:class:`OutputExistsError`, saying what is there) unless
    ``overwrite``; it is then replaced only when the new folder is complete. A ``NAME.partial`` left by a killed
    run is removed on start; an exception (Ctrl-C included) removes the partial folder, so a failed run leaves
    nothing behind.
    """

    def __init__(self, final: str | os.PathLike, overwrite: bool = False, what: str = "output"):
        self.final = Path(final)
        self.overwrite = overwrite
        self.what = what
        self.partial = self.final.with_name(self.final.name + ".partial")
        self._old = self.final.with_name(self.final.name + ".old")

    def check(self) -> None:
        """Refuse ``final`` before any work starts: a file, or a folder with something in it (without overwrite)."""
        if self._old.is_dir() and not self.final.exists():  # killed between the two renames of a commit
            os.replace(self._old, self.final)
        if self.final.exists() and not self.final.is_dir():
            raise OutputExistsError(f"{self.final}: is a file; the {self.what} goes into a folder (choose another --out)")
        if self.final.is_dir() and not is_empty_folder(self.final) and not self.overwrite:
            raise OutputExistsError(f"{self.final}: holds {describe_folder(self.final)}; give --overwrite to replace "
                                    f"it with this {self.what}, or choose another --out")

    def open(self) -> Path:
        self.check()
        for stale in (self.partial, self._old):
            if stale.exists():
                shutil.rmtree(stale)
        self.partial.mkdir(parents=True)
        return self.partial

    def commit(self) -> Path:
        if self.final.exists():
            os.replace(self.final, self._old)  # a folder cannot be replaced by a rename while it exists
            os.replace(self.partial, self.final)
            shutil.rmtree(self._old)
        else:
            os.replace(self.partial, self.final)
        return self.final

    def abandon(self) -> None:
        shutil.rmtree(self.partial, ignore_errors=True)

    def __enter__(self) -> Path:
        return self.open()

    def __exit__(self, exc_type, exc, tb) -> None:
        if exc_type is None:
            self.commit()
        else:
            self.abandon()


@contextmanager
def staged_file(path: str | os.PathLike) -> Iterator[Path]:
    """A temporary sibling of ``path`` (same suffix: writers that pick the format from it keep working) that is
    renamed to ``path`` when the block completes, and removed when it raises."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    # NAME.tmp<pid>SUFFIX, and what a writer derives from it (NAME.tmp<pid>.opt.onnx of the ONNX optimiser)
    own = re.compile(rf"{re.escape(path.stem)}\.tmp(\d+)(\..*)?{re.escape(path.suffix)}")
    for stale in path.parent.glob(f"{glob.escape(path.stem)}.tmp*{glob.escape(path.suffix)}"):
        m = own.fullmatch(stale.name)
        if m and not pid_alive(int(m.group(1))):  # left by a killed writer
            stale.unlink(missing_ok=True)
    tmp = path.with_name(f"{path.stem}.tmp{os.getpid()}{path.suffix}")
    try:
        yield tmp
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise
    os.replace(tmp, path)
