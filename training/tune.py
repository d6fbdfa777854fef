"""Gradient-descent tuning of a classical filter's parameters (``rtdenoise tune CONFIG --out DIR``).

The training loss (docs/LOSSES.md) is backpropagated through T frames of the filter's temporal history (BPTT). Every
tuned knob is kept inside its range by a sigmoid parametrisation: value = lo + (hi - lo) sigmoid(raw).
Which parameters get true gradients (docs/TUNING.md): knobs that enter the arithmetic (blend weights, edge-stopping
scales, tolerances when the soft reprojection tests are on, ``temperature`` > 0). Discrete settings (level counts,
switches) are not tuned. With ``temperature: 0`` the reprojection tolerances act through hard comparisons and get
zero gradient; the config sets a temperature by default so that they learn.

A step whose loss or gradients are not finite (a 1e6 firefly, a NaN frame) is skipped: the parameters never take
a non-finite value, and the skip is logged.
"""

from __future__ import annotations

import logging
import math
import time
from pathlib import Path
from typing import Literal

import numpy as np
import torch
import yaml
from pydantic import Field, model_validator
from torch import nn

from rtdenoise.atomic import write_text_atomic
from rtdenoise.config import Strict
from rtdenoise.data_gen.missing import RenderSpec
from rtdenoise.denoise import METHODS

from rtdenoise.evaluate import evaluate_frames
from rtdenoise.sequence import Sequence

from .checkpoint import load_checkpoint, prepare_run_folder, save_checkpoint
from .config import RunConfig, dump_config, load_config
from .losses import DenoiseLoss, LossConfig
from .runlog import RunLog
from .train import frame_loss

log = logging.getLogger("rtdenoise.tune")


class TuneData(Strict):
    train: list[Path]
    val: list[Path] = Field(default_factory=list)
    renders: list[RenderSpec] = Field(default_factory=list)
    clip_frames: int = Field(6, ge=1, description="T: frames of history backpropagated through")


class TuneOptim(Strict):
    lr: float = Field(0.05, gt=0, description="Adam step on the unconstrained (logit) parameters")
    steps: int = Field(100, ge=1)


class TuneConfig(Strict):
    method: Literal[METHODS]  # type: ignore[valid-type]
    learn: list[str] | None = Field(None, description="knobs to tune (default: every knob); others frozen")
    bounds: dict[str, tuple[float, float]] = Field(default_factory=dict, description="override a knob's range")
    init: Path | None = Field(None, description="params YAML to start from (default: shipped defaults)")
    settings: dict = Field(default_factory=lambda: {"temperature": 1.0},
                           description="discrete settings for tuning (temperature > 0: soft reprojection tests)")
    eval_settings: dict = Field(default_factory=lambda: {"temperature": 0.0},
                                description="settings written to params.yaml and used for evaluation")
    data: TuneData
    loss: LossConfig = Field(default_factory=lambda: LossConfig(perceptual_weight=0.0))
    optim: TuneOptim = Field(default_factory=TuneOptim)
    run: RunConfig = Field(default_factory=lambda: RunConfig(out=Path("runs/tune"), checkpoint_every=50, val_every=50))

    @model_validator(mode="after")
    def _names_of_the_method(self):
        """Every knob and setting named in learn, bounds, settings and eval_settings exists for ``method``; each
        problem is listed."""
        impl = _impl(self.method)
        knobs, settings = impl.Params.knob_names(), impl.Params.setting_names()
        problems = []
        for key, names, known, kind in (("learn", self.learn or [], knobs, "continuous knobs"),
                                        ("bounds", list(self.bounds), knobs, "continuous knobs"),
                                        ("settings", list(self.settings), settings, "settings"),
                                        ("eval_settings", list(self.eval_settings), settings, "settings")):
            bad = [k for k in names if k not in known]
            if bad:
                problems.append(f"{key}: {bad} are not {kind} of {self.method} (they are: {', '.join(known)})")
        for k, (lo, hi) in self.bounds.items():
            if not lo < hi:
                problems.append(f"bounds.{k}: [{lo}, {hi}] is empty; expected lo < hi")
        if self.init is not None and not Path(self.init).is_file():
            problems.append(f"init: {self.init}: no such params file")
        if problems:
            raise ValueError("; ".join(problems))
        return self


