"""The training loop of the recurrent network: clips with truncated BPTT, checkpoints that resume exactly,
validation with the metrics of ``rtdenoise eval``, DistributedDataParallel when launched by torchrun."""

from __future__ import annotations

import logging
import math
import time
from pathlib import Path

import torch
from torch.nn.parallel import DistributedDataParallel
from torch.utils.data import DataLoader

from rtdenoise.atomic import write_text_atomic
from rtdenoise.errors import TrainingCollapsed
from rtdenoise.evaluate import evaluate_frames
from rtdenoise.models import affinity
from rtdenoise.models.infer import build_model, model_channels, optional_channels, run_sequence, save_model
from rtdenoise.models.config import AffinityConfig, ModelConfig
from rtdenoise.models.encoding import feature_channels
from rtdenoise.models.network import RecurrentDenoiser, count_parameters, macs_per_output_pixel
from rtdenoise.models.warp import motion_at_output, warp_previous_output
from rtdenoise.sequence import Sequence

from . import distributed
from .checkpoint import load_checkpoint, prepare_run_folder, save_checkpoint
from .config import TrainConfig, dump_config
from .curves import plot_run
from .data import Clip, ClipDataset, StepSampler, collate
from .losses import DenoiseLoss
from .runlog import RunLog

log = logging.getLogger("rtdenoise.train")


def lr_lambda(cfg: TrainConfig):
    o = cfg.optim

    def f(step: int) -> float:
        if step < o.warmup_steps:
            return (step + 1) / o.warmup_steps
        if o.schedule == "constant":
            return 1.0
        t = (step - o.warmup_steps) / max(1, o.steps - o.warmup_steps)
        return 0.5 * (1 + math.cos(math.pi * min(1.0, t)))

    return f


def clip_loss(model, clip: Clip, loss_fn: DenoiseLoss, warmup: int) -> tuple[torch.Tensor, dict[str, float]]:
    """Run a clip through the recurrence; loss summed over the K frames after ``warmup`` (BPTT through all K)."""
    state = None
    ho, wo = clip.reference.shape[-2:]
    with torch.no_grad():
        for t in range(warmup):
            _, state = model(clip.frame(t), state, (wo, ho))
    state = state.detach() if state is not None else None
    scale = _scale(model, wo / clip.inputs["color"].shape[-1])
    total, terms, prev = 0.0, {}, None
    k = clip.reference.shape[1] - warmup
    for t in range(warmup, warmup + k):
        frame = clip.frame(t)
        out, state = model(frame, state, (wo, ho))
        ref = clip.reference[:, t]
        loss, parts = frame_loss(loss_fn, out, ref, frame, prev, scale)
        total = total + loss / k
        for n, v in parts.items():
            terms[n] = terms.get(n, 0.0) + float(v) / k
        prev = (out, ref)
    return total, terms


def frame_loss(loss_fn: DenoiseLoss, out: torch.Tensor, ref: torch.Tensor, frame, prev: tuple | None, scale: float):
    """Loss of one output frame (B, 3, Ho, Wo). The temporal term compares with the previous (output, reference),
    both warped to this frame by its motion vectors; disoccluded (off-screen) history is masked out."""
    ho, wo = out.shape[-2:]
    out_prev_w = ref_prev_w = onscreen = None
    if prev is not None and frame.motion is not None:
        m_out = motion_at_output(torch.nan_to_num(frame.motion), frame.jitter, scale, (wo, ho))
        both, onscreen = warp_previous_output(torch.cat(prev, 1), m_out, scale)
        out_prev_w, ref_prev_w = both[:, :3], both[:, 3:]
    return loss_fn(out, ref, out_prev_w, ref_prev_w, onscreen)


def _scale(model, clip_scale: float) -> float:
    """The model's scale; a model that serves every scale (no ``cfg.scale``) takes the clip's."""
    m = model.module if isinstance(model, DistributedDataParallel) else model
    return getattr(m.cfg, "scale", clip_scale)


@torch.no_grad()
def validate(model: RecurrentDenoiser | affinity.AffinityDenoiser, sequences: list[Path], with_flip: bool = False) -> dict[str, dict]:
    model.eval()
    res = {}
    for p in sequences:
        seq = Sequence(p)
        outs = list(run_sequence(model, seq))
        res[p.name] = evaluate_frames(outs, seq, with_flip=with_flip)["mean"]
    model.train()
    return res


def record_split(runlog: RunLog, step: int, split: str, scores: dict[str, dict]) -> None:
    """Log each sequence's mean metrics (kind ``SPLIT/NAME``) and their mean over the split (``SPLIT/mean``)."""
    for name, m in scores.items():
        runlog.record(step, f"{split}/{name}", m)
    keys = sorted(set().union(*(set(k for k, v in m.items() if isinstance(v, (int, float))) for m in scores.values())))
    means = {}
    for k in keys:  # halo_db is NaN where no emitter is in view: the mean over the sequences that have one
        vals = [m[k] for m in scores.values() if k in m and math.isfinite(m[k])]
        if vals:
            means[k] = sum(vals) / len(vals)
    runlog.record(step, f"{split}/mean", means)


