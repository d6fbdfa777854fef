"""Running and storing trained networks: the model file format and the per-sequence inference loop."""

from __future__ import annotations

import os
from pathlib import Path
from typing import Iterator

import torch

from rtdenoise.sequence import Sequence

from .affinity import CHANNELS as AFFINITY_CHANNELS, GRADIENT_CHANNELS, OPTIONAL_CHANNELS as AFFINITY_OPTIONAL, AffinityDenoiser
from .config import AffinityConfig, ModelConfig, model_config_of
from .network import RecurrentDenoiser

MODEL_FORMAT = "rtdenoise-model"


def build_model(cfg: ModelConfig | AffinityConfig) -> RecurrentDenoiser | AffinityDenoiser:
    """The network a model config describes (``arch: affinity``: the affinity filter network)."""
    return AffinityDenoiser(cfg) if isinstance(cfg, AffinityConfig) else RecurrentDenoiser(cfg)


def serves_scale(cfg: ModelConfig | AffinityConfig, scale: float) -> bool:
    """Whether a model runs at this output / input scale (the affinity network: every scale)."""
    return isinstance(cfg, AffinityConfig) or abs(scale - cfg.scale) <= 1e-6


def model_channels(cfg: ModelConfig | AffinityConfig) -> list[str]:
    """The input channels a model needs (only these and :func:`optional_channels` are loaded)."""
    if isinstance(cfg, AffinityConfig):
        return [c for c in AFFINITY_CHANNELS if c not in AFFINITY_OPTIONAL]
    base = ["color", "albedo", "emission", "depth", "motion"]
    return list(dict.fromkeys(base + [i for i in cfg.inputs if i != "jitter"]))


def optional_channels(cfg: ModelConfig | AffinityConfig) -> list[str]:
    """Channels a model reads where a sequence has them: the affinity network's ``specular_albedo`` (demodulation
    by the diffuse albedo alone without it) and ``reshade`` (lambda 0 without)."""
    if not isinstance(cfg, AffinityConfig):
        return []
    return list(AFFINITY_OPTIONAL) + (list(GRADIENT_CHANNELS) if cfg.gradient_input else [])


def sequence_channels(cfg: ModelConfig | AffinityConfig, seq: Sequence) -> list[str]:
    """What a model loads from ``seq``: :func:`model_channels` and those of :func:`optional_channels` it has."""
    return model_channels(cfg) + [c for c in optional_channels(cfg) if seq.has(c)]


def save_model(path: Path, model: RecurrentDenoiser | AffinityDenoiser, meta: dict | None = None) -> None:
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(path.name + ".tmp")  # written whole, then renamed: a killed run never leaves half a model
    torch.save({"format": MODEL_FORMAT, "version": 1, "model_config": model.cfg.model_dump(mode="json"),
                "state_dict": model.state_dict(), "meta": meta or {}}, tmp)
    os.replace(tmp, path)


def load_model(path: str | Path, map_location: str = "cpu") -> RecurrentDenoiser | AffinityDenoiser:
    """Load a model file (``model.pt``) or a training checkpoint."""
    from rtdenoise.errors import FormatError

    path = Path(path)
    if not path.exists():
        raise FileNotFoundError(f"{path}: no such model file")
    blob = torch.load(path, map_location=map_location, weights_only=False)
    if blob.get("format") == MODEL_FORMAT:
        cfg, sd = model_config_of(blob["model_config"]), blob["state_dict"]
    elif "model" in blob and "config" in blob:  # a training checkpoint
        cfg, sd = model_config_of(blob["config"]["model"]), blob["model"]
    else:
        raise FormatError(f"{path}: neither an rtdenoise model file nor a training checkpoint")
    m = build_model(cfg)
    m.load_state_dict(sd)
    return m.eval()


@torch.no_grad()
def run_sequence(model: RecurrentDenoiser | AffinityDenoiser, seq: Sequence, device: str | torch.device = "cpu") -> Iterator[torch.Tensor]:
    """Yield the output (1, 3, Ho, Wo) of every frame, carrying the recurrent state."""
    missing = [c for c in model_channels(model.cfg) if not seq.has(c)]
    if missing:
        raise ValueError(f"{seq.path}: the model needs channels {missing}")
    if not serves_scale(model.cfg, seq.meta.scale):
        raise ValueError(f"{seq.path}: sequence scale {seq.meta.scale}, model scale {model.cfg.scale}")
    state = None
    for f in seq.frames(channels=sequence_channels(model.cfg, seq)):
        out, state = model(f.to(device), state, seq.meta.output_size)
        yield out.float().cpu()
