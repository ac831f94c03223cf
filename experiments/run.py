"""The host side of a training run: run directory, progress line, metrics.jsonl + TensorBoard, evaluation,
checkpoints and resume. Usable from the CLI (`sppo train`) and from notebooks (`train_run`).

Run directory layout:
  config.json        the TrainConfig, seeds, versions, git revision
  metrics.jsonl      one JSON object per update and seed
  tb/                TensorBoard events
  checkpoints/       orbax checkpoints of the full (seed-stacked) TrainState
  learner.npz        the learner file of the latest checkpoint: parameters, normalisers, rng, counters (no optimiser
                     moments, no rollout; `sppo_jax.checkpoint.save_learner`), small enough to keep in git and
                     to resume from where the checkpoints are gone (with fresh Adam states and reset envs)
  designs/           the evaluated design per seed (MJCF, JSON) written at the end of training
  compile.jsonl      one line per training call: the programs it compiled (seconds, cache key and its parts) or
                     loaded from the persistent compilation cache, per phase (`experiments.compile_log`)
"""

from __future__ import annotations

import contextlib
import datetime
import json
import math
import os
import pickle
import platform
import subprocess
import sys
import time
import zipfile

import numpy as np

from experiments import compile_log
from sppo_jax.config import ConfigError, TrainConfig


class RunError(RuntimeError):
    """A problem with a run directory (missing, corrupt, would be overwritten): a one-line CLI error."""


def versions() -> dict:
    from importlib import metadata

    out = {"python": platform.python_version()}
    for pkg in ("sppo-jax", "jax", "jaxlib", "mujoco", "mujoco-mjx", "flax", "optax", "orbax-checkpoint"):
        try:
            out[pkg] = metadata.version(pkg)
        except metadata.PackageNotFoundError:
            out[pkg] = None
    return out


def git_revision() -> str | None:
    here = os.path.dirname(os.path.abspath(__file__))
    try:
        rev = subprocess.run(["git", "rev-parse", "HEAD"], cwd=here, capture_output=True, text=True, timeout=5)
        dirty = subprocess.run(["git", "status", "--porcelain"], cwd=here, capture_output=True, text=True, timeout=5)
    except (OSError, subprocess.SubprocessError):
        return None
    if rev.returncode:
        return None
    return rev.stdout.strip() + ("+dirty" if dirty.stdout.strip() else "")


def _json_default(x):
    if isinstance(x, (np.floating, np.integer)):
        return x.item()
    if isinstance(x, np.ndarray):
        return x.tolist()
    raise TypeError(type(x))


def _clean(v):
    v = float(v)
    return None if math.isnan(v) or math.isinf(v) else v


