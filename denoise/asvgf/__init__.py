"""A-SVGF (Schied et al. 2018): SVGF's passes plus gradients (gradients.py) and the per-pixel-level a-trous
(adaptive_atrous.py); ``step`` wires them."""

import dataclasses

from ..svgf import GRAPH_INPUTS as _SVGF_INPUTS
from .params import ASVGFParams as Params, ASVGFState as State
from .step import channels, step

NAME = "asvgf"


def _exported_as(params) -> dict[str, str]:
    return {"exported_as": (
        "adaptive_levels=true: per-pixel level counts in the dense masked form (every a-trous level computed for "
        "all pixels; a pixel keeps level i's result where its count > i and is no tap of level i otherwise; equal "
        "to the torch step's compacted levels)" if params.adaptive_levels else
        "adaptive_levels=false: every surface pixel gets `levels` a-trous levels")}


# SVGF's graph inputs and the re-shaded previous samples (the gradients)
GRAPH_INPUTS = dataclasses.replace(_SVGF_INPUTS, frame=_SVGF_INPUTS.frame + ("reshade",), describe=_exported_as)
__all__ = ["NAME", "Params", "State", "channels", "step", "GRAPH_INPUTS"]
