"""The host side of a training run: the chunk loop between jitted training chunks, with evaluation, metric sinks,
checkpoints, a time limit and a divergence stop; resume, split, and loading a run back. Usable from the CLI
(`sppo train`) and from notebooks (`train_run`). The run directory's layout: `experiments.rundir`.
"""

from __future__ import annotations

import dataclasses
import datetime
import json
import math
import os
import pickle
import platform
import shutil
import sys
import time
import zipfile

import numpy as np

from experiments.rundir import RunDir, RunError, git_revision, versions, write_json
from experiments.sinks import Chunk, MetricSinks, Progress
from sppo_jax.config import ConfigError, TrainConfig


def parse_seeds(spec: str | int | None) -> list:
    """ "3" -> [3]; "0-6" -> [0..6]; "0,2,5" -> [0, 2, 5]."""
    if spec is None:
        return [0]
    if isinstance(spec, int):
        return [spec]
    try:
        out = []
        for part in str(spec).split(","):
            a, sep, b = part.partition("-")
            out.extend(range(int(a), int(b) + 1) if sep else [int(a)])
    except ValueError:
        raise ConfigError(f"bad seeds {spec!r}: use e.g. 0, 0-6 or 0,2,5") from None
    if not out or len(set(out)) != len(out) or min(out) < 0:
        raise ConfigError(f"bad seeds {spec!r}: need distinct non-negative integers")
    return out


def seed_keys(seeds, offset: int = 0):
    """The stacked PRNG keys ``PRNGKey(seed + offset)`` of the seeds (offsets keep evaluation keys apart)."""
    import jax

    return jax.vmap(jax.random.PRNGKey)(np.asarray(seeds) + offset)


def seed_state(state, i: int):
    """Seed ``i``'s slice of a seed-stacked pytree."""
    import jax

    return jax.tree.map(lambda x: x[i], state)


SPLIT_SUMMARY_PER_SEED = ("params_checksum", "final_eval_return")  # summary lists with one entry per seed
SPLIT_SUMMARY_DROPPED = ("transitions_per_s", "seeds")  # all seeds' rate together; the split sets its own seeds


def split_run(path: str, out_dir: str, force: bool = False) -> list:
    """Split the multi-seed run in ``path`` into one run directory per seed, ``out_dir/<name>-seed<N>``.

    Each is a run of its own that `sppo train --resume` continues, e.g. where the seeds no longer fit in memory
    together (vmapped seeds are independent: seed N of the split computes what seed N of the vmapped run would,
    up to float reordering). It holds the run's config with ``seeds: [N]``, the seed's metrics, designs and
    slice of ``learner.npz`` (so it resumes with fresh Adam states and reset envs, as a run moved to another
    machine: docs/cli.md, sppo train), and the summary with the seed's entries; ``split_from`` in config.json
    names the source run, its seeds and the update. `sppo report` pools the splits of one method like seeds of
    one run. The source is only read. Returns the new directories."""
    from sppo_jax import checkpoint as ckpt

    rd = RunDir(path)
    meta = rd.read_config()
    seeds = list(meta.get("seeds") or [])
    if len(seeds) < 2:
        raise RunError(f"{path} has seeds {seeds}: nothing to split")
    arrays, lmeta, upd = _latest_learner(rd, seeds)
    summary, rows = rd.read_summary(), rd.read_metrics()
    name = os.path.basename(os.path.normpath(path))
    dests = [os.path.join(out_dir, f"{name}-seed{s}") for s in seeds]
    for d in dests:
        if os.path.isdir(d) and os.listdir(d) and not force:
            raise RunError(f"{d} already holds a run; use --force to overwrite it")
    origin = {"run": name, "seeds": seeds, "update": upd}
    for i, (seed, d) in enumerate(zip(seeds, dests)):
        if os.path.isdir(d):
            shutil.rmtree(d)
        os.makedirs(os.path.join(d, "designs"))
        one = RunDir(d)
        write_json(one.config_path, {**meta, "seeds": [seed], "split_from": origin})
        with open(one.metrics_path, "w") as f:
            f.writelines(json.dumps(r) + "\n" for r in rows if r.get("seed", 0) == seed)
        if summary:
            write_json(one.summary_path, _seed_summary(summary, i, seeds))
        part = {k: a[i : i + 1] for k, a in arrays.items()}
        ckpt.write_learner_arrays(one.learner_path, part, {**lmeta, "seeds": [seed], "split_from": origin})
        if os.path.isdir(rd.designs_dir):
            for fn in sorted(os.listdir(rd.designs_dir)):
                if os.path.splitext(fn)[0] == f"seed{seed}":
                    shutil.copy2(os.path.join(rd.designs_dir, fn), os.path.join(one.designs_dir, fn))
    return dests


