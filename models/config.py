"""Model configuration: one named option each, with its default (OIDN's training/config.py style)."""

from __future__ import annotations

from typing import Literal

from pydantic import BaseModel, ConfigDict, Field

# G-buffer inputs the network can take (each optional: a diffuse-only model drops the specular ones).
MODEL_INPUTS = ("albedo", "specular_albedo", "normal", "depth", "roughness", "motion", "emission", "jitter")

# Width of each size: (low-res feature width, full-res U-Net widths level 1/2/3). Chosen so that MAC per output
# pixel lands near the targets stated in docs/MODELS.md (tiny <= 30k).
SIZES: dict[str, tuple[int, tuple[int, int, int]]] = {
    "tiny": (16, (12, 24, 32)),
    "small": (24, (24, 40, 56)),
    "base": (32, (32, 64, 96)),
}


class ModelConfig(BaseModel):
    model_config = ConfigDict(extra="forbid")

    size: Literal["tiny", "small", "base"] = Field("tiny", description="width preset, see SIZES")
    scale: float = Field(1.0, ge=1.0, le=3.0, description="output / input per axis (1, 1.3, 1.5, 1.7, 2, 3)")
    inputs: list[str] = Field(default_factory=lambda: ["albedo", "normal", "depth", "motion", "jitter"],
                              description=f"G-buffers fed to the network, from {MODEL_INPUTS}")
    output: Literal["kpn", "direct"] = Field("kpn", description="kpn: per-pixel blend of warped history and "
                                             "upsampled input candidates; direct: predict the colour")
    recurrent: bool = Field(True, description="feed the warped previous output back")
    hidden: int = Field(4, ge=0, description="channels of an explicit recurrent state tensor (0: none)")

    def widths(self) -> tuple[int, tuple[int, int, int]]:
        return SIZES[self.size]

    def model_post_init(self, __context) -> None:
        bad = [i for i in self.inputs if i not in MODEL_INPUTS]
        if bad:
            raise ValueError(f"model.inputs: unknown {bad}; choose from {list(MODEL_INPUTS)}")
