"""SVGF (Schied et al., HPG 2017), one file per pass as Falcor's SVGFPass: reproject, filter_moments, atrous,
modulate; ``step`` wires them."""

from ..common.state import GraphInputs
from .params import SVGFParams as Params, SVGFState as State
from .step import channels, step

NAME = "svgf"
# what the branch-free step reads as an ONNX graph; the optional buffers fed as zeros give the torch step without
# them (emission 0 adds nothing, specular_albedo 0 leaves the albedo factor as it is)
GRAPH_INPUTS = GraphInputs(
    frame=("color", "albedo", "specular_albedo", "emission", "normal", "depth", "position", "motion"),
    optional=("albedo", "specular_albedo", "emission", "motion"),
    normalisation="linear HDR radiance in and out; demodulated by max(albedo + specular_albedo, 1e-3) inside")
__all__ = ["NAME", "Params", "State", "channels", "step", "GRAPH_INPUTS"]