def _latest_learner(rd: RunDir, seeds: list) -> tuple[dict, dict, int]:
    """(arrays, meta, update) of the run's learner file, which a split needs to be of the latest update and to hold
    one entry per seed in every array."""
    from sppo_jax import checkpoint as ckpt

    source, upd = rd.resume_source()
    if source != "learner" and not (
        os.path.exists(rd.learner_path) and int(ckpt.read_learner_meta(rd.learner_path)["update"]) == upd
    ):
        raise RunError(
            f"{rd.path}: learner.npz is missing or older than checkpoint {upd}; a split needs the "
            "learner file of the latest update"
        )
    arrays, lmeta = ckpt.read_learner(rd.learner_path)
    for k, a in arrays.items():  # the file holds only non-empty arrays (`checkpoint._flat`)
        if a.ndim == 0 or a.shape[0] != len(seeds):
            raise RunError(f"{rd.learner_path}: {k} has shape {list(a.shape)}, not one entry per seed ({len(seeds)})")
    return arrays, lmeta, upd


def _seed_summary(summary: dict, i: int, seeds: list) -> dict:
    """The summary of seed ``i`` of a split: its entries of the per-seed lists, without the all-seeds rate."""
    s = {k: v for k, v in summary.items() if k not in SPLIT_SUMMARY_DROPPED}
    for k in SPLIT_SUMMARY_PER_SEED:
        if isinstance(s.get(k), list) and len(s[k]) == len(seeds):
            s[k] = [s[k][i]]
    return {"seeds": [seeds[i]], **s}


def first_nonfinite(checksums, seeds, first_update: int) -> dict | None:
    """{"seed", "update"} of the earliest non-finite parameter checksum in a chunk's [seeds, updates] array
    (update numbers start after ``first_update``), or None when every seed's parameters are finite."""
    bad = ~np.isfinite(np.asarray(checksums))
    if not bad.any():
        return None
    j = int(np.argmax(bad.any(axis=0)))  # the earliest update with a bad seed, then the first such seed
    return {"seed": seeds[int(np.argmax(bad[:, j]))], "update": first_update + j + 1}


def pipeline_refill(trainer, start: int, total: int) -> list | None:
    """[first, last] updates after a resume at ``start`` whose leader batches hold only episodes begun after it:
    lagged envs restart from the initial body, and an episode of the longest kind needs
    ceil(max_episode_steps / unroll_length) updates to finish. None for the reference sampler, whose every update
    starts from the initial body anyway."""
    if not trainer.config.lagged:
        return None
    k = math.ceil(trainer.max_episode_steps / trainer.unroll_length)
    return [start + 1, min(start + k, total)] if start < total else None


@dataclasses.dataclass(frozen=True)
class CheckpointPolicy:
    """When a training call saves its state (checkpoint and learner file, `RunDir.save`): every ``every`` updates
    and at the last update (never with 0 or None), and when it stops for its time limit: before a chunk that would
    end past ``time_limit_s`` seconds of training (compile included; None: no limit)."""

    run: RunDir
    meta: dict
    every: int | None
    time_limit_s: float | None

    def out_of_time(self, u: int, total: int, predicted_s: float) -> bool:
        """Whether the run, at update ``u``, stops rather than run past the limit at ``predicted_s``."""
        return bool(self.time_limit_s) and u < total and predicted_s > self.time_limit_s

    def after_chunk(self, u: int, n: int, total: int, state, out_of_time: bool) -> None:
        """Save ``state`` where a chunk of ``n`` updates that reached update ``u`` is due a checkpoint."""
        if (self.every and (u % self.every < n or u >= total)) or out_of_time:
            self.run.save(u, state, self.meta)