class RunDir:
    def __init__(self, path: str):
        self.path = path

    @property
    def config_path(self):
        return os.path.join(self.path, "config.json")

    @property
    def metrics_path(self):
        return os.path.join(self.path, "metrics.jsonl")

    @property
    def compile_log_path(self):
        return os.path.join(self.path, "compile.jsonl")

    @property
    def ckpt_dir(self):
        return os.path.join(self.path, "checkpoints")

    def read_config(self) -> dict:
        if not os.path.isdir(self.path):
            raise RunError(f"run directory {self.path} does not exist")
        try:
            with open(self.config_path) as f:
                return json.load(f)
        except FileNotFoundError:
            raise RunError(f"{self.path} is not a run directory (no config.json)") from None
        except json.JSONDecodeError as e:
            raise RunError(f"{self.config_path} is corrupt ({e})") from None

    @property
    def learner_path(self):
        return os.path.join(self.path, "learner.npz")

    def resume_source(self) -> tuple[str, int]:
        """("checkpoint" | "learner", update) of the latest saved state: the full checkpoint, unless only the learner
        file exists or it is further on (the checkpoints of an earlier machine are gone)."""
        from sppo_jax import checkpoint as ckpt

        step = ckpt.latest_step(self.ckpt_dir)
        if os.path.exists(self.learner_path):
            try:
                lupd = int(ckpt.read_learner_meta(self.learner_path)["update"])
            except (ckpt.CheckpointError, KeyError, TypeError, ValueError) as e:
                if step is None:
                    raise RunError(f"{self.learner_path} is unreadable ({e})") from None
                return "checkpoint", step
            if step is None or lupd > step:
                return "learner", lupd
        if step is None:
            raise RunError(f"{self.path} has no checkpoint and no learner.npz to resume from")
        return "checkpoint", step

    def restore(self, trainer, target, task: str, log=None):
        """``target`` (a seed-stacked TrainState of this run) with the latest saved state in it: the full
        checkpoint, or the learner file with fresh optimiser states (and the rollout carry of ``target``).
        Returns (state, source, update)."""
        import jax

        from sppo_jax import checkpoint as ckpt

        source, upd = self.resume_source()
        try:
            if source == "checkpoint":
                saved_task = ckpt.read_meta(self.ckpt_dir, upd).get("task")
                if saved_task != task:
                    raise RunError(f"the checkpoint in {self.path} is for task {saved_task!r}, not {task!r}")
                state, _ = ckpt.restore(self.ckpt_dir, target, upd)
                return state, source, upd
            state, lmeta = ckpt.load_learner(self.learner_path, target)
        except ckpt.CheckpointError as e:
            raise RunError(str(e)) from None
        if lmeta.get("task") != task:
            raise RunError(f"{self.learner_path} is for task {lmeta.get('task')!r}, not {task!r}")
        opt = jax.jit(jax.vmap(trainer.learner.init_opt_states))(state.leader, state.follower, state.critic)
        if log:
            log(f"[{task}] resuming from {self.learner_path} at update {upd}: parameters, normalisers and rng; "
                "fresh optimiser states and envs (as the reference's resume, spec §9.4)")
        return state.replace(opt=opt), source, upd

    @property
    def summary_path(self):
        return os.path.join(self.path, "summary.json")

    def read_summary(self) -> dict:
        """The summary of the run's last training call ({} before the first one has finished)."""
        if not os.path.exists(self.summary_path):
            return {}
        try:
            with open(self.summary_path) as f:
                return json.load(f)
        except json.JSONDecodeError as e:
            raise RunError(f"{self.summary_path} is corrupt ({e})") from None

    def read_metrics(self) -> list:
        if not os.path.exists(self.metrics_path):
            return []
        out = []
        with open(self.metrics_path) as f:
            for i, line in enumerate(f):
                line = line.strip()
                if not line:
                    continue
                try:
                    out.append(json.loads(line))
                except json.JSONDecodeError:
                    raise RunError(f"{self.metrics_path} line {i + 1} is corrupt") from None
        return out


def parse_seeds(spec: str | int | None) -> list:
    """"3" -> [3]; "0-6" -> [0..6]; "0,2,5" -> [0, 2, 5]."""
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


def call_devices(summary: dict, config: dict) -> list:
    """The device of every training call of a run: ``devices`` of its summary, or for a summary from before it only
    the first call's (config.json's ``device``) and None for each later call."""
    if summary.get("devices") is not None:
        return list(summary["devices"])
    return [config.get("device")] + [None] * (int(summary.get("calls", 1)) - 1)


SPLIT_SUMMARY_PER_SEED = ("params_checksum", "final_eval_return")  # summary lists with one entry per seed
SPLIT_SUMMARY_DROPPED = ("transitions_per_s", "seeds")  # all seeds' rate together; the split sets its own seeds


