"""A run directory: where a training run keeps its config, metrics, checkpoints, learner file, designs and summary,
and how a later call finds the state to resume from.

Layout:
  config.json        the TrainConfig, seeds, versions, git revision
  metrics.jsonl      one JSON object per update and seed
  tb/                TensorBoard events
  checkpoints/       orbax checkpoints of the full (seed-stacked) TrainState
  learner.npz        the learner file of the latest checkpoint: parameters, normalisers, rng, counters (no optimiser
                     moments, no rollout; `sppo_jax.checkpoint.save_learner`), small enough to keep beside the run
                     and to resume from where the checkpoints are gone (with fresh Adam states and reset envs)
  designs/           the evaluated design per seed (MJCF, JSON, NPZ) written at the end of training
  summary.json       the summary of the last training call
"""

from __future__ import annotations

import json
import os
import platform
import shutil
import subprocess

import numpy as np

from sppo_jax.config import ConfigError, TrainConfig


class RunError(RuntimeError):
    """A problem with a run directory (missing, corrupt, would be overwritten): a one-line CLI error."""


def versions() -> dict:
    """The versions of Python and of the packages a run's numbers depend on (None where one is not installed)."""
    from importlib import metadata

    out = {"python": platform.python_version()}
    for pkg in ("sppo-jax", "jax", "jaxlib", "mujoco", "mujoco-mjx", "flax", "optax", "orbax-checkpoint"):
        try:
            out[pkg] = metadata.version(pkg)
        except metadata.PackageNotFoundError:
            out[pkg] = None
    return out


def git_revision() -> str | None:
    """The source tree's commit, ``+dirty`` with uncommitted changes; None outside a git checkout."""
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


def write_json(path: str, obj) -> None:
    """``obj`` as indented JSON (numpy scalars and arrays as numbers and lists)."""
    with open(path, "w") as f:
        json.dump(obj, f, indent=2, default=_json_default)


def call_devices(summary: dict, config: dict) -> list:
    """The device of every training call of a run: ``devices`` of its summary, or for a summary from before it only
    the first call's (config.json's ``device``) and None for each later call."""
    if summary.get("devices") is not None:
        return list(summary["devices"])
    return [config.get("device")] + [None] * (int(summary.get("calls", 1)) - 1)


class RunDir:
    """The files of one run directory, and the reading, writing and resuming done on them."""

    def __init__(self, path: str):
        self.path = path

    def _join(self, name: str) -> str:
        return os.path.join(self.path, name)

    config_path = property(lambda self: self._join("config.json"))
    metrics_path = property(lambda self: self._join("metrics.jsonl"))
    summary_path = property(lambda self: self._join("summary.json"))
    learner_path = property(lambda self: self._join("learner.npz"))
    ckpt_dir = property(lambda self: self._join("checkpoints"))
    tb_dir = property(lambda self: self._join("tb"))
    designs_dir = property(lambda self: self._join("designs"))

    def create(self, force: bool = False) -> None:
        """An empty directory for a new run; an existing run is replaced only with ``force``."""
        if os.path.isdir(self.path) and os.listdir(self.path) and not force:
            raise RunError(f"{self.path} already holds a run; use --resume to continue it or --force to overwrite")
        if force and os.path.isdir(self.path):
            shutil.rmtree(self.path)
        os.makedirs(self.path, exist_ok=True)

    def read_config(self) -> dict:
        """config.json: the run's TrainConfig (as a dict), seeds, task, method and provenance."""
        if not os.path.isdir(self.path):
            raise RunError(f"run directory {self.path} does not exist")
        try:
            with open(self.config_path) as f:
                return json.load(f)
        except FileNotFoundError:
            raise RunError(f"{self.path} is not a run directory (no config.json)") from None
        except json.JSONDecodeError as e:
            raise RunError(f"{self.config_path} is corrupt ({e})") from None

    def train_config(self, what: str = "config") -> tuple[TrainConfig, list]:
        """(TrainConfig, seeds) of config.json; ``what`` names it in the error for an invalid one."""
        meta = self.read_config()
        try:
            return TrainConfig.from_dict(meta["config"]), list(meta["seeds"])
        except (KeyError, TypeError, ConfigError) as e:
            raise RunError(f"{self.config_path} does not hold a valid {what} ({e})") from None

    def resumed_config(self, config: TrainConfig, seeds: list) -> tuple[TrainConfig, list]:
        """The saved config and seeds a resume continues with: the saved config wins, except that
        ``config.num_updates`` may raise the target; ``seeds`` must be the saved ones (or the default [0])."""
        base, saved_seeds = self.train_config()
        if saved_seeds != seeds and seeds != [0]:
            raise RunError(f"the run was trained with seeds {saved_seeds}, not {seeds}")
        return base.replace(num_updates=max(base.num_updates, config.num_updates)), saved_seeds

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
            log(
                f"[{task}] resuming from {self.learner_path} at update {upd}: parameters, normalisers and rng; "
                "fresh optimiser states and envs (as the reference's resume, docs/algorithm.md)"
            )
        return state.replace(opt=opt), source, upd

    def save(self, update: int, state, meta: dict) -> None:
        """A checkpoint of the full state at ``update`` and the learner file beside it."""
        from sppo_jax import checkpoint as ckpt

        ckpt.save(self.ckpt_dir, update, state, {**meta, "update": update})
        ckpt.save_learner(self.learner_path, state, {**meta, "update": update})

    def read_summary(self) -> dict:
        """The summary of the run's last training call ({} before the first one has finished)."""
        if not os.path.exists(self.summary_path):
            return {}
        try:
            with open(self.summary_path) as f:
                return json.load(f)
        except json.JSONDecodeError as e:
            raise RunError(f"{self.summary_path} is corrupt ({e})") from None

    def earlier_calls(self) -> tuple[dict, float]:
        """What a resumed call carries over from the summary of the run's earlier calls (``calls`` counting this one,
        ``learner_resumes``, ``pipeline_refill``, ``devices``) and their wall-clock seconds. Raises RunError,
        TypeError, ValueError or AttributeError where that summary is unreadable."""
        prev = self.read_summary()
        if not prev:
            return {"devices": []}, 0.0
        out = {"calls": int(prev.get("calls", 1)) + 1}
        if prev.get("learner_resumes"):
            out["learner_resumes"] = [int(x) for x in prev["learner_resumes"]]
        if prev.get("pipeline_refill"):
            out["pipeline_refill"] = [[int(a), int(b)] for a, b in prev["pipeline_refill"]]
        out["devices"] = call_devices(prev, self.read_config())
        return out, float(prev.get("wall_clock_total_s", prev.get("wall_clock_s", 0.0)))

    def read_metrics(self) -> list:
        """The rows of metrics.jsonl, in the order written."""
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
