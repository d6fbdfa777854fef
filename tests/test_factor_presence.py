"""Factors of absent lobes (``factor_presence``, denoise/common/modulation.py ``lobe_presence``; docs/DENOISERS.md
"Factors of absent lobes").

ReLAX remodulates two signals with their own factors, and a mirror has no diffuse lobe, a matte wall no specular
one: the factor there is NRD's 0.02 floor. The filtered signal of a pixel on a mirror's rim already holds how much
of the pixel the wall covers (the samples on the mirror add nothing to the wall's diffuse light); averaging the
floor of the mirror's samples into the supersampled factor counts that cover a second time, and the rim goes dark.
With ``factor_presence`` a factor accumulates only the samples whose surface has its lobe."""

from __future__ import annotations

import pytest
import torch

from rtdenoise.app.methods import run_method
from rtdenoise.denoise.common.modulation import fill_absent, lobe_presence
from rtdenoise.denoise.common.taps import box_sum
from rtdenoise.sequence import Sequence

pytestmark = pytest.mark.usefixtures("one_thread")


@pytest.fixture(scope="module")
def mirror_glass(render_sequence):
    """A real 64x64 mirror_glass render (a mirror wall and a glass sphere in a matte room, orbiting camera), the
    one tests/test_firefly_keep_window.py reads."""
    return Sequence(render_sequence("mirror_glass", frames=8, output_size=(64, 64), reference_spp=64))


def rim_light(seq, overrides):
    """(mean output / mean reference over the rims of the surfaces without a diffuse lobe, squared error there)
    over the frames: a rim pixel is one whose 3x3 holds surfaces with and without a diffuse lobe."""
    frames, _ = run_method("relax", seq, overrides=overrides)
    out_sum = ref_sum = err = 0.0
    for i, (_, out, _) in enumerate(frames):
        f, ref = seq.frame(i), seq.reference(i).color
        present = lobe_presence((1 - f.specular_albedo) * f.albedo, f.albedo + f.specular_albedo)
        n = box_sum(present, 1)
        rim = ((n > 0) & (n < 9)).expand_as(out)
        out_sum, ref_sum = out_sum + float(out[rim].sum()), ref_sum + float(ref[rim].sum())
        err += float(((out - ref)[rim] ** 2).sum())
    return out_sum / ref_sum, err


def test_a_mirror_s_rim_keeps_its_light_with_the_factors_of_present_lobes(mirror_glass):
    on, err_on = rim_light(mirror_glass, {})
    off, err_off = rim_light(mirror_glass, {"factor_presence": False})
    print(f"rim energy: factor_presence {on:.3f} (squared error {err_on:.1f}), without {off:.3f} ({err_off:.1f})")
    assert abs(on - 1) < abs(off - 1) - 0.01, (on, off)
    assert err_on < err_off, (err_on, err_off)


def test_presence_is_absent_only_where_another_lobe_reflects():
    # matte (diffuse 0.7, specular 0), mirror (0, 1), black (0, 0): the diffuse lobe is absent on the mirror only
    c_d = torch.tensor([0.7, 0.0, 0.0]).view(1, 1, 1, 3).expand(1, 3, 1, 3)
    total = torch.tensor([0.7, 1.0, 0.0]).view(1, 1, 1, 3).expand(1, 3, 1, 3)
    assert lobe_presence(c_d, total).flatten().tolist() == [1.0, 0.0, 1.0]
    assert lobe_presence(c_d, total, torch.zeros(1, 3, 1, 3)).flatten().tolist() == [1.0, 0.0, 1.0]
    # a signal that holds light where the coefficient says none (no diffuse/specular split): present
    assert lobe_presence(c_d, total, torch.ones(1, 3, 1, 3)).flatten().tolist() == [1.0, 1.0, 1.0]
    factor = torch.tensor([0.7, 0.02, 0.02]).view(1, 1, 1, 3).expand(1, 3, 1, 3)
    filled = fill_absent(factor, lobe_presence(c_d, total), torch.ones(1, 1, 1, 3))
    # the mirror: towards the mean of its 3x3's samples with the lobe (the matte 0.7 and the black 0.02) by the
    # square root of their share of the box (2 of 9)
    m = 0.02 + (0.36 - 0.02) * (2 / 9) ** 0.5
    assert torch.allclose(filled[0, :, 0], torch.tensor([[0.7, m, 0.02]] * 3))