def split_run(path: str, out_dir: str, force: bool = False) -> list:
    """Split the multi-seed run in ``path`` into one run directory per seed, ``out_dir/<name>-seed<N>``.

    Each is a run of its own that `sppo train --resume` continues, e.g. where the seeds no longer fit in memory
    together (vmapped seeds are independent: seed N of the split computes what seed N of the vmapped run would,
    up to float reordering). It holds the run's config with ``seeds: [N]``, the seed's metrics, designs and
    slice of ``learner.npz`` (so it resumes with fresh Adam states and reset envs, spec §9.4, as a run moved to
    another machine), the compile log, and the summary with the seed's entries; ``split_from`` in config.json
    names the source run, its seeds and the update. `sppo report` pools the splits of one method like seeds of
    one run. The source is only read. Returns the new directories."""
    from sppo_jax import checkpoint as ckpt

    rd = RunDir(path)
    meta = rd.read_config()
    seeds = list(meta.get("seeds") or [])
    if len(seeds) < 2:
        raise RunError(f"{path} has seeds {seeds}: nothing to split")
    source, upd = rd.resume_source()
    if source != "learner" and not (os.path.exists(rd.learner_path)
                                    and int(ckpt.read_learner_meta(rd.learner_path)["update"]) == upd):
        raise RunError(f"{path}: learner.npz is missing or older than checkpoint {upd}; a split needs the learner "
                       "file of the latest update")
    arrays, lmeta = ckpt.read_learner(rd.learner_path)
    for k, a in arrays.items():  # the file holds only non-empty arrays (`checkpoint._flat`)
        if a.ndim == 0 or a.shape[0] != len(seeds):
            raise RunError(f"{rd.learner_path}: {k} has shape {list(a.shape)}, not one entry per seed "
                           f"({len(seeds)})")
    summary = rd.read_summary()
    rows = rd.read_metrics()
    name = os.path.basename(os.path.normpath(path))
    dests = [os.path.join(out_dir, f"{name}-seed{s}") for s in seeds]
    for d in dests:
        if os.path.isdir(d) and os.listdir(d) and not force:
            raise RunError(f"{d} already holds a run; use --force to overwrite it")
    import shutil

    origin = {"run": name, "seeds": seeds, "update": upd}
    for i, (seed, d) in enumerate(zip(seeds, dests)):
        if os.path.isdir(d):
            shutil.rmtree(d)
        os.makedirs(os.path.join(d, "designs"))
        one = RunDir(d)
        with open(one.config_path, "w") as f:
            json.dump({**meta, "seeds": [seed], "split_from": origin}, f, indent=2)
        with open(one.metrics_path, "w") as f:
            f.writelines(json.dumps(r) + "\n" for r in rows if r.get("seed", 0) == seed)
        if summary:
            s = {k: v for k, v in summary.items() if k not in SPLIT_SUMMARY_DROPPED}
            for k in SPLIT_SUMMARY_PER_SEED:
                if isinstance(s.get(k), list) and len(s[k]) == len(seeds):
                    s[k] = [s[k][i]]
            with open(one.summary_path, "w") as f:
                json.dump({"seeds": [seed], **s}, f, indent=2)
        part = {k: a[i:i + 1] for k, a in arrays.items()}
        ckpt.write_learner_arrays(one.learner_path, part, {**lmeta, "seeds": [seed], "split_from": origin})
        src_designs = os.path.join(path, "designs")
        if os.path.isdir(src_designs):
            for fn in sorted(os.listdir(src_designs)):
                if os.path.splitext(fn)[0] == f"seed{seed}":
                    shutil.copy2(os.path.join(src_designs, fn), os.path.join(d, "designs", fn))
        if os.path.exists(rd.compile_log_path):
            shutil.copy2(rd.compile_log_path, one.compile_log_path)
    return dests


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


