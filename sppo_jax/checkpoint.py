"""Checkpoints with orbax: the whole `TrainState` (parameters, every optimiser state, the three normalisers, the
env states and episode records of the rollout, rng, update count) plus the run's config as JSON, so a resumed
run continues exactly (on CPU bit-identically) where it stopped. Typed PRNG keys are stored as their raw key data
(`jax.random.key_data`) and wrapped back on loading, so files written before the keys were typed still load.

A *learner file* (`save_learner`, one ``.npz``) keeps only what the reference's own checkpoints keep and a little
more (docs/architecture.md, state): the network parameters, the three normalisers, rng and the counters, without
the optimiser moments and the rollout (3 crawler seeds: 17 MB instead of ~3 GB). A run resumed from it starts with
fresh Adam states and freshly reset envs, as the reference's resume does; it is what travels between GPU sessions.
"""

from __future__ import annotations

import json
import os
import zipfile

import jax
import numpy as np
import orbax.checkpoint as ocp


class CheckpointError(RuntimeError):
    """A missing, corrupt or incompatible checkpoint (reported to CLI users as a one-line error)."""


def _manager(directory: str, max_to_keep: int | None = 3) -> ocp.CheckpointManager:
    options = ocp.CheckpointManagerOptions(max_to_keep=max_to_keep, create=True)
    return ocp.CheckpointManager(os.path.abspath(directory), options=options, item_names=("state", "meta"))


def _is_key(x) -> bool:
    return jax.dtypes.issubdtype(getattr(x, "dtype", None), jax.dtypes.prng_key)


def _raw(x):
    """A typed PRNG key (or its abstract shape) as its raw key data (what files hold); any other leaf as it is."""
    if not _is_key(x):
        return x
    return jax.eval_shape(jax.random.key_data, x) if isinstance(x, jax.ShapeDtypeStruct) else jax.random.key_data(x)


def _like(saved, target):
    """``saved`` in the type of the ``target`` leaf: raw key data wrapped back into a typed key (the default
    implementation, which `jax.random.key` and `jax.random.PRNGKey` both use)."""
    return jax.random.wrap_key_data(saved) if _is_key(target) else saved


def _flat(tree) -> dict:
    """{path: array} of the non-empty leaves (orbax refuses zero-size arrays, e.g. mjx.Data.act with na = 0); typed
    keys as their raw key data."""
    leaves = jax.tree_util.tree_flatten_with_path(tree)[0]
    return {jax.tree_util.keystr(p): np.asarray(_raw(x)) for p, x in leaves if np.size(_raw(x)) > 0}


def save(directory: str, step: int, state, meta: dict, max_to_keep: int | None = 3) -> None:
    """Write ``state`` (any pytree of arrays) and ``meta`` (JSON: config, task, versions) as checkpoint ``step``."""
    mngr = _manager(directory, max_to_keep)
    state = _flat(jax.device_get(state))
    mngr.save(
        step, args=ocp.args.Composite(state=ocp.args.StandardSave(state), meta=ocp.args.JsonSave(meta)), force=True
    )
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
    abstract = {
        jax.tree_util.keystr(p): jax.ShapeDtypeStruct(_raw(x).shape, _raw(x).dtype)
        for p, x in paths
        if int(np.prod(_raw(x).shape)) > 0
    }
    mngr = _manager(directory)
    try:
        out = mngr.restore(
            step, args=ocp.args.Composite(state=ocp.args.StandardRestore(abstract), meta=ocp.args.JsonRestore())
        )
    except Exception as e:  # orbax raises many kinds: structure mismatch, missing files, bad data
        raise CheckpointError(
            f"cannot restore checkpoint {directory}/{step}: {type(e).__name__}: "
            f"{str(e).splitlines()[0] if str(e) else ''}"
        ) from e
    finally:
        mngr.close()
    flat = out["state"]
    leaves = []
    for p, x in paths:
        k = jax.tree_util.keystr(p)
        leaves.append(_like(flat[k] if k in flat else np.zeros(_raw(x).shape, _raw(x).dtype), x))
    return jax.tree_util.tree_unflatten(treedef, leaves), out["meta"]


LEARNER_FIELDS = (
    "leader",
    "follower",
    "critic",
    "obs_norm",
    "design_ret_norm",
    "control_ret_norm",
    "rng",
    "update",
    "transitions",
)


def save_learner(path: str, state, meta: dict) -> None:
    """Write the `LEARNER_FIELDS` of ``state`` (a TrainState, seed-stacked or not) and ``meta`` (JSON) to ``path``
    (.npz), atomically: a killed writer leaves the previous file."""
    write_learner_arrays(path, _flat({k: getattr(state, k) for k in LEARNER_FIELDS}), meta)


def write_learner_arrays(path: str, arrays: dict, meta: dict) -> None:
    """A learner file of ``arrays`` ({tree path: array}, as `read_learner` gives them) and ``meta``, atomically."""
    tmp = path + ".tmp.npz"
    np.savez(
        tmp,
        **{f"a{i}": np.asarray(v) for i, v in enumerate(arrays.values())},
        __keys__=np.asarray(json.dumps(list(arrays))),
        __meta__=np.asarray(json.dumps(meta)),
    )
    os.replace(tmp, path)


def read_learner(path: str) -> tuple[dict, dict]:
    """({tree path: array}, meta) of a learner file, without a target state (e.g. to split its seeds)."""
    return _read_learner(path)


def _read_learner(path: str, arrays: bool = True):
    """(saved arrays by tree path or None, meta) of a learner file; a one-line CheckpointError if it is not one."""
    try:
        with np.load(path) as z:  # lazy: only the members asked for are read
            meta = json.loads(str(z["__meta__"]))
            if not arrays:
                return None, meta
            return {k: z[f"a{i}"] for i, k in enumerate(json.loads(str(z["__keys__"])))}, meta
    except (OSError, KeyError, ValueError, EOFError, zipfile.BadZipFile) as e:
        raise CheckpointError(f"{path} is not a learner file ({type(e).__name__}: {e})") from None


def read_learner_meta(path: str) -> dict:
    return _read_learner(path, arrays=False)[1]


def load_learner(path: str, target):
    """Put the learner file's arrays into ``target`` (a TrainState of the same run, e.g. from ``trainer.init_seeds``;
    its optimiser states and rollout carry are kept as they are). Returns (state, meta)."""
    saved, meta = _read_learner(path)
    part = {k: getattr(target, k) for k in LEARNER_FIELDS}
    paths, treedef = jax.tree_util.tree_flatten_with_path(part)
    extra = set(saved) - {jax.tree_util.keystr(p) for p, _ in paths}
    if extra:
        raise CheckpointError(f"{path} does not match this run: it has {sorted(extra)[0]}, which the run has not")
    leaves = []
    for p, x in paths:
        k = jax.tree_util.keystr(p)
        raw = _raw(x)
        if np.size(raw) == 0:
            leaves.append(x)
            continue
        if k not in saved:
            raise CheckpointError(f"{path} does not match this run: it has no {k}")
        if saved[k].shape != tuple(raw.shape) or saved[k].dtype != raw.dtype:
            raise CheckpointError(
                f"{path} does not match this run: {k} is {saved[k].dtype}{list(saved[k].shape)}, "
                f"the run needs {raw.dtype}{list(raw.shape)}"
            )
        leaves.append(_like(saved[k], x))
    return target.replace(**jax.tree_util.tree_unflatten(treedef, leaves)), meta