def _data_folders(cfg) -> list[Path]:
    # tune's data section has train and val only
    return list(cfg.data.train) + list(cfg.data.val) + list(getattr(cfg.data, "test", []))


def ensure_data(cfg) -> None:
    """Render the configured data sets whose sequences are missing (deterministic: config + seeds rebuild them)."""
    from rtdenoise.data_gen.missing import render_missing

    render_missing(cfg.data.renders, _data_folders(cfg))


def config_problems(cfg) -> list[str]:
    """What a train (or tune) config refers to that is not there, found before any work: data folders that exist
    nowhere and that no ``data.renders`` entry renders, broken render configs, a missing ``run.init``."""
    from rtdenoise.data_gen.missing import data_problems

    problems = data_problems(cfg.data.renders, _data_folders(cfg), key="data.renders")
    init = getattr(cfg.run, "init", None)
    if init is not None and not Path(init).is_file():
        problems.append(f"run.init: {init}: no such model file")
    return problems


def check_config(cfg, source: str = "config") -> None:
    """Raise one :class:`~rtdenoise.errors.ConfigError` that lists every problem of :func:`config_problems`."""
    from rtdenoise.errors import ConfigError

    problems = config_problems(cfg)
    if problems:
        raise ConfigError(f"{source}: " + "; ".join(problems))


def init_state(init: RecurrentDenoiser | affinity.AffinityDenoiser, target: ModelConfig | AffinityConfig,
               where) -> dict:
    """The init model's weights for a model of config ``target``: the same config, or the same with inputs appended
    at the end of ``model.inputs`` (fine-tuning with a new input). New input channels of the first convolution get
    zero weights, so the expanded network starts out computing exactly what the init model computes."""
    sd = dict(init.state_dict())
    if init.cfg == target:
        return sd
    if isinstance(target, AffinityConfig) and isinstance(init.cfg, AffinityConfig):
        if init.cfg.gradient_input or init.cfg.model_copy(update={"gradient_input": True}) != target:
            raise ValueError(f"run.init {where}: its model config {init.cfg} differs from model: {target} (only "
                             f"gradient_input can be switched on for an init model)")
        key = "unet.enc1.0.0.weight"
        w = sd[key]
        sd[key] = torch.cat([w, w.new_zeros(w.shape[0], 1, *w.shape[2:])], 1)  # lambda: the last U-Net input
        log.info("run.init %s: the lambda input starts with zero weights", where)
        return sd
    if isinstance(target, AffinityConfig) or isinstance(init.cfg, AffinityConfig):
        raise ValueError(f"run.init {where}: its model config {init.cfg} differs from model: {target}")
    old, new = init.cfg.inputs, target.inputs
    if init.cfg.model_copy(update={"inputs": new}) != target or new[:len(old)] != old:
        raise ValueError(f"run.init {where}: its model config {init.cfg} differs from model: {target} (only inputs "
                         f"appended at the end of model.inputs can be added to an init model)")
    key = "lr_enc.0.0.weight"
    w = sd[key]
    extra = feature_channels(new) - feature_channels(old)
    sd[key] = torch.cat([w, w.new_zeros(w.shape[0], extra, *w.shape[2:])], 1)
    log.info("run.init %s: new inputs %s start with zero weights", where, new[len(old):])
    return sd


