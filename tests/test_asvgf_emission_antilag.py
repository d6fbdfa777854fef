"""A-SVGF's lambda also restarts the supersampled factors' history (``antilag_factors``; docs/DENOISERS.md
"A lamp that changes brightness"). On a real render of a light switch (static camera; at frame 2 the ceiling light
goes off and a side light on), the factors' history blended at ``factor_alpha`` shows the lamp that came on at a
fraction of its radiance for many frames (0.5-0.7 of the reference's light on the lamp); restarted where lambda
says the lighting changed, it is seen at once. Before the switch nothing changes.
"""

from __future__ import annotations

import pytest
import torch

from rtdenoise.denoise import method as method_module

pytestmark = pytest.mark.usefixtures("one_thread")


def emitter_energy(seq, **settings):
    """Per frame: output / reference summed over the pixels that emit in the reference's frame (3x3-dilated)."""
    impl = method_module("asvgf")
    params, state, ratios, outs = impl.Params(**settings), None, [], []
    with torch.no_grad():
        for i in range(len(seq)):
            frame = seq.frame(i)
            out, state = impl.step(frame, state, params)
            ref = seq.reference(i).color
            lamp = torch.nn.functional.max_pool2d((frame.emission.amax(1, keepdim=True) > 0).float(), 3, 1, 1)
            ratios.append(float((out * lamp).sum() / (ref * lamp).sum()))
            outs.append(out)
    return ratios, outs


def test_a_lamp_that_comes_on_is_seen_at_once(light_switch):
    with_l, out_l = emitter_energy(light_switch)
    without, out_n = emitter_energy(light_switch, antilag_factors=False)
    for i in (0, 1):
        assert torch.allclose(out_l[i], out_n[i], atol=1e-4, rtol=1e-3), f"frame {i} changed before the switch"
    # the switch frame itself sees the lamp at its new radiance; later frames re-gather its coverage (1 / n)
    assert abs(with_l[2] - 1) < 0.1, [f"{r:.3f}" for r in with_l]
    assert all(abs(with_l[i] - 1) < abs(without[i] - 1) - 0.1 for i in range(2, len(light_switch))), (
        [f"{r:.3f}" for r in with_l], [f"{r:.3f}" for r in without])
