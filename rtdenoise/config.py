"""The one config loader: YAML files validated by pydantic schemas whose unknown or mistyped keys are errors that
name the file and the key. Every stage's schema derives from :class:`Strict`; every config file is read with
:func:`load_config`.

    cfg = load_config("configs/train/x1.yaml", ["optim.lr=1e-3"], schema=TrainConfig)
"""

from __future__ import annotations

from pathlib import Path
from typing import Any, Callable, TypeVar

import yaml
from pydantic import BaseModel, ConfigDict, ValidationError

from .errors import ConfigError

M = TypeVar("M", bound=BaseModel)


class Strict(BaseModel):
    """A pydantic schema that refuses unknown keys (``extra="forbid"``)."""

    model_config = ConfigDict(extra="forbid")


def read_yaml(path: str | Path) -> Any:
    """The parsed YAML document of ``path``; a missing file or bad YAML is a :class:`ConfigError` naming it."""
    path = Path(path)
    try:
        return yaml.safe_load(path.read_text())
    except FileNotFoundError:
        raise ConfigError(f"{path}: no such config file") from None
    except IsADirectoryError:
        raise ConfigError(f"{path}: is a folder, expected a YAML config file") from None
    except yaml.YAMLError as e:
        raise ConfigError(f"{path}: not valid YAML ({e})") from None


def set_dotted(d: dict, dotted: str, value: Any) -> None:
    """``d["a"]["b"] = value`` for ``dotted == "a.b"``, creating sections; a key through a non-section is an error."""
    keys = dotted.split(".")
    for k in keys[:-1]:
        d = d.setdefault(k, {})
        if not isinstance(d, dict):
            raise ConfigError(f"--set {dotted}: {k!r} is not a section")
    d[keys[-1]] = value


def apply_overrides(raw: dict, overrides: list[str] | tuple[str, ...]) -> dict:
    """Apply ``key.sub=value`` overrides (values parsed as YAML) to a raw config mapping, in place."""
    for o in overrides:
        if "=" not in o:
            raise ConfigError(f"--set {o!r}: expected key=value")
        k, v = o.split("=", 1)
        set_dotted(raw, k.strip(), yaml.safe_load(v))
    return raw


def validation_message(e: ValidationError, label: Callable[[list], list] | None = None) -> str:
    """One line per pydantic error, ``dotted.key: message``; ``label`` may rewrite a location (e.g. add a name)."""
    lines = []
    for err in e.errors():
        loc = list(err["loc"])
        if label is not None:
            loc = label(loc)
        lines.append(f"{'.'.join(str(x) for x in loc)}: {err['msg']}")
    return "; ".join(lines)


def validate_config(raw: Any, schema: type[M], path: str | Path, label: Callable[[list], list] | None = None) -> M:
    """``schema.model_validate(raw)`` with errors turned into one :class:`ConfigError` that names the file."""
    try:
        return schema.model_validate(raw)
    except ValidationError as e:
        raise ConfigError(f"{path}: {validation_message(e, label)}") from None
    except ValueError as e:
        raise ConfigError(f"{path}: {e}") from None


def load_config(path: str | Path, overrides: list[str] | tuple[str, ...] = (), *, schema: type[M]) -> M:
    """Read the YAML config ``path``, apply ``key.sub=value`` overrides, validate it against ``schema``."""
    raw = read_yaml(path)
    if raw is None:
        raw = {}
    if not isinstance(raw, dict):
        raise ConfigError(f"{path}: expected a mapping of keys, got {type(raw).__name__}")
    apply_overrides(raw, overrides)
    return validate_config(raw, schema, path)


def dump_config(cfg: BaseModel) -> str:
    """The resolved config as YAML (saved beside every run)."""
    return yaml.safe_dump(cfg.model_dump(mode="json"), sort_keys=False)
