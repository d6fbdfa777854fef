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
from rtdenoise.errors import ConfigError

log = logging.getLogger(__name__)


class RenderSpec(Strict):
    """A data set a config depends on: ``rtdenoise render CONFIG --out OUT``."""

    config: Path = Field(description="render config (configs/data/*.yaml)")
    out: Path = Field(description="folder the sequences are rendered into")


def render_config(config: str | Path, out: str | Path, scene: str | Path | None = None, shard: tuple[int, int] = (0, 1),
                  only: list[str] | None = None, variant: str | None = None, progress: bool = True,
                  overwrite: bool = False) -> dict:
    """Render a render config's sequences into ``out`` (``rtdenoise render``); returns the counts of
    :func:`~rtdenoise.data_gen.render.render_jobs` plus ``variant``, ``seconds`` and ``sequences``.

    Every sequence is built (scene families with their params, XML files loaded) before the first frame renders;
    the problems of all of them are one :class:`ConfigError`."""
    import time

    from .config import load_config

    cfg = load_config(config, scene)  # the schema first: a bad key is reported without starting Mitsuba
    unknown = sorted(set(only or ()) - {s.name for s in cfg.sequences})
    if unknown:
        raise ConfigError(f"--only {' '.join(unknown)}: no such sequence in {config} "
                          f"(it has {', '.join(s.name for s in cfg.sequences)})")
    from .mitsuba_env import init_mitsuba

    variant = init_mitsuba(variant)
    from .render import render_jobs

    jobs, problems = [], []
    for s in cfg.sequences:
        if only is None or s.name in only:
            try:
                jobs.append(s.job())
            except (ConfigError, FileNotFoundError) as e:
                problems.append(str(e))
    if problems:
        raise ConfigError(f"{config}: " + "; ".join(problems))
    t0 = time.perf_counter()
    counts = render_jobs(jobs, Path(out), shard, progress=progress, overwrite=overwrite)
    return {**counts, "variant": variant, "seconds": time.perf_counter() - t0, "sequences": len(jobs)}


def planned_folders(spec: RenderSpec) -> list[Path]:
    """The sequence folders ``rtdenoise render spec.config --out spec.out`` writes; a bad config is a ConfigError
    naming it (checked even when every folder already exists)."""
    from .config import load_config

    return [Path(spec.out) / s.name for s in load_config(spec.config).sequences]


def data_problems(specs: Iterable[RenderSpec], folders: Iterable[str | Path], key: str = "renders") -> list[str]:
    """Everything wrong with a config's data before any work: each ``renders:`` entry's config (missing, bad YAML,
    bad keys) and each listed sequence folder that does not exist and that no entry renders."""
    problems, planned = [], set()
    for k, spec in enumerate(specs):
        try:
            planned |= {p.resolve() for p in planned_folders(spec)}
        except ConfigError as e:
            problems.append(f"{key}.{k}.config: {e}")
    for p in folders:
        p = Path(p)
        if not (p / "sequence.json").exists() and p.resolve() not in planned:
            what = "no sequence.json" if p.is_dir() else "no such sequence folder"
            problems.append(f"{p}: {what}, and no {key}: entry renders it")
    return problems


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
