"""The affinity network keeps the light its learnt a-trous kernels move (``keep_light`` of denoise/common/modulation.py,
``energy_radius``; docs/MODELS.md "Energy of the learnt kernels"). A normalised kernel keeps energy only where its
weights are symmetric; the learnt per-pixel bandwidths and centre weights are not, so where light arrives as sparse
bright samples the levels average a lit sample down while keeping it out of its dark neighbours. Real renders only:
a small light_corridor render (many small lamps) and the conformance room."""

from __future__ import annotations

from pathlib import Path

import pytest
import torch

from rtdenoise.evaluate import evaluate_frames
from rtdenoise.denoise.common.modulation import keep_light
from rtdenoise.denoise.common.taps import window_mean
from rtdenoise.models.infer import build_model, load_model, run_sequence
from rtdenoise.sequence import Sequence

pytestmark = pytest.mark.usefixtures("one_thread")
ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="module")
def corridor(render_sequence):
    """Many small lights along a corridor: light that arrives as sparse bright samples."""
    return Sequence(render_sequence("light_corridor", frames=8, output_size=(64, 64), reference_spp=64))


@pytest.fixture(scope="module")
def committed():
    return load_model(ROOT / "models" / "checkpoints" / "affinity.pt")


def with_radius(model, radius: int, blend: bool | None = None):
    update = {"energy_radius": radius, **({} if blend is None else {"energy_blend": blend})}
    m = build_model(model.cfg.model_copy(update=update)).eval()
    m.load_state_dict(model.state_dict())
    return m


def scores(model, seq):
    with torch.no_grad():
        outs = list(run_sequence(model, seq))
    return evaluate_frames(outs, seq, with_flip=False, regions=False)["mean"]


def test_the_rescaled_illumination_keeps_the_temporal_blends_light(room):
    """On a real frame: the frame's illumination as the temporal blend, a 5x5 box blur of it with its brightest
    tenth at 0.8 as the filtered one (a filter that lost light where it is bright: 18 % of the frame's); the
    rescale brings the frame's light back within 0.5 % and changes nothing on the background."""
    from rtdenoise.denoise.common.color import luminance
    from rtdenoise.denoise.common.modulation import demodulate

    d = demodulate(room[3], 65504.0, 1e-3)
    t, hit = d.illumination, d.guide.hit
    lum = luminance(t)
    blurred = torch.nn.functional.avg_pool2d(t, 5, 1, 2, count_include_pad=False)
    lost = torch.where(lum > lum.quantile(0.9), blurred * 0.8, blurred)
    out = keep_light(lost, t, hit, 16)
    m = hit.to(t.dtype)

    def light(x):
        return float((luminance(x) * m).sum())

    before, after = light(lost) / light(t), light(out) / light(t)
    assert before < 0.975 and abs(after - 1) < 0.005, (before, after)
    bg = hit.expand_as(out) == 0
    assert torch.equal(out[bg], lost[bg])
    assert (window_mean(m, 16) > 0).all()


def test_the_committed_network_keeps_the_light_of_many_small_lamps(committed, corridor):
    """Energy (mean output / mean reference) of the committed weights, the a-trous output rescaled
    (``energy_blend`` false) against no rescale: measured 0.970 against 0.911, PSNR 19.20 against 19.24 dB."""
    on, off = scores(with_radius(committed, 16, blend=False), corridor), scores(with_radius(committed, 0), corridor)
    assert on["energy"] >= 0.96 and on["energy"] > off["energy"] + 0.04, (on["energy"], off["energy"])
    assert on["psnr"] > off["psnr"] - 0.1, (on["psnr"], off["psnr"])


def test_the_temporal_blend_keeps_the_light_of_many_small_lamps(committed, corridor):
    """The learnt blend weight keeps bright samples out of the history, and the history is fed back, so without
    its rescale (``energy_blend``, the default) the light falls frame after frame: measured 1.005 with it, 0.970
    without (a-trous rescale only). It costs PSNR here, where the samples it keeps out are the corridor's
    fireflies: 18.90 against 19.20 dB (docs/MODELS.md "Energy of the learnt kernels")."""
    assert committed.cfg.energy_blend and committed.cfg.energy_radius == 16
    on, off = scores(committed, corridor), scores(with_radius(committed, 16, blend=False), corridor)
    e_on, e_off = on["energy"], off["energy"]
    assert 0.97 <= e_on <= 1.03 and abs(e_on - 1) < abs(e_off - 1), (e_on, e_off)
    assert on["psnr"] > off["psnr"] - 0.5, (on["psnr"], off["psnr"])


def test_the_rescale_does_not_darken_or_brighten_a_diffuse_room(committed):
    """The conformance room (an independent renderer): energy closer to 1, PSNR within 0.1 dB."""
    seq = Sequence(ROOT / "tests" / "data" / "conformance" / "room_x1")
    on, off = scores(committed, seq), scores(with_radius(committed, 0), seq)
    assert abs(on["energy"] - 1) < abs(off["energy"] - 1), (on["energy"], off["energy"])
    assert on["psnr"] > off["psnr"] - 0.1, (on["psnr"], off["psnr"])
