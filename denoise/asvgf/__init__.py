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


def _gradient_inputs(params) -> tuple[tuple[str, ...], tuple[str, ...]]:
    """The temporal gradients' buffer: ``gradient_samples`` (forward_gradients, the default; optional: zeros mean no
    gradient sample this frame, lambda 0, as the torch step without them), else ``reshade`` (required)."""
    return (("gradient_samples",), ("gradient_samples",)) if params.forward_gradients else (("reshade",), ())


# SVGF's graph inputs and the gradients' buffer
GRAPH_INPUTS = dataclasses.replace(_SVGF_INPUTS, describe=_exported_as, extra=_gradient_inputs)
__all__ = ["NAME", "Params", "State", "channels", "step", "GRAPH_INPUTS"]