def train_run(config: TrainConfig, run_dir: str, seeds=(0,), resume: bool = False, force: bool = False,
              checkpoint_every: int = 10, progress: bool = True, devices: int | None = None,
              time_limit_s: float | None = None, log=print) -> dict:
    """Train ``config`` for every seed in ``seeds`` (vmapped in one process) into ``run_dir``.

    Returns a summary dict (final train/eval returns per seed, wall-clock, transitions/s, jit seconds).
    ``resume``: continue from the directory's latest checkpoint (its config wins; ``config.num_updates`` may
    raise the target). Existing runs are never overwritten unless ``force``. ``devices``: split the env batch
    over this many devices (default: all that jax sees; `sppo_jax.sharding`). ``time_limit_s``: stop before a
    chunk that would end past this many seconds of training (timed from the first chunk, compile included),
    checkpoint, and mark the summary ``stopped_early`` (a time-boxed GPU job or notebook; ``resume`` goes on).
    A stopped run is evaluated at its last update. ``wall_clock_total_s`` in summary.json adds the earlier calls'
    ``wall_clock_s`` (a call killed before writing its summary is not counted), ``calls`` counts them and
    ``devices`` names each one's device (None where an older summary did not record it).
    Every checkpoint also writes ``learner.npz`` (`RunDir.restore`): a resume from it alone (the checkpoints were
    on another machine) restarts Adam and the envs, and ``learner_resumes`` lists the updates where that happened.
    """
    import jax

    from sppo_jax import checkpoint as ckpt
    from sppo_jax import sharding
    from sppo_jax.train import make_train, params_checksum

    rd = RunDir(run_dir)
    mesh = sharding.make_mesh(devices)
    seeds = list(seeds)
    if resume:
        saved = rd.read_config()
        try:
            base = TrainConfig.from_dict(saved["config"])
        except (KeyError, TypeError, ConfigError) as e:
            raise RunError(f"{rd.config_path} does not hold a valid config ({e})") from None
        if saved.get("seeds") != seeds and seeds != [0]:
            raise RunError(f"the run was trained with seeds {saved.get('seeds')}, not {seeds}")
        seeds = saved["seeds"]
        config = base.replace(num_updates=max(base.num_updates, config.num_updates))
    else:
        if os.path.isdir(run_dir) and os.listdir(run_dir) and not force:
            raise RunError(f"{run_dir} already holds a run; use --resume to continue it or --force to overwrite")
        if force and os.path.isdir(run_dir):
            import shutil

            shutil.rmtree(run_dir)
        os.makedirs(run_dir, exist_ok=True)
    config.validate()
    if mesh.devices.size > 1 and config.num_envs % mesh.devices.size:
        raise ConfigError(f"num_envs ({config.num_envs}) must be divisible by the number of devices "
                          f"({mesh.devices.size}); pick --devices or num_envs accordingly")
    trainer = make_train(config)
    cfg = trainer.config
    meta = {"config": cfg.to_dict(), "seeds": seeds, "task": cfg.task, "method": cfg.method,
            "versions": versions(), "git_revision": git_revision(), "platform": platform.platform(),
            "device": str(jax.devices()[0].device_kind), "created": datetime.datetime.now().isoformat(),
            "transitions_per_update": trainer.transitions_per_update, "num_devices": int(mesh.devices.size)}

    keys = jax.vmap(jax.random.PRNGKey)(np.asarray(seeds))
    compiles = contextlib.ExitStack()  # closed on a failure before the training loop, else in its `finally`
    clog = compiles.enter_context(compile_log.capture())
    clog.phase = "init"
    try:  # until the loop's own try: a failure here uninstalls the compile log too
        t0 = time.time()
        state = trainer.init_seeds(keys)
        source = None
        if resume:
            state, source, _ = rd.restore(trainer, state, cfg.task, log=log)
        else:
            with open(rd.config_path, "w") as f:
                json.dump(meta, f, indent=2, default=_json_default)
        if mesh.devices.size > 1:
            state = sharding.shard_state(state, cfg.num_envs, mesh)
            chunk_fn = sharding.sharded_train_chunk(trainer, state, mesh)
        else:
            state = jax.device_put(state)
            chunk_fn = trainer.jit_train_chunk_seeds
        init_s = time.time() - t0

        start = int(np.asarray(state.update)[0])
        total = cfg.num_updates
        writer = _tb_writer(os.path.join(run_dir, "tb"))
        mfile = open(rd.metrics_path, "a")
        jit_s = None
        t_train = time.time()
        done_updates = 0
        done_transitions = 0.0  # collected in this call, all seeds
        last_eval = {}
        summary = {"seeds": seeds}
        prev_wall = 0.0  # the wall-clock of the earlier calls of a resumed run
        devices = []  # the device of every earlier call (None: not recorded, a summary from before "devices")
        if resume:
            try:
                prev = rd.read_summary()
                if prev:
                    prev_wall = float(prev.get("wall_clock_total_s", prev.get("wall_clock_s", 0.0)))
                    summary["calls"] = int(prev.get("calls", 1)) + 1
                    if prev.get("learner_resumes"):
                        summary["learner_resumes"] = [int(x) for x in prev["learner_resumes"]]
                    if prev.get("pipeline_refill"):
                        summary["pipeline_refill"] = [[int(a), int(b)] for a, b in prev["pipeline_refill"]]
                    devices = call_devices(prev, rd.read_config())
            except (RunError, TypeError, ValueError, AttributeError):
                log(f"[{cfg.task}/{cfg.method}] {rd.summary_path} is unreadable; wall_clock_total_s counts this "
                    "call only")
        summary["devices"] = devices + [meta["device"]]  # a run continued on another machine lists both
        if source == "learner":  # the updates after which Adam and the envs were started afresh
            summary["learner_resumes"] = summary.get("learner_resumes", []) + [start]
            refill = pipeline_refill(trainer, start, total)
            if refill:
                summary["pipeline_refill"] = summary.get("pipeline_refill", []) + [refill]
                log(f"[{cfg.task}/{cfg.method}] warning: the envs restart from the initial body, so updates "
                    f"{refill[0]}-{refill[1]} see only episodes that began after the resume (length-truncated "
                    "leader batches, listed in summary.json as pipeline_refill); a full checkpoint keeps the envs")
    except BaseException:
        compiles.close()
        raise
    try:
        u = start
        while u < total:
            clog.phase = "first chunk" if jit_s is None else "later"
            tc = time.time()
            state, m = chunk_fn(state)
            m = jax.device_get(m)  # {key: [seeds, chunk]}
            dt = time.time() - tc
            if jit_s is None:
                jit_s = dt  # first call: compile + run
            checks = np.asarray(m["params_checksum"])  # [seeds, chunk]
            n_chunk = int(checks.shape[1])
            u += n_chunk
            done_updates += n_chunk
            bad = first_nonfinite(checks, seeds, u - n_chunk)  # a diverged seed: stop before checkpointing it
            if bad:
                summary["diverged"] = bad
            # the next chunk is predicted to take as long as this one, except after the first (compile) chunk
            nxt = dt if done_updates > n_chunk else 0.0
            out_of_time = bool(time_limit_s) and u < total and time.time() - t_train + nxt > time_limit_s
            # a time-limited stop is evaluated too, so the run's last evaluation is of its final state
            evaluated = cfg.eval_interval and (u % cfg.eval_interval < n_chunk or u >= total or out_of_time)
            if evaluated:
                ev = jax.device_get(trainer.jit_evaluate_seeds(state))  # each seed's own evaluation key
                last_eval = ev
            collected = float(np.sum(np.asarray(m["train/valid_transitions"])))  # this chunk, all seeds
            done_transitions += collected
            for si, seed in enumerate(seeds):
                for j in range(n_chunk):
                    upd = u - n_chunk + j + 1
                    rec = {"update": upd, "seed": seed,
                           "transitions": float(np.asarray(m["train/transitions"])[si, j]),
                           "time/chunk_s": dt, "time/transitions_per_s": collected / dt}
                    rec.update({k: _clean(v[si, j]) for k, v in m.items()})
                    if evaluated and j == n_chunk - 1:
                        rec.update({k: _clean(v[si]) for k, v in ev.items()})
                    mfile.write(json.dumps(rec) + "\n")
                    if writer is not None:
                        for k, v in rec.items():
                            if isinstance(v, float) and k not in ("update", "seed"):
                                writer.add_scalar(f"seed{seed}/{k}", v, rec["transitions"])
            mfile.flush()
            if progress:
                el = time.time() - t_train
                rate = done_transitions / max(el, 1e-9)
                eta = (total - u) * el / max(done_updates, 1)
                tr_ret = np.nanmean(np.asarray(m["train/episode_return"])[:, -1]) if np.isfinite(
                    np.asarray(m["train/episode_return"])[:, -1]).any() else float("nan")
                ev_txt = (f" eval {np.nanmean(np.asarray(last_eval['eval/episode_return'])):9.2f}"
                          if last_eval else "")
                log(f"[{cfg.task}/{cfg.method}] update {u:5d}/{total}  {rate:8.0f} transitions/s  "
                    f"train return {tr_ret:9.2f}{ev_txt}  ETA {_fmt_s(eta)}")
            if "diverged" in summary:
                d = summary["diverged"]
                log(f"[{cfg.task}/{cfg.method}] seed {d['seed']}: parameters are not finite after update "
                    f"{d['update']}; stopping (the last checkpoint holds the state before)")
                break
            if (checkpoint_every and (u % checkpoint_every < n_chunk or u >= total)) or out_of_time:
                ckpt.save(rd.ckpt_dir, u, state, {**meta, "update": u})
                ckpt.save_learner(rd.learner_path, state, {**meta, "update": u})
            if out_of_time:
                summary["stopped_early"] = True
                log(f"[{cfg.task}/{cfg.method}] time limit: stopped after update {u}/{total}; continue with "
                    f"`sppo train --resume {run_dir}`")
                break
    finally:
        mfile.close()
        if writer is not None:
            writer.close()
        compiles.close()
        _record_compiles(rd, clog, summary.get("calls", 1), log, f"[{cfg.task}/{cfg.method}]")
    wall = time.time() - t_train
    summary.update({
        "updates": int(np.asarray(state.update)[0]), "wall_clock_s": wall, "wall_clock_total_s": prev_wall + wall,
        "calls": summary.get("calls", 1), "init_s": init_s, "jit_s": jit_s,
        "transitions_per_s": done_transitions / max(wall, 1e-9),
        "params_checksum": [float(x) for x in np.asarray(jax.vmap(params_checksum)(state))],
        "final_eval_return": [_clean(x) for x in
                              np.asarray(last_eval.get("eval/episode_return", [np.nan] * len(seeds)))],
    })
    if "diverged" not in summary:
        export_designs(trainer, state, seeds, os.path.join(run_dir, "designs"))
    with open(rd.summary_path, "w") as f:
        json.dump(summary, f, indent=2, default=_json_default)
    if "diverged" in summary:
        d = summary["diverged"]
        raise RunError(f"training diverged: seed {d['seed']} has non-finite parameters after update {d['update']} "
                       f"(metrics up to there are in {rd.metrics_path})")
    return summary