@dataclasses.dataclass
class Tally:
    """What the chunk loop of one training call counted: its start time, the first chunk's seconds (compile and
    run), updates and valid transitions (all seeds), the latest evaluation, and why it stopped early, if it did."""

    start: float
    jit_s: float | None = None
    updates: int = 0
    transitions: float = 0.0
    last_eval: dict = dataclasses.field(default_factory=dict)
    diverged: dict | None = None
    stopped_early: bool = False

    def add(self, chunk: Chunk) -> None:
        if self.jit_s is None:
            self.jit_s = chunk.seconds
        self.updates += chunk.size
        self.transitions += chunk.collected


def chunk_loop(trainer, chunk_fn, state, seeds, start: int, sinks, policy: CheckpointPolicy, progress: Progress):
    """Train chunk after chunk from update ``start`` to ``config.num_updates``: write each chunk's metrics to
    ``sinks``, evaluate where due, checkpoint by ``policy``, and stop early where a seed's parameters are no longer
    finite (before checkpointing them) or the next chunk would pass the time limit. Returns (state, Tally)."""
    import jax

    total, tally = trainer.config.num_updates, Tally(time.time())
    u = start
    while u < total:
        tc = time.time()
        state, m = chunk_fn(state)
        m = jax.device_get(m)  # {key: [seeds, chunk]}
        chunk = Chunk(m, u, time.time() - tc)
        u = chunk.end
        tally.add(chunk)
        tally.diverged = first_nonfinite(m["params_checksum"], seeds, chunk.start)
        # the next chunk is predicted to take as long as this one, except after the first (compile) chunk
        nxt = chunk.seconds if tally.updates > chunk.size else 0.0
        out_of_time = policy.out_of_time(u, total, time.time() - tally.start + nxt)
        if _eval_due(trainer.config.eval_interval, u, chunk.size, total, out_of_time):
            chunk.evaluation = tally.last_eval = _evaluate(trainer, state)
        sinks.write(chunk.records(seeds))
        _show(progress, chunk, tally, total)
        if tally.diverged:
            progress.log(
                f"{progress.tag} seed {tally.diverged['seed']}: parameters are not finite after update "
                f"{tally.diverged['update']}; stopping (the last checkpoint holds the state before)"
            )
            break
        policy.after_chunk(u, chunk.size, total, state, out_of_time)
        if out_of_time:
            tally.stopped_early = True
            progress.log(
                f"{progress.tag} time limit: stopped after update {u}/{total}; continue with "
                f"`sppo train --resume {policy.run.path}`"
            )
            break
    return state, tally


def _eval_due(interval: int, u: int, n: int, total: int, out_of_time: bool) -> bool:
    """Evaluate where a chunk of ``n`` updates ending at ``u`` passes a multiple of ``interval``, at the last update,
    and at a time-limited stop (so a run's last evaluation is of its final state); never with interval 0."""
    return bool(interval) and (u % interval < n or u >= total or out_of_time)


def _evaluate(trainer, state) -> dict:
    """The deterministic evaluation of every seed at its current update, with each seed's own evaluation key
    (`sppo_jax.train.update_keys`), {key: [seeds]} on the host."""
    import jax

    return jax.device_get(trainer.jit_evaluate_seeds(state))