def _impl(method: str):
    from rtdenoise.denoise import method as method_module

    return method_module(method)


class TunableFilter(nn.Module):
    """A classical filter whose chosen knobs are bounded ``nn.Parameter``s (logits)."""

    def __init__(self, cfg: TuneConfig):
        super().__init__()
        self.method = cfg.method
        self.impl = _impl(cfg.method)
        base = self.impl.Params() if cfg.init is None else self.impl.Params.load_yaml(cfg.init)
        self.start_params = base
        knobs = base.knob_names()
        learn = cfg.learn if cfg.learn is not None else knobs
        bad = [k for k in learn if k not in knobs]
        if bad:
            raise ValueError(f"learn: {bad} are not continuous knobs of {cfg.method}; knobs: {knobs}")
        fields = {f.name: f for f in __import__("dataclasses").fields(base)}
        self.bounds = {k: tuple(cfg.bounds.get(k, fields[k].metadata["range"])) for k in learn}
        self.frozen = {k: getattr(base, k).detach().clone() for k in knobs if k not in learn}
        self.settings = {k: getattr(base, k) for k in base.setting_names()}
        self.settings.update(cfg.settings)
        self.eval_settings = {**self.settings, **cfg.eval_settings}
        raw = {}
        for k in learn:
            lo, hi = self.bounds[k]
            u = ((float(getattr(base, k)) - lo) / (hi - lo))
            u = min(max(u, 1e-4), 1 - 1e-4)
            raw[k] = nn.Parameter(torch.tensor(math.log(u / (1 - u))))
        self.raw = nn.ParameterDict(raw)

    def values(self) -> dict[str, torch.Tensor]:
        out = dict(self.frozen)
        for k, r in self.raw.items():
            lo, hi = self.bounds[k]
            out[k] = lo + (hi - lo) * torch.sigmoid(r)
        return out

    def params(self, evaluation: bool = False):
        return self.impl.Params(**self.values(), **(self.eval_settings if evaluation else self.settings))

    def channels(self, seq: Sequence) -> list[str]:
        return self.impl.channels(seq.meta.contents, seq.channels)


def load_clip(seq: Sequence, start: int, length: int, channels: list[str]):
    frames, refs = [], []
    for i in range(start, start + length):
        f = seq.frame(i, channels=channels, finite_gbuffers=False)
        f.extras.update(seq.frame_extras())
        frames.append(f)
        refs.append(seq.reference(i).color)
    return frames, refs


def clip_loss(filt: TunableFilter, frames, refs, loss_fn: DenoiseLoss, scale: float):
    params = filt.params()
    state, prev, total, terms = None, None, 0.0, {}
    for f, ref in zip(frames, refs):
        out, state = filt.impl.step(f, state, params)
        loss, parts = frame_loss(loss_fn, out, ref, f, prev, scale)
        total = total + loss / len(frames)
        for n, v in parts.items():
            terms[n] = terms.get(n, 0.0) + float(v) / len(frames)
        prev = (out, ref)
    return total, terms


@torch.no_grad()
def evaluate(method: str, params, sequences: list[Path]) -> dict[str, dict]:
    from rtdenoise.denoise.runner import Denoiser

    den = Denoiser(method, params)
    res = {}
    for p in sequences:
        seq = Sequence(p)
        outs = [o for _, o, _ in den.run_sequence(seq)]
        res[p.name] = evaluate_frames(outs, seq, with_flip=False)["mean"]
    return res


def params_yaml(filt: TunableFilter, history: list[dict], val: dict, cfg: TuneConfig) -> str:
    p = filt.params(evaluation=True)
    doc = {"method": filt.method, "params": p.to_dict(),
           "tuning": {"learned": sorted(filt.raw), "bounds": {k: list(v) for k, v in filt.bounds.items()},
                      "validation": val, "history": history, "config": cfg.model_dump(mode="json")}}
    return yaml.safe_dump(doc, sort_keys=False)