def _record_compiles(rd, clog, call: int, log, tag: str) -> None:
    """Append this call's compile events (`experiments.compile_log`) to the run's ``compile.jsonl`` and print
    one line per phase: which programs came from the persistent compilation cache and which were compiled."""
    import jax

    cache_dir = jax.config.jax_compilation_cache_dir or None
    with open(rd.compile_log_path, "a") as f:
        f.write(json.dumps({"call": call, "cache_dir": cache_dir, "events": clog.events}) + "\n")
    for line in clog.lines() if cache_dir else ["the persistent compilation cache is off"]:
        log(f"{tag} compile {line}")


def load_run(path: str):
    """(trainer, seed-stacked state, seeds, run config meta) of a run directory's latest checkpoint: what
    `sppo eval|export|render` and notebooks start from."""
    import jax
    import numpy as np

    from sppo_jax.config import ConfigError, TrainConfig
    from sppo_jax.train import make_train

    rd = RunDir(path)
    meta = rd.read_config()
    try:
        cfg = TrainConfig.from_dict(meta["config"])
        seeds = list(meta["seeds"])
    except (KeyError, TypeError, ConfigError) as e:
        raise RunError(f"{rd.config_path} does not hold a valid run config ({e})") from None
    trainer = make_train(cfg)
    keys = jax.vmap(jax.random.PRNGKey)(np.asarray(seeds))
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
        s = jax.tree.map(lambda x: x[si], state)
        morph = trainer.jit_design(s, jax.random.PRNGKey(seed))
        morph = jax.device_get(morph)
        base = os.path.join(out_dir, f"seed{seed}")
        with open(base + ".xml", "w") as f:
            f.write(M.to_mjcf(trainer.env.template, morph))
        with open(base + ".json", "w") as f:
            json.dump(design_json(trainer.env.template, morph), f, indent=2, default=_json_default)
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
    import morphologies as M

    names = M.body_names(template, morph)
    params = np.asarray(M.physical_params(template, morph))
    bodies = []
    for i in M.body_list(template, morph):
        p = template.parent[i]
        entry = {"name": names[i], "node": i, "parent": names[p] if p >= 0 else None, "depth": int(template.depth[i]),
                 "theta": np.asarray(morph.theta[i]).tolist()}
        for k, name in enumerate(M.ATTR_NAMES):
            if template.attr_mask[i, k]:
                entry[name] = float(params[i, k])
        bodies.append(entry)
    return {"task": template.name, "num_bodies": len(bodies), "bodies": bodies}


def _tb_writer(path):
    try:
        from tensorboardX import SummaryWriter
    except ImportError:  # pragma: no cover
        return None
    return SummaryWriter(path)


def _fmt_s(s: float) -> str:
    s = int(max(s, 0))
    return f"{s // 3600:d}h{(s % 3600) // 60:02d}m" if s >= 3600 else f"{s // 60:d}m{s % 60:02d}s"


if __name__ == "__main__":  # pragma: no cover
    sys.exit("use the `sppo` command")