def _show(progress: Progress, chunk: Chunk, tally: Tally, total: int) -> None:
    """The progress after ``chunk``: rate and ETA of this call so far, mean training and evaluation returns."""
    if not progress.enabled:
        return
    el = time.time() - tally.start
    tr = np.asarray(chunk.metrics["train/episode_return"])[:, -1]
    ev = np.nanmean(np.asarray(tally.last_eval["eval/episode_return"])) if tally.last_eval else None
    progress.update(
        chunk.end,
        chunk.size,
        rate=tally.transitions / max(el, 1e-9),
        eta=(total - chunk.end) * el / max(tally.updates, 1),
        train_return=np.nanmean(tr) if np.isfinite(tr).any() else float("nan"),
        eval_return=ev,
    )


def train_run(
    config: TrainConfig,
    run_dir: str,
    seeds=(0,),
    resume: bool = False,
    force: bool = False,
    checkpoint_every: int = 10,
    progress: bool = True,
    devices: int | None = None,
    time_limit_s: float | None = None,
    log=print,
) -> dict:
    """Train ``config`` for every seed in ``seeds`` (vmapped in one process) into ``run_dir``.

    Returns a summary dict (final train/eval returns per seed, wall-clock, transitions/s, jit seconds).
    ``resume``: continue from the directory's latest checkpoint (its config wins; ``config.num_updates`` may
    raise the target). Existing runs are never overwritten unless ``force``. ``devices``: split the env batch
    over this many devices (default: all that jax sees; `sppo_jax.sharding`). ``time_limit_s``: stop before a
    chunk that would end past this many seconds of training (`CheckpointPolicy`), checkpoint, evaluate, and mark
    the summary ``stopped_early``; ``resume`` goes on. ``wall_clock_total_s`` adds the earlier calls'
    ``wall_clock_s``, ``calls`` counts them and ``devices`` names each one's device (`RunDir.earlier_calls`).
    A resume from the learner file alone restarts Adam and the envs; ``learner_resumes`` lists those updates."""
    from sppo_jax import sharding
    from sppo_jax.config import EVOLUTION_METHODS
    from sppo_jax.train import make_train

    if config.method in EVOLUTION_METHODS:
        return train_evolution_run(config, run_dir, seeds, resume, force, progress, log)
    rd, mesh, seeds, prior = RunDir(run_dir), sharding.make_mesh(devices), list(seeds), None
    if resume:
        config, seeds = rd.resumed_config(config, seeds)
    else:
        prior = _resolve_prior(config, run_dir)
        rd.create(force)
    trainer = make_train(_checked(config, mesh))
    cfg = trainer.config
    meta, keys, tag = run_meta(trainer, seeds, mesh), seed_keys(seeds), f"[{cfg.task}/{cfg.method}]"
    t0 = time.time()
    state, source = _initial_state(trainer, rd, keys, meta, resume, log, prior)
    state, chunk_fn = _place(trainer, state, mesh)
    init_s = time.time() - t0
    start = int(np.asarray(state.update)[0])
    summary, prev_wall = _call_summary(rd, seeds, meta["device"], resume, tag, log)
    if source == "learner":
        _note_learner_resume(summary, trainer, start, tag, log)
    policy = CheckpointPolicy(rd, meta, checkpoint_every, time_limit_s)
    with MetricSinks(rd.metrics_path, rd.tb_dir) as sinks, Progress(tag, start, cfg.num_updates, log, progress) as bar:
        state, tally = chunk_loop(trainer, chunk_fn, state, seeds, start, sinks, policy, bar)
    if tally.diverged:
        summary["diverged"] = tally.diverged
    if tally.stopped_early:
        summary["stopped_early"] = True
    summary.update(_call_results(state, seeds, tally, prev_wall, init_s, summary.get("calls", 1)))
    if not tally.diverged:
        export_designs(trainer, state, seeds, rd.designs_dir)
    write_json(rd.summary_path, summary)
    if tally.diverged:
        d = tally.diverged
        raise RunError(
            f"training diverged: seed {d['seed']} has non-finite parameters after update {d['update']} "
            f"(metrics up to there are in {rd.metrics_path})"
        )
    return summary