def tune(cfg: TuneConfig, resume: bool = False, overwrite: bool = False, source: str = "tune config") -> dict:
    """Tune ``cfg.method``'s knobs; writes ``run.out/params.yaml``. The config's data and the run folder are
    checked before any file is written (a failed check leaves nothing); a folder that holds a run is refused
    unless ``resume`` (continue it, bit-identically) or ``overwrite``."""
    from rtdenoise.errors import ConfigError

    from .train import check_config, ensure_data

    out = Path(cfg.run.out)
    check_config(cfg, source)
    prepare_run_folder(out, cfg.model_dump(mode="json"), resume, overwrite, "params.yaml", "tuning run")
    ensure_data(cfg)
    seqs = [Sequence(p) for p in cfg.data.train]
    T = cfg.data.clip_frames
    short = [f"{s.path} has {len(s)}" for s in seqs if len(s) < T]
    if short:
        raise ConfigError(f"{source}: data.clip_frames is {T}, but " + "; ".join(short))
    if cfg.run.threads:
        torch.set_num_threads(cfg.run.threads)
    out.mkdir(parents=True, exist_ok=True)
    write_text_atomic(out / "config.yaml", dump_config(cfg))
    torch.manual_seed(cfg.run.seed)
    filt = TunableFilter(cfg)
    opt = torch.optim.Adam(filt.parameters(), lr=cfg.optim.lr)
    start = 0
    history: list[dict] = []
    skipped = 0
    latest = out / "checkpoints" / "latest.pt"
    if resume and latest.exists():
        blob = load_checkpoint(latest, filt, opt)
        start, history, skipped = blob["step"], list(blob.get("history", [])), int(blob.get("skipped", 0))
    loss_fn = DenoiseLoss(cfg.loss)
    runlog = RunLog(out, cfg.optim.steps, start, cfg.run.tensorboard, desc=f"tune {cfg.method}")
    stop = cfg.optim.steps if cfg.run.stop_after is None else min(cfg.optim.steps, start + cfg.run.stop_after)
    for step in range(start, stop):
        g = np.random.default_rng([cfg.run.seed, step])  # the clip is a function of the step: exact resume
        seq = seqs[int(g.integers(len(seqs)))]
        st = int(g.integers(len(seq) - T + 1))
        frames, refs = load_clip(seq, st, T, filt.channels(seq))
        loss, terms = clip_loss(filt, frames, refs, loss_fn, seq.meta.scale)
        opt.zero_grad(set_to_none=True)
        ok = bool(torch.isfinite(loss))
        if ok:
            loss.backward()
            ok = all(p.grad is None or bool(torch.isfinite(p.grad).all()) for p in filt.parameters())
        if ok:
            opt.step()
        else:
            skipped += 1
            log.warning("step %d: non-finite loss or gradient on %s frames %d-%d: update skipped", step, seq.path.name, st, st + T - 1)
        rec = {"loss": float(loss.detach()) if torch.isfinite(loss) else float("nan"), **terms,
               **{f"p/{k}": float(v.detach()) for k, v in filt.values().items() if k in filt.raw}}
        history.append({"step": step + 1, "loss": rec["loss"], "skipped": not ok})
        runlog.step(step + 1, rec, write=(step + 1) % cfg.run.log_every == 0 or step == start)
        done = step + 1
        if done % cfg.run.checkpoint_every == 0 or done == stop:
            # the history rides along, so a resumed run writes the params.yaml of an uninterrupted one
            save_checkpoint(out / "checkpoints" / f"step_{done:07d}.pt", done, filt, opt, history=history,
                            skipped=skipped)
    val = {}
    if cfg.data.val:
        start = filt.start_params.replace(**{k: v for k, v in filt.eval_settings.items()})
        val = {"default": evaluate(cfg.method, start, cfg.data.val),
               "tuned": evaluate(cfg.method, filt.params(evaluation=True), cfg.data.val)}
        runlog.record(stop, "val", {f"{w}/{s}/{m}": v for w, r in val.items() for s, ms in r.items() for m, v in ms.items()})
    write_text_atomic(out / "params.yaml", params_yaml(filt, history, val, cfg))
    runlog.record(stop, "summary", {"skipped_steps": skipped})
    runlog.close()
    finite = [h["loss"] for h in history if math.isfinite(h["loss"])]
    return {"steps": stop, "start": start, "first_loss": finite[0] if finite else None,
            "last_loss": finite[-1] if finite else None, "skipped": skipped, "val": val,
            "params": filt.params(evaluation=True).to_dict(), "out": str(out / "params.yaml")}


def load_tune_config(path: Path, overrides=()) -> TuneConfig:
    return load_config(path, overrides, schema=TuneConfig)