def train(cfg: TrainConfig, resume: bool = False, overwrite: bool = False, source: str = "train config") -> dict:
    """Train ``cfg``'s model into ``run.out``. A folder that holds a run is refused unless ``resume`` (continue it
    from its latest checkpoint, bit-identically) or ``overwrite`` (start again); the config's data and init are
    checked before any work (:func:`check_config`)."""
    d = distributed.init()
    out = Path(cfg.run.out)
    if d.main:
        check_config(cfg, source)
        prepare_run_folder(out, cfg.model_dump(mode="json"), resume, overwrite, "model.pt", "training run")
        ensure_data(cfg)
    if d.active:
        torch.distributed.barrier()
    if cfg.run.threads:
        torch.set_num_threads(cfg.run.threads)
    if d.main:
        out.mkdir(parents=True, exist_ok=True)
        write_text_atomic(out / "config.yaml", dump_config(cfg))
    torch.manual_seed(cfg.run.seed)
    model = build_model(cfg.model).to(d.device)
    if cfg.run.init is not None:
        from rtdenoise.models.infer import load_model

        init = load_model(cfg.run.init)
        model.load_state_dict(init_state(init, cfg.model, cfg.run.init))
    every_scale = isinstance(cfg.model, AffinityConfig)
    ds = ClipDataset(cfg.data.train, model_channels(cfg.model) + optional_channels(cfg.model), cfg.data.clip_frames, cfg.data.crop,
                     cfg.data.augment, cfg.data.exposure, cfg.run.seed, cfg.data.warmup_frames,
                     mixed_scales=every_scale, batch=cfg.data.batch)
    if not every_scale and abs(ds.scale - cfg.model.scale) > 1e-6:
        raise ValueError(f"model.scale {cfg.model.scale} but the training sequences have scale {ds.scale}")
    opt = torch.optim.AdamW(model.parameters(), lr=cfg.optim.lr, weight_decay=cfg.optim.weight_decay)
    sched = torch.optim.lr_scheduler.LambdaLR(opt, lr_lambda(cfg))
    start = 0
    latest = out / "checkpoints" / "latest.pt"
    if resume and latest.exists():
        start = load_checkpoint(latest, model, opt, sched)["step"]
        log.info("resumed %s at step %d", latest, start)
    net = DistributedDataParallel(model) if d.active else model
    loss_fn = DenoiseLoss(cfg.loss).to(d.device)
    loader = DataLoader(ds, batch_size=cfg.data.batch, collate_fn=collate, num_workers=cfg.data.workers,
                        sampler=StepSampler(start, cfg.optim.steps, cfg.data.batch, d.rank, d.world),
                        persistent_workers=False)
    runlog = RunLog(out, cfg.optim.steps, start, cfg.run.tensorboard, enabled=d.main)
    if d.main and start == 0:
        macs = (affinity.macs_per_output_pixel(build_model(cfg.model))["total"] if every_scale
                else macs_per_output_pixel(RecurrentDenoiser(cfg.model)))
        runlog.record(0, "model", {"params": count_parameters(model), "macs_per_px": macs})
    history = []
    zero_grad_run = 0
    t0 = time.perf_counter()
    step = start
    stop = cfg.optim.steps if cfg.run.stop_after is None else min(cfg.optim.steps, start + cfg.run.stop_after)
    for step, clip in zip(range(start, stop), loader):
        clip = clip.to(d.device)
        loss, terms = clip_loss(net, clip, loss_fn, cfg.data.warmup_frames)
        opt.zero_grad(set_to_none=True)
        loss.backward()
        gnorm = torch.nn.utils.clip_grad_norm_(model.parameters(), cfg.optim.grad_clip)
        if torch.isfinite(gnorm):
            opt.step()
        else:  # a non-finite gradient (e.g. a corrupt frame) skips the update instead of poisoning the weights
            log.warning("step %d: non-finite gradient norm, update skipped", step)
        sched.step()
        zero_grad_run = zero_grad_run + 1 if float(gnorm) == 0.0 else 0
        if cfg.optim.stall_steps and zero_grad_run >= cfg.optim.stall_steps:
            raise TrainingCollapsed(
                f"{out}: the gradient has been exactly 0 for {zero_grad_run} steps (to step {step + 1}): the network "
                f"has collapsed (its kernel softmax saturated or every ReLU died) and cannot learn again. Restart "
                f"with a lower optim.lr (now {cfg.optim.lr:g}); optim.stall_steps=0 turns this check off")
        scalars = {"loss": float(loss.detach()), **terms, "lr": sched.get_last_lr()[0], "grad_norm": float(gnorm)}
        history.append(scalars["loss"])
        runlog.step(step + 1, scalars, write=(step + 1) % cfg.run.log_every == 0 or step == start)
        done = step + 1
        if d.main and (done % cfg.run.checkpoint_every == 0 or done in (cfg.optim.steps, stop)):
            save_checkpoint(out / "checkpoints" / f"step_{done:07d}.pt", done, model, opt, sched, config=cfg.model_dump(mode="json"))
        if d.main and (done % cfg.run.val_every == 0 or done == cfg.optim.steps):
            for split, seqs in (("val", cfg.data.val), ("test", cfg.data.test)):
                if seqs:
                    record_split(runlog, done, split, validate(model, seqs))
            plot_run(out)
    disagreement = distributed.weights_disagreement(model, d)
    summary = {"steps": stop, "start": start, "finished": stop == cfg.optim.steps, "wall_s": time.perf_counter() - t0,
               "first_loss": history[0] if history else None, "last_loss": history[-1] if history else None,
               "ranks": d.world, "rank_weight_disagreement": disagreement}
    if d.main:
        runlog.record(stop, "summary", summary)
        save_model(out / "model.pt", model, {"config": cfg.model_dump(mode="json"), "summary": summary})
        plot_run(out)
    runlog.close()
    distributed.shutdown(d)
    return summary