def train_evolution_run(
    config: TrainConfig, run_dir: str, seeds=(0,), resume: bool = False, force: bool = False, progress=True, log=print
) -> dict:
    """An NGE / ESS run (`sppo_jax.evolution`; docs/algorithm.md, the evolutionary baselines): ``num_updates``
    generations of every seed's population (seeds vmapped), one metrics.jsonl row per seed and generation (the
    best candidate's fitness as ``eval/episode_return``, transitions so far as the step), the best body of each
    seed in designs/ and summary.json. No checkpoints: a run is one call (``resume`` is refused)."""
    import jax

    import morphologies as M
    from sppo_jax.evolution import make_evolution

    if resume:
        raise RunError(f"method {config.method!r} runs have no checkpoints to resume; start a new run")
    rd, seeds, tag = RunDir(run_dir), list(seeds), f"[{config.task}/{config.method}]"
    rd.create(force)
    evo = make_evolution(config)
    meta = {
        "config": config.to_dict(),
        "seeds": seeds,
        "task": config.task,
        "method": config.method,
        "versions": versions(),
        "git_revision": git_revision(),
        "platform": platform.platform(),
        "device": str(jax.devices()[0].device_kind),
        "created": datetime.datetime.now().isoformat(),
        "transitions_per_update": evo.transitions_per_generation,
    }
    write_json(rd.config_path, meta)
    t0 = time.time()
    state, step, jit_s, fitness = _evolution_programs(evo, seeds) + (None, None)
    with MetricSinks(rd.metrics_path, rd.tb_dir) as sinks:
        for g in range(config.num_updates):
            tc = time.time()
            state, m = step(state)
            m = jax.device_get({k: v.reshape(len(seeds), 1) for k, v in m.items()})
            chunk = Chunk(m, g, time.time() - tc)
            jit_s = chunk.seconds if jit_s is None else jit_s
            sinks.write(chunk.records(seeds))
            fitness = np.asarray(m["eval/episode_return"])[:, 0]
            if progress:
                best = ", ".join(f"{x:.2f}" for x in fitness)
                log(f"{tag} generation {g + 1}/{config.num_updates}: best fitness {best}")
    os.makedirs(rd.designs_dir, exist_ok=True)
    for si, seed in enumerate(seeds):
        morph = jax.device_get(evo.best_design(seed_state(state, si) if len(seeds) > 1 else state))
        base = os.path.join(rd.designs_dir, f"seed{seed}")
        with open(base + ".xml", "w") as f:
            f.write(M.to_mjcf(evo.env.template, morph))
        write_json(base + ".json", design_json(evo.env.template, morph))
        np.savez(base + ".npz", **{k: np.asarray(getattr(morph, k)) for k in MORPH_FIELDS})
    wall = time.time() - t0
    summary = {
        "updates": config.num_updates,
        "wall_clock_s": wall,
        "wall_clock_total_s": wall,
        "calls": 1,
        "jit_s": jit_s,
        "transitions_per_s": float(np.sum(state.transitions)) / max(wall, 1e-9),
        "final_eval_return": [float(x) for x in np.asarray(fitness if fitness is not None else [np.nan] * len(seeds))],
    }
    write_json(rd.summary_path, summary)
    return summary


def _evolution_programs(evo, seeds: list) -> tuple:
    """(initial state, generation step) of an evolution run: one seed unbatched (the programs the tests compile),
    several vmapped."""
    import jax

    if len(seeds) == 1:
        return jax.jit(evo.init)(seed_keys(seeds)[0]), evo.jit_generation
    return jax.jit(jax.vmap(evo.init))(seed_keys(seeds)), jax.jit(jax.vmap(evo.generation))


def _checked(config: TrainConfig, mesh) -> TrainConfig:
    """``config`` (validated on construction), with an env batch that splits evenly over the mesh's devices."""
    if mesh.devices.size > 1 and config.num_envs % mesh.devices.size:
        raise ConfigError(
            f"num_envs ({config.num_envs}) must be divisible by the number of devices "
            f"({mesh.devices.size}); pick --devices or num_envs accordingly"
        )
    return config


