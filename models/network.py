"""The recurrent joint denoise-and-upscale network (DLSS-style), drawn in the order one reads the diagram:

    input size:   [log illumination | G-buffers] -> ConvReLU x2 -> features
    output size:  [upsampled features | jitter-splatted log illumination + mask | warped history + on-screen mask
                   | warped recurrent state]
                  -> U-Net (3 levels, size multiple 4) -> head
    head (kpn):   softmax weights over candidates {warped history, splat, bilinear input, U-Net's own colour}
    head (direct): the U-Net's colour
    ceiling:      at most 64 x the brightest illumination of the input and the history (black in, black out)
    output:       expm1(log illumination) * upsampled albedo + upsampled emission

All recurrent state is explicit (:class:`RecurrentState`): the previous log illumination at output size and the
hidden tensor. Frame 0 (``state=None``) starts from the upsampled current frame, and so does every pixel whose
history is far off screen (a camera cut: a whole frame of them is frame 0 exactly).
"""

from __future__ import annotations

from dataclasses import dataclass

import torch
import torch.nn.functional as F
from torch import Tensor, nn

from rtdenoise.frame import Frame

from .blocks import ConvReLU, concat, conv, pool, upsample
from .config import ModelConfig
from .encoding import demodulation_albedo, emission_of, feature_channels, gbuffer_features, illumination, log_decode
from .warp import finite_motion, jitter_splat, motion_at_output, output_grid, upsample_to, warp_previous_output

SIZE_MULTIPLE = 4  # two 2x poolings at output size
HISTORY_MARGIN = 8.0  # output px: a history read farther off screen than this is absent (a camera cut)
CEILING = 64.0  # the output is at most this x the brightest input / history (a black frame stays black)


def near_screen(motion_out: Tensor, scale: float, out_size: tuple[int, int]) -> Tensor:
    """(B, 1, Ho, Wo) 1 where output pixel + motion (output px) lies within ``HISTORY_MARGIN`` of the screen."""
    wo, ho = out_size
    src = output_grid(out_size, motion_out) + motion_out * scale
    x, y = src[:, 0:1], src[:, 1:2]
    m = HISTORY_MARGIN
    return ((x >= -m) & (x <= wo + m) & (y >= -m) & (y <= ho + m)).to(motion_out.dtype)


@dataclass
class RecurrentState:
    """History carried between frames (all at output size). Exported models take and return exactly these.

    ``valid`` is 0 for "no history" (first frame, camera cut): the network then ignores ``illum``/``hidden`` and
    starts from the current frame, so one graph serves every frame.
    """

    illum: Tensor  # (B, 3, Ho, Wo) previous output, log illumination (demodulated)
    hidden: Tensor  # (B, hidden, Ho, Wo) explicit recurrent features (may have 0 channels)
    valid: Tensor  # (B, 1, 1, 1) 1 when the history holds a previous frame, 0 after a reset

    def detach(self) -> "RecurrentState":
        return RecurrentState(self.illum.detach(), self.hidden.detach(), self.valid.detach())

    @staticmethod
    def reset(batch: int, hidden: int, out_size: tuple[int, int], like: Tensor) -> "RecurrentState":
        w, h = out_size
        return RecurrentState(like.new_zeros(batch, 3, h, w), like.new_zeros(batch, hidden, h, w), like.new_zeros(batch, 1, 1, 1))


def output_size_for(in_size: tuple[int, int], scale: float) -> tuple[int, int]:
    """Output (W, H) for an input size and scale, rounding halves up (a sequence's output_size takes precedence)."""
    return (int(in_size[0] * scale + 0.5), int(in_size[1] * scale + 0.5))


