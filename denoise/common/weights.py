"""Edge-stopping weights, one function per test, shared by the a-trous passes of SVGF, A-SVGF and ReLAX.

Every weight is finite with finite gradients for all finite inputs (eps inside sqrt and denominators, pow of a
base clamped above 0): a NaN born in a weight spreads over the image within a few a-trous levels
(tests/test_denoise_stability.py).
"""

from __future__ import annotations

import torch
from torch import Tensor

EPS = 1e-10  # Falcor: sqrt(max(0, 1e-10 + var)) in the luminance weight


def luminance_exponent(l_p: Tensor, l_q: Tensor, sigma_l: Tensor | float, variance_p: Tensor,
                       variance_q: Tensor | None = None) -> Tensor:
    """|l_p - l_q| / (sigma_l sqrt(var) + eps) (SVGF eq. 5; variance clamped at 0 first).

    var is the centre's variance (SVGF, NRD) or, given ``variance_q``, the mean of both ends: the weight is then
    symmetric in p and q. With the centre's variance alone, a dark low-variance pixel rejects a bright tap
    while a bright high-variance pixel accepts dark ones, so every level moves energy from bright to dark and
    the image darkens (measured: ReLAX lost 44 % of a static noisy scene's mean; docs/DENOISERS.md, "Deviations").
    """
    var = variance_p if variance_q is None else 0.5 * (variance_p + variance_q)
    return (l_p - l_q).abs() / (sigma_l * torch.sqrt(var.clamp_min(0) + EPS) + EPS)


def depth_exponent(z_p: Tensor, z_q: Tensor, sigma_z: Tensor | float, dz_p: Tensor, distance: float) -> Tensor:
    """|z_p - z_q| / (sigma_z |grad z . (p - q)| + eps), with |grad z . (p - q)| ~ fwidth(z) |p - q| (Falcor)."""
    return (z_p - z_q).abs() / (sigma_z * dz_p.clamp_min(1e-8) * distance + 1e-6)


def normal_power(n_p: Tensor, n_q: Tensor, sigma_n: Tensor | float) -> Tensor:
    """max(0, n_p . n_q)^sigma_n (SVGF eq. 4); the base is clamped at 1e-8 so d/dsigma_n stays finite."""
    return torch.exp(normal_exponent(n_p, n_q, sigma_n))


def normal_exponent(n_p: Tensor, n_q: Tensor, sigma_n: Tensor | float) -> Tensor:
    """log of :func:`normal_power`: sigma_n log(clamp(n_p . n_q, 1e-8, 1)), to add into one exp with the other
    exponents (pow with a tensor exponent cost 10 ms at 1280x720 on one CPU thread, exp 1.1 ms, log 1.5 ms)."""
    return sigma_n * torch.log(dot3(n_p, n_q).clamp(1e-8, 1.0))


def dot3(a: Tensor, b: Tensor) -> Tensor:
    """Per-pixel dot product of two (B, 3, H, W) tensors -> (B, 1, H, W), written out (no reduction kernel)."""
    return a[:, 0:1] * b[:, 0:1] + a[:, 1:2] * b[:, 1:2] + a[:, 2:3] * b[:, 2:3]


def plane_distance(x_p: Tensor, n_p: Tensor, x_q: Tensor) -> Tensor:
    """|(X_q - X_p) . N_p|: distance of the tap from the centre's tangent plane (NRD geometry weight)."""
    return ((x_q - x_p) * n_p).sum(1, keepdim=True).abs()


def cosine_lobe_weight(n_p: Tensor, n_q: Tensor, cos_lobe: Tensor) -> Tensor:
    """saturate(1 - (1 - n_p.n_q) / (1 - cos(lobe angle))): NRD's normal weight written in cosine space.

    NRD compares acos(n_p . n_q) with the lobe angle; acos has an infinite derivative at 1 (equal normals, the
    common case), so the same zero crossing and monotone fall-off are expressed with the cosine itself.
    """
    c = (n_p * n_q).sum(1, keepdim=True)
    return (1.0 - (1.0 - c) / (1.0 - cos_lobe).clamp_min(1e-4)).clamp(0.0, 1.0)
