"""Upscaling, the emission's history at output size restarts where the emission itself changed (``emission_restart``;
docs/DENOISERS.md "A lamp that switches on at 2x"). On a real 2x render of a light switch (static camera; at frame 2
the ceiling light goes off and a side lamp on), the history blended at ``factor_alpha`` shows the lamp that came on
at a fraction of its radiance for many frames (0.57 of the reference's light near the lamp at the switch, 0.81 three
frames later); restarted where the emission's 3x3 sum changed, more of it is there at once (0.70, then 0.89). SVGF
and ReLAX (A-SVGF restarts its factors from its own lambda as well: test_asvgf_emission_antilag.py).
"""

from __future__ import annotations

import pytest
import torch

from rtdenoise.denoise.runner import Denoiser, load_params

pytestmark = pytest.mark.usefixtures("one_thread")


@pytest.fixture(scope="module")
def light_switch_x2(render_sequence):
    """48x48 -> 96x96, 6 frames, 32-spp references, the switch at frame 2 (the side lamp ~2 input px wide)."""
    from rtdenoise.sequence import Sequence

    return Sequence(render_sequence("light_switch", frames=6, output_size=(96, 96), scale=2, reference_spp=32, spp=1,
                                    params={"switch_at": 2, "shake": 0.0}))


def lamp_energy(seq, method, **settings):
    """Per frame: output / reference summed over the output pixels near the reference's emitters (its luminance
    above 3, 5x5-dilated), and the outputs."""
    params = load_params(method, None)
    params = type(params).from_dict({**params.to_dict(), **settings}, where="test")
    ratios, outs = [], []
    for i, out, _ in Denoiser(method, params).run_sequence(seq):
        ref = seq.reference(i).color
        lamp = torch.nn.functional.max_pool2d((ref.mean(1, keepdim=True) > 3).float(), 5, 1, 2)
        ratios.append(float((out * lamp).sum() / (ref * lamp).sum()))
        outs.append(out)
    return ratios, outs


@pytest.mark.parametrize("method", ["svgf", "relax"])
def test_a_lamp_that_comes_on_at_2x_is_there_at_once(light_switch_x2, method):
    on, _ = lamp_energy(light_switch_x2, method)
    off, _ = lamp_energy(light_switch_x2, method, emission_restart=False)
    shown = ([f"{r:.3f}" for r in on], [f"{r:.3f}" for r in off])
    assert abs(on[0] - off[0]) < 1e-6, shown  # the first frame has no history to restart
    for i in range(2, len(light_switch_x2)):
        assert abs(on[i] - 1) < abs(off[i] - 1) - 0.05, shown
    assert on[2] > 0.65, shown  # measured 0.70 against 0.57; the rest is the illumination's lag around the lamp