class RecurrentDenoiser(nn.Module):
    def __init__(self, cfg: ModelConfig):
        super().__init__()
        self.cfg = cfg
        lr, (c1, c2, c3) = cfg.widths()
        cin_lr = 3 + feature_channels(cfg.inputs)
        self.lr_enc = nn.Sequential(ConvReLU(cin_lr, lr), ConvReLU(lr, lr))
        # full-res input: lr features + splat(3) + mask(1) + [history(3) + onscreen(1) + hidden] + bilinear illum(3)
        self.n_hidden = cfg.hidden if cfg.recurrent else 0
        cin_hr = lr + 4 + 3 + ((4 + self.n_hidden) if cfg.recurrent else 0)
        self.enc1 = ConvReLU(cin_hr, c1)
        self.enc2 = nn.Sequential(ConvReLU(c1, c2), ConvReLU(c2, c2))
        self.enc3 = nn.Sequential(ConvReLU(c2, c3), ConvReLU(c3, c3))
        self.dec2 = nn.Sequential(ConvReLU(c3 + c2, c2), ConvReLU(c2, c2))
        self.dec1 = nn.Sequential(ConvReLU(c2 + c1, c1), ConvReLU(c1, c1))
        self.n_candidates = 4 if cfg.recurrent else 3
        n_out = (self.n_candidates + 3 if cfg.output == "kpn" else 3) + self.n_hidden
        self.head = conv(c1, n_out)

    def forward(self, frame: Frame, state: RecurrentState | None,
                out_size: tuple[int, int] | None = None) -> tuple[Tensor, RecurrentState]:
        """One frame. ``frame`` at input size (B, C, h, w); ``out_size`` (W, H) defaults to input x scale.

        Returns (colour (B, 3, Ho, Wo) linear HDR, new state).
        """
        cfg = self.cfg
        h, w = frame.color.shape[-2:]
        out_size = tuple(out_size) if out_size is not None else output_size_for((w, h), cfg.scale)
        wo, ho = out_size
        jitter = frame.jitter if frame.jitter is not None else frame.color.new_zeros(frame.color.shape[0], 2)
        if "jitter" not in cfg.inputs:
            jitter = torch.zeros_like(jitter)

        spec = "specular_albedo" in cfg.inputs
        illum = illumination(frame, spec)
        lr_in = concat(illum, gbuffer_features(frame, cfg.inputs))
        feats = upsample_to(self.lr_enc(lr_in), out_size)
        splat, mask = jitter_splat(illum, jitter, cfg.scale, out_size)
        bilinear = upsample_to(illum, out_size)
        parts = [feats, splat, mask, bilinear]
        candidates = [splat, bilinear]
        if cfg.recurrent:
            if state is None:
                state = RecurrentState.reset(illum.shape[0], self.n_hidden, out_size, illum)
            motion = frame.motion if frame.motion is not None else frame.color.new_zeros(frame.color.shape[0], 2, h, w)
            m_out = motion_at_output(finite_motion(motion), jitter, cfg.scale, out_size)
            warped, onscreen = warp_previous_output(concat(state.illum, state.hidden), m_out, cfg.scale)
            # a pixel whose history lies more than HISTORY_MARGIN px off screen (a camera cut, NaN motion) has
            # none, as on frame 0: the current frame takes the history's place, so a whole frame of them is the
            # first frame exactly; nearer the border the border-clamped history stays, as the network was trained
            v = state.valid.to(illum.dtype) * near_screen(m_out, cfg.scale, out_size)
            hist = v * warped[:, :3] + (1 - v) * bilinear
            hidden = v * warped[:, 3:]
            parts += [hist, v * onscreen, hidden]
            candidates.insert(0, hist)

        x = concat(*parts)
        # always pad (possibly by 0): a branch on the size would be frozen into an exported graph
        pad_h, pad_w = (-ho) % SIZE_MULTIPLE, (-wo) % SIZE_MULTIPLE
        x = F.pad(x, (0, pad_w, 0, pad_h), mode="replicate")
        e1 = self.enc1(x)
        e2 = self.enc2(pool(e1))
        e3 = self.enc3(pool(e2))
        d2 = self.dec2(concat(upsample(e3), e2))
        d1 = self.dec1(concat(upsample(d2), e1))
        y = self.head(d1)[..., :ho, :wo]

        if cfg.output == "kpn":
            own = y[:, self.n_candidates: self.n_candidates + 3]
            weights = torch.softmax(y[:, : self.n_candidates], 1)
            cands = torch.stack(candidates + [own], 1)  # (B, K, 3, Ho, Wo)
            out_illum = (weights.unsqueeze(2) * cands).sum(1)
            new_hidden = y[:, self.n_candidates + 3:]
        else:
            out_illum = y[:, :3] + bilinear  # residual over the bilinear input
            new_hidden = y[:, 3:]
        # log domain: keeps expm1 finite in fp16; and at most CEILING x the brightest input or history it was made
        # from, so the U-Net's own colour cannot light a black frame
        brightest = torch.stack([c.amax((1, 2, 3), keepdim=True) for c in candidates]).amax(0)
        out_illum = torch.minimum(out_illum.clamp(0.0, 11.0), torch.log1p(CEILING * torch.expm1(brightest)))

        albedo = upsample_to(demodulation_albedo(frame, spec), out_size)
        emission = upsample_to(emission_of(frame), out_size)
        # remodulate in float32: fp16 tops out at 65504
        color = log_decode(out_illum.float()) * albedo.float() + emission.float()
        color = color.clamp(max=torch.finfo(out_illum.dtype).max).to(out_illum.dtype)
        new_state = (RecurrentState(out_illum, torch.tanh(new_hidden), torch.ones_like(state.valid))
                     if cfg.recurrent else None)
        return color, new_state


def count_parameters(model: nn.Module) -> int:
    return sum(p.numel() for p in model.parameters())


def macs_per_output_pixel(model: RecurrentDenoiser, in_size: tuple[int, int] = (64, 64)) -> float:
    """Multiply-accumulates of all convolutions per output pixel, counted with forward hooks on a real forward."""
    total = [0]

    def hook(mod, inp, out):
        k = mod.kernel_size[0] * mod.kernel_size[1]
        total[0] += out.shape[-1] * out.shape[-2] * k * mod.in_channels * mod.out_channels // mod.groups

    hooks = [m.register_forward_hook(hook) for m in model.modules() if isinstance(m, nn.Conv2d)]
    w, h = in_size
    frame = dummy_frame(model.cfg, w, h)
    with torch.no_grad():
        model(frame, None)
    for hk in hooks:
        hk.remove()
    wo, ho = output_size_for(in_size, model.cfg.scale)
    return total[0] / (wo * ho)


def dummy_frame(cfg: ModelConfig, w: int, h: int, batch: int = 1) -> Frame:
    """A frame of plausible G-buffers (for MAC counting and export tracing only)."""
    z = torch.zeros(batch, 1, h, w)
    n = torch.zeros(batch, 3, h, w)
    n[:, 2] = 1
    return Frame(color=torch.rand(batch, 3, h, w), albedo=torch.full((batch, 3, h, w), 0.5),
                 specular_albedo=torch.full((batch, 3, h, w), 0.04), normal=n, depth=z + 2.0,
                 motion=torch.zeros(batch, 2, h, w), roughness=z + 0.5, emission=torch.zeros(batch, 3, h, w),
                 jitter=torch.zeros(batch, 2))