def run_meta(trainer, seeds: list, mesh) -> dict:
    """config.json of a run: the config, seeds and where and with what it was trained."""
    import jax

    cfg = trainer.config
    return {
        "config": cfg.to_dict(),
        "seeds": seeds,
        "task": cfg.task,
        "method": cfg.method,
        "versions": versions(),
        "git_revision": git_revision(),
        "platform": platform.platform(),
        "device": str(jax.devices()[0].device_kind),
        "created": datetime.datetime.now().isoformat(),
        "transitions_per_update": trainer.transitions_per_update,
        "num_devices": int(mesh.devices.size),
    }


def _resolve_prior(config: TrainConfig, run_dir: str):
    """The checked morphology prior of a new run (`experiments.prior.resolve`), None without one."""
    from experiments import prior

    return prior.resolve(config, run_dir) if config.morph_prior is not None else None


def _initial_state(trainer, rd: RunDir, keys, meta: dict, resume: bool, log, prior=None):
    """(state, source): the seeds' initial TrainState, or on ``resume`` the run's saved one (source "checkpoint"
    or "learner", `RunDir.restore`); a new run starts from its morphology ``prior`` where it has one
    (`experiments.prior.apply`, recorded in config.json as ``morph_prior``) and writes config.json (source None)."""
    state = trainer.init_seeds(keys)
    if prior is not None:
        from experiments import prior as morph_prior

        state, meta["morph_prior"] = morph_prior.apply(trainer, state, prior)
        log(
            f"[{trainer.config.task}] morphology prior: leader and design critics of {prior.run} "
            f"({prior.task}/{prior.method}, seed {prior.seed}, update {prior.update}; {prior.chosen_by})"
        )
    if not resume:
        write_json(rd.config_path, meta)
        return state, None
    state, source, _ = rd.restore(trainer, state, trainer.config.task, log=log)
    return state, source


def _place(trainer, state, mesh):
    """(state, chunk function): the state on the device, or sharded over a mesh of several with its sharded
    training chunk (`sppo_jax.sharding`)."""
    import jax

    from sppo_jax import sharding

    if mesh.devices.size > 1:
        state = sharding.shard_state(state, trainer.config.num_envs, mesh)
        return state, sharding.sharded_train_chunk(trainer, state, mesh)
    return jax.device_put(state), trainer.jit_train_chunk_seeds


def _call_summary(rd: RunDir, seeds: list, device: str, resume: bool, tag: str, log) -> tuple[dict, float]:
    """The summary's opening keys for this call (seeds; on a resume what `RunDir.earlier_calls` carries over; every
    call's device, this one's last) and the earlier calls' wall-clock seconds."""
    carried, prev_wall = {"devices": []}, 0.0
    if resume:
        try:
            carried, prev_wall = rd.earlier_calls()
        except (RunError, TypeError, ValueError, AttributeError):
            log(f"{tag} {rd.summary_path} is unreadable; wall_clock_total_s counts this call only")
    summary = {"seeds": seeds, **carried}
    summary["devices"] = summary["devices"] + [device]  # a run continued on another machine lists both
    return summary, prev_wall


def _note_learner_resume(summary: dict, trainer, start: int, tag: str, log) -> None:
    """Record a resume from the learner file at update ``start`` (Adam and the envs start afresh) and warn of the
    updates whose leader batches the restarted envs truncate (`pipeline_refill`)."""
    summary["learner_resumes"] = summary.get("learner_resumes", []) + [start]
    refill = pipeline_refill(trainer, start, trainer.config.num_updates)
    if refill:
        summary["pipeline_refill"] = summary.get("pipeline_refill", []) + [refill]
        log(
            f"{tag} warning: the envs restart from the initial body, so updates "
            f"{refill[0]}-{refill[1]} see only episodes that began after the resume (length-truncated "
            "leader batches, listed in summary.json as pipeline_refill); a full checkpoint keeps the envs"
        )


