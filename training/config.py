"""Training configuration: YAML validated by pydantic. Unknown or mistyped keys are errors that name the key;
every option has one name and a default; the resolved config is saved with each run (``run_dir/config.yaml``)."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Literal, Union

from pydantic import Discriminator, Field, Tag

from rtdenoise import config as core_config
from rtdenoise.config import Strict, dump_config  # noqa: F401  (dump_config: the training stage's writer)
from rtdenoise.data_gen.missing import RenderSpec
from rtdenoise.models.config import AffinityConfig, ModelConfig

from .losses import LossConfig


class DataConfig(Strict):
    train: list[Path] = Field(description="training sequence folders (one scale)")
    val: list[Path] = Field(default_factory=list, description="validation sequence folders (never trained on)")
    test: list[Path] = Field(default_factory=list, description="test sequence folders: scored and logged with val "
                             "(kind test/NAME), never trained on and never used to pick a checkpoint")
    renders: list[RenderSpec] = Field(default_factory=list, description="data sets to render (`rtdenoise render "
                                      "CONFIG --out OUT`) when sequences listed in train/val under OUT are missing")
    clip_frames: int = Field(4, ge=1, description="K: frames per clip backpropagated through (truncated BPTT)")
    warmup_frames: int = Field(0, ge=0, description="frames run before each clip without gradients (history warm-up)")
    crop: int | None = Field(64, ge=8, description="square crop in output pixels; null: whole frames")
    batch: int = Field(4, ge=1)
    workers: int = Field(0, ge=0, description="DataLoader worker processes")
    augment: bool = True
    exposure: float = Field(1.0, ge=0, description="exposure augmentation: gain 2^U(-x, x)")


class OptimConfig(Strict):
    lr: float = Field(2e-3, gt=0)
    weight_decay: float = Field(0.0, ge=0)
    steps: int = Field(1000, ge=1)
    warmup_steps: int = Field(0, ge=0, description="linear learning-rate warm-up")
    schedule: Literal["cosine", "constant"] = "cosine"
    grad_clip: float = Field(1.0, gt=0, description="max gradient norm")
    stall_steps: int = Field(20, ge=0, description="stop with an error after this many consecutive steps whose "
                             "gradient is exactly zero (a collapsed network, e.g. a saturated kernel softmax after "
                             "too large an lr); 0: never")


class RunConfig(Strict):
    out: Path = Field(Path("runs/train"), description="run folder: checkpoints, logs, config.yaml")
    seed: int = 0
    checkpoint_every: int = Field(200, ge=1)
    val_every: int = Field(200, ge=1)
    log_every: int = Field(10, ge=1)
    tensorboard: bool = True
    threads: int | None = Field(None, ge=1, description="torch intra-op threads (default: torch's choice)")
    init: Path | None = Field(None, description="start from these weights (model.pt or checkpoint); fresh optimiser "
                              "and schedule: fine-tuning / a second training phase")
    stop_after: int | None = Field(None, ge=1, description="stop after this many steps of this invocation "
                                   "(checkpointed; continue with --resume): time-sliced training")


def _arch(v) -> str:
    return (v.get("arch") if isinstance(v, dict) else getattr(v, "arch", None)) or "unet"


# ``model:`` is the U-Net/KPN (no ``arch`` key, today's configs) or, with ``arch: affinity``, the affinity network
AnyModelConfig = Annotated[Union[Annotated[ModelConfig, Tag("unet")], Annotated[AffinityConfig, Tag("affinity")]],
                           Discriminator(_arch)]


class TrainConfig(Strict):
    model: AnyModelConfig = Field(default_factory=ModelConfig)
    data: DataConfig
    loss: LossConfig = Field(default_factory=LossConfig)
    optim: OptimConfig = Field(default_factory=OptimConfig)
    run: RunConfig = Field(default_factory=RunConfig)


def load_config(path: str | Path, overrides: list[str] | tuple[str, ...] = (), schema=TrainConfig):
    """Load a training (or, with ``schema``, any stage's) YAML config with ``key.sub=value`` overrides."""
    return core_config.load_config(path, overrides, schema=schema)
