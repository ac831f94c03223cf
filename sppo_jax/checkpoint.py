"""Checkpoints with orbax: the whole `TrainState` (parameters, every optimiser state, the three normalisers, the
env states and episode records of the rollout, rng, update count) plus the run's config as JSON, so a resumed
run continues exactly (on CPU bit-identically) where it stopped.
"""

from __future__ import annotations

import json
import os

import jax
import numpy as np
import orbax.checkpoint as ocp


class CheckpointError(RuntimeError):
    """A missing, corrupt or incompatible checkpoint (reported to CLI users as a one-line error)."""


def _manager(directory: str, max_to_keep: int | None = 3) -> ocp.CheckpointManager:
    options = ocp.CheckpointManagerOptions(max_to_keep=max_to_keep, create=True)
    return ocp.CheckpointManager(os.path.abspath(directory), options=options,
                                 item_names=("state", "meta"))


def _flat(tree) -> dict:
    """{path: array} of the non-empty leaves (orbax refuses zero-size arrays, e.g. mjx.Data.act with na = 0)."""
    leaves = jax.tree_util.tree_flatten_with_path(tree)[0]
    return {jax.tree_util.keystr(p): np.asarray(x) for p, x in leaves if np.size(x) > 0}


def save(directory: str, step: int, state, meta: dict, max_to_keep: int | None = 3) -> None:
    """Write ``state`` (any pytree of arrays) and ``meta`` (JSON: config, task, versions) as checkpoint ``step``."""
    mngr = _manager(directory, max_to_keep)
    state = _flat(jax.device_get(state))
    mngr.save(step, args=ocp.args.Composite(state=ocp.args.StandardSave(state),
                                            meta=ocp.args.JsonSave(meta)), force=True)
    mngr.wait_until_finished()
    mngr.close()


def latest_step(directory: str) -> int | None:
    if not os.path.isdir(directory):
        return None
    mngr = _manager(directory)
    step = mngr.latest_step()
    mngr.close()
    return step


def read_meta(directory: str, step: int | None = None) -> dict:
    step = latest_step(directory) if step is None else step
    if step is None:
        raise CheckpointError(f"no checkpoint found in {directory}")
    meta_dir = os.path.join(os.path.abspath(directory), str(step), "meta")
    try:
        files = [f for f in os.listdir(meta_dir) if not f.startswith(".")]
        with open(os.path.join(meta_dir, files[0])) as fh:
            return json.load(fh)
    except (OSError, IndexError, json.JSONDecodeError) as e:
        raise CheckpointError(f"checkpoint {directory}/{step} has unreadable metadata ({e})") from e


def restore(directory: str, target, step: int | None = None):
    """Restore the state saved as ``step`` (default: latest) into the structure of ``target`` (a state of the same
    run, e.g. from ``trainer.init``; only its structure, shapes and dtypes are used). Returns (state, meta)."""
    step = latest_step(directory) if step is None else step
    if step is None:
        raise CheckpointError(f"no checkpoint found in {directory}")
    paths, treedef = jax.tree_util.tree_flatten_with_path(target)
    abstract = {jax.tree_util.keystr(p): jax.ShapeDtypeStruct(x.shape, x.dtype) for p, x in paths
                if int(np.prod(x.shape)) > 0}
    mngr = _manager(directory)
    try:
        out = mngr.restore(step, args=ocp.args.Composite(state=ocp.args.StandardRestore(abstract),
                                                         meta=ocp.args.JsonRestore()))
    except Exception as e:  # orbax raises many kinds: structure mismatch, missing files, bad data
        raise CheckpointError(f"cannot restore checkpoint {directory}/{step}: {type(e).__name__}: "
                              f"{str(e).splitlines()[0] if str(e) else ''}") from e
    finally:
        mngr.close()
    flat = out["state"]
    leaves = []
    for p, x in paths:
        k = jax.tree_util.keystr(p)
        leaves.append(flat[k] if k in flat else np.zeros(x.shape, x.dtype))
    return jax.tree_util.tree_unflatten(treedef, leaves), out["meta"]
