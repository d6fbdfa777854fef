"""ReLAX (NVIDIA NRD), one file per pass: demodulate (+ hit-distance reconstruction), prepass, temporal,
history_fix, history_clamp, anti_firefly, atrous; ``step`` wires them."""

from ..common.state import GraphInputs
from .params import RelaxParams as Params, RelaxState as State
from .step import channels, step

NAME = "relax"
# the graph always runs both signal paths; only emission and motion may be zeros: a missing albedo, roughness or
# hit distance means 1 on the torch path, not 0. Frame.index seeds the pre-pass's per-pixel kernel rotation.
GRAPH_INPUTS = GraphInputs(
    frame=("color", "albedo", "specular_albedo", "emission", "normal", "depth", "position", "motion", "roughness",
           "diffuse", "specular", "diffuse_hitdist", "specular_hitdist"),
    optional=("emission", "motion"),
    normalisation="linear HDR radiance in and out; diffuse and specular demodulated inside by NRD's factors "
                  "lerp(0.02, 1, (1 - specular_albedo) albedo) and lerp(0.02, 1, specular_albedo lerp(0.1, 1, "
                  "roughness)) (nrd_factors true), else both by albedo + specular_albedo",
    frame_index=True,
    # the history confidence's buffer (optional: zeros mean no gradient sample, confidence 1, as the torch step
    # without them)
    extra=lambda params: (("gradient_samples",), ("gradient_samples",)) if params.history_confidence else ((), ()),
    # measured: the torch.export graph differed from the torch step by up to 4e2 (history) at 24x20 (0.9 at its own
    # export size with unscaled radii); not investigated further, the trace is exact
    torch_export="ReLAX exports through the TorchScript trace only (dynamo=False): torch.onnx's torch.export path "
                 "gives a wrong graph for it")
__all__ = ["NAME", "Params", "State", "channels", "step", "GRAPH_INPUTS"]
