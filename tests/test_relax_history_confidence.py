"""ReLAX's history confidence (``history_confidence``, NRD's IN_DIFF/SPEC_CONFIDENCE inputs; docs/DENOISERS.md
"ReLAX history confidence"): where a frame carries ``gradient_samples``, both histories are capped at the
accumulated-frame limits x (1 - lambda), lambda from A-SVGF's temporal-gradient chain. On a real render of a light
switch (static camera; at frame 2 the ceiling light goes off and a side light on) it drops the stale history at the
switch, where NRD's clamp and antilag alone keep most of it; before the switch nothing changed and the output is
the same with and without it.
"""

from __future__ import annotations

import dataclasses

import pytest
import torch

from rtdenoise.denoise import method as method_module
from rtdenoise.metrics import psnr

pytestmark = pytest.mark.usefixtures("one_thread")


def outputs(seq, **settings):
    impl = method_module("relax")
    params, state, outs = impl.Params(**settings), None, []
    with torch.no_grad():
        for i in range(len(seq)):
            out, state = impl.step(seq.frame(i), state, params)
            outs.append(out)
    return outs


def test_the_history_confidence_drops_the_stale_history_at_a_light_switch(light_switch):
    with_conf, without = outputs(light_switch), outputs(light_switch, history_confidence=False)
    for i in (0, 1):  # nothing changed yet: lambda 0, the same output
        assert torch.equal(with_conf[i], without[i]), f"frame {i} changed before the switch"
    ref = [light_switch.reference(i).color for i in range(len(light_switch))]
    gain = [float(psnr(with_conf[i], ref[i]) - psnr(without[i], ref[i])) for i in range(2, len(light_switch))]
    assert min(gain) > 0.5, [f"{g:+.2f}" for g in gain]


def test_zero_gradient_samples_mean_full_confidence(light_switch):
    """An engine without gradient samples feeds zeros to the exported graph: that is the step without them."""
    frames = [light_switch.frame(i) for i in range(len(light_switch))]
    impl = method_module("relax")
    params = impl.Params()
    zero_state = none_state = None
    with torch.no_grad():
        for f in frames:
            z = dataclasses.replace(f, gradient_samples=torch.zeros_like(f.gradient_samples))
            n = dataclasses.replace(f, gradient_samples=None)
            out_z, zero_state = impl.step(z, zero_state, params)
            out_n, none_state = impl.step(n, none_state, params)
            assert torch.equal(out_z, out_n)
