"""Render-if-missing: the data sets a training, tuning or bench config lists, rendered when their sequence folders
are absent (a render config and its seeds rebuild them bit-identically, docs/DATA.md "Scale-out and resume").

    render_missing([RenderSpec(config="configs/data/val96.yaml", out="out/data/val96")], folders)
"""

from __future__ import annotations

import logging
from pathlib import Path
from typing import Iterable

from pydantic import Field

from rtdenoise.config import Strict

log = logging.getLogger(__name__)


class RenderSpec(Strict):
    """A data set a config depends on: ``rtdenoise render CONFIG --out OUT``."""

    config: Path = Field(description="render config (configs/data/*.yaml)")
    out: Path = Field(description="folder the sequences are rendered into")


def render_config(config: str | Path, out: str | Path, scene: str | Path | None = None, shard: tuple[int, int] = (0, 1),
                  only: list[str] | None = None, variant: str | None = None, progress: bool = True) -> dict:
    """Render a render config's sequences into ``out`` (``rtdenoise render``); returns the counts of
    :func:`~rtdenoise.data_gen.render.render_jobs` plus ``variant``, ``seconds`` and ``sequences``."""
    import time

    from .mitsuba_env import init_mitsuba

    variant = init_mitsuba(variant)
    from .config import load_config
    from .render import render_jobs

    cfg = load_config(config, scene)
    jobs = [s.job() for s in cfg.sequences if only is None or s.name in only]
    t0 = time.perf_counter()
    counts = render_jobs(jobs, Path(out), shard, progress=progress)
    return {**counts, "variant": variant, "seconds": time.perf_counter() - t0, "sequences": len(jobs)}


def render_missing(specs: Iterable[RenderSpec], folders: Iterable[str | Path], progress: bool = True) -> None:
    """Render every spec whose ``out`` should hold one of ``folders`` that has no ``sequence.json`` yet; a folder
    that is still missing afterwards (no spec produces it) is a :class:`FileNotFoundError` naming it."""
    missing = [Path(p) for p in folders if not (Path(p) / "sequence.json").exists()]
    for spec in specs:
        todo = [p for p in missing if p.parent.resolve() == Path(spec.out).resolve()]
        if todo:
            log.info("rendering %s into %s (%d sequences missing)", spec.config, spec.out, len(todo))
            render_config(spec.config, spec.out, progress=progress)
    still = [str(p) for p in missing if not (p / "sequence.json").exists()]
    if still:
        raise FileNotFoundError(f"sequence folders {still} do not exist and no renders: entry produces them")