def _call_results(state, seeds: list, tally: Tally, prev_wall: float, init_s: float, calls: int) -> dict:
    """The summary's results of this call: updates, wall-clock (this call's and all calls'), init and first-chunk
    (compile) seconds, transitions per second, each seed's parameter checksum and final evaluation return."""
    import jax

    from experiments.sinks import clean
    from sppo_jax.train import params_checksum

    wall = time.time() - tally.start
    final = tally.last_eval.get("eval/episode_return", [np.nan] * len(seeds))
    return {
        "updates": int(np.asarray(state.update)[0]),
        "wall_clock_s": wall,
        "wall_clock_total_s": prev_wall + wall,
        "calls": calls,
        "init_s": init_s,
        "jit_s": tally.jit_s,
        "transitions_per_s": tally.transitions / max(wall, 1e-9),
        "params_checksum": [float(x) for x in np.asarray(jax.vmap(params_checksum)(state))],
        "final_eval_return": [clean(x) for x in np.asarray(final)],
    }


def load_run(path: str):
    """(trainer, seed-stacked state, seeds, run config meta) of a run directory's latest checkpoint: what
    `sppo eval|export|render` and notebooks start from."""
    import jax

    from sppo_jax.train import make_train

    rd = RunDir(path)
    meta = rd.read_config()
    cfg, seeds = rd.train_config("run config")
    trainer = make_train(cfg)
    keys = seed_keys(seeds)
    source, _ = rd.resume_source()
    # a checkpoint restores into shapes alone; a learner file into a real state (for the parts it does not hold)
    target = jax.eval_shape(trainer.init_seeds, keys) if source == "checkpoint" else trainer.init_seeds(keys)
    state, _, _ = rd.restore(trainer, target, cfg.task)
    return trainer, jax.device_put(state), seeds, meta


def export_designs(trainer, state, seeds, out_dir: str) -> list:
    """The deterministic design of every seed as MJCF + JSON + NPZ (the Morphology arrays, from which `sppo report`
    draws the design's picture without the checkpoint; `sppo export` makes one from a checkpoint)."""
    import jax

    import morphologies as M

    os.makedirs(out_dir, exist_ok=True)
    paths = []
    for si, seed in enumerate(seeds):
        morph = jax.device_get(trainer.jit_design(seed_state(state, si), jax.random.PRNGKey(seed)))
        base = os.path.join(out_dir, f"seed{seed}")
        with open(base + ".xml", "w") as f:
            f.write(M.to_mjcf(trainer.env.template, morph))
        write_json(base + ".json", design_json(trainer.env.template, morph))
        np.savez(base + ".npz", **{k: np.asarray(getattr(morph, k)) for k in MORPH_FIELDS})
        paths.append(base)
    return paths


MORPH_FIELDS = ("exists", "theta", "order", "next_order")


def load_design(path: str):
    """The Morphology saved by `export_designs` as ``seed<N>.npz``."""
    import morphologies as M

    try:
        with np.load(path) as z:
            return M.Morphology(**{k: z[k] for k in MORPH_FIELDS})
    except (OSError, KeyError, ValueError, EOFError, zipfile.BadZipFile, pickle.UnpicklingError) as e:
        raise RunError(f"{path} is not a saved design ({type(e).__name__}: {e})") from None


def design_json(template, morph) -> dict:
    """A design as JSON: every body's name, node, parent, depth, design action and physical attributes."""
    import morphologies as M

    names = M.body_names(template, morph)
    params = np.asarray(M.physical_params(template, morph))
    bodies = []
    for i in M.body_list(template, morph):
        p = template.parent[i]
        entry = {
            "name": names[i],
            "node": i,
            "parent": names[p] if p >= 0 else None,
            "depth": int(template.depth[i]),
            "theta": np.asarray(morph.theta[i]).tolist(),
        }
        for k, name in enumerate(M.ATTR_NAMES):
            if template.attr_mask[i, k]:
                entry[name] = float(params[i, k])
        bodies.append(entry)
    return {"task": template.name, "num_bodies": len(bodies), "bodies": bodies}


if __name__ == "__main__":  # pragma: no cover
    sys.exit("use the `sppo` command")
