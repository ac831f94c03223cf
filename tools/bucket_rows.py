"""Which node bucket real designs take: the rows per state that a follower minibatch's states need in each token
layout, on the designs of a task's rollouts (docs/performance.md, token packing and tiles).

    python tools/bucket_rows.py --task crawler --preset fast-lagged --envs 256 --updates 3 --out runs/rows.json

The rollouts run from the initial state with the preset's batch (``--envs`` envs instead of its own, so it runs on
a CPU; the designs come from the same initial policy). For every rollout, ``--minibatches`` random minibatches of
the preset's minibatch size are drawn from its control-stage transitions (the follower's batch: complete designs;
the design stages' growing bodies are smaller), as the trainer shuffles them, and for each: the list's bucket
statistic (`compact.tokens_per_state`: the mean real nodes, rounded up), the rows per state in 32-row tiles of
`compact.tile_offsets` (next fit in `compact.fold_order`, the layout's), of next fit in state order and of
power-of-two blocks (the tiles' two earlier packings: each state in the power of two of rows that holds it), the
tiles' statistic (`compact.tiled_tokens_per_state`), and the bucket each layout's statistic picks (the list's of
``--list-buckets``, the tiles' of ``--tile-buckets``).
Nothing is trained: the designs are the initial leader's. ``--add-nodes D`` asks what larger designs would need:
every state gets D more real nodes (its first D padded slots; at most the template's).
"""

from __future__ import annotations

import argparse
import json
import os
import sys

import numpy as np


def power_of_two_rows(counts: np.ndarray, tile: int) -> float:
    """Rows per state of power-of-two blocks in ``tile``-row tiles (largest first, so none crosses a tile):
    each state of c > 0 nodes takes the power of two >= c, the tiles are filled up to the last one."""
    blocks = np.where(counts > 0, 2 ** np.ceil(np.log2(np.maximum(counts, 1))), 0)
    return float(np.ceil(blocks.sum() / tile) * tile / len(counts))


def minibatch_rows(node_mask: np.ndarray, list_buckets: tuple, tile_buckets: tuple) -> dict:
    """The statistics of one minibatch's states ``node_mask`` [S, N] (module docstring) and the bucket each layout
    takes of its buckets (the template's slot count, the padded layout, is always the last)."""
    import jax.numpy as jnp

    from sppo_jax import compact as cp

    m = jnp.asarray(node_mask)
    tile = cp.tile_rows(node_mask.shape[-1])
    n = node_mask.shape[-1]
    list_sizes, tile_sizes = cp.bucket_sizes(list_buckets, n), cp.bucket_sizes(tile_buckets, n)
    counts = node_mask.sum(-1)
    list_k, tiles_k = int(cp.tokens_per_state(m)), int(cp.tiled_tokens_per_state(m))
    return {
        "mean_real_nodes": float(counts.mean()),
        "list_statistic": list_k,
        "list_bucket": list_sizes[int(cp.bucket_index(list_sizes, jnp.asarray(list_k)))],
        "tile_rows": int(cp.tile_offsets(jnp.asarray(counts), tile)[1]) / len(counts),
        "state_order_rows": int(cp._next_fit(jnp.asarray(counts), tile)[1]) / len(counts),
        "power_of_two_rows": power_of_two_rows(counts, tile),
        "tiles_statistic": tiles_k,
        "tiles_bucket": tile_sizes[int(cp.bucket_index(tile_sizes, jnp.asarray(tiles_k)))],
    }


def add_nodes(node_mask: np.ndarray, extra: int) -> np.ndarray:
    """``node_mask`` [S, N] with each state's first ``extra`` padded slots made real (all of them where fewer)."""
    padded_rank = np.cumsum(~node_mask, axis=-1)  # 1 for a state's first padded slot, 2 for its second, ...
    return node_mask | (~node_mask & (padded_rank <= extra))


def rollout_masks(task: str, preset: str, envs: int, updates: int):
    """(node masks [control-stage transitions, N] of each of ``updates`` consecutive rollouts, minibatch size) of
    the ``preset`` batch with ``envs`` envs, from the initial state of seed 0: the follower batch's states."""
    import jax

    from envs_mjx.types import CONTROL
    from experiments import bench, presets

    overrides = {**presets.preset_overrides(preset), "num_envs": envs}
    tr, st = bench.bench_trainer(task, "sppo", overrides)
    st = jax.tree.map(lambda x: x[0], st)
    collect = jax.jit(lambda s, k: tr._collect(s, *jax.random.split(k)))
    out = []
    for u in range(updates):
        carry, batch = collect(st, jax.random.PRNGKey(u))
        st = st.replace(carry=carry)
        mask = np.asarray(batch.obs.node_mask)
        control = (np.asarray(batch.valid) > 0) & (np.asarray(batch.obs.stage) == CONTROL)
        out.append(mask.reshape(-1, mask.shape[-1])[control.reshape(-1)])
        print(f"rollout {u + 1}/{updates}: {len(out[-1])} control-stage transitions", flush=True)
    return out, tr.config.minibatch_size


def _range(stat: list, fmt: str = ".2f") -> str:
    mean, lo, hi = stat
    return f"{mean:{fmt}} ({lo:{fmt}}-{hi:{fmt}})"


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--task", default="crawler")
    p.add_argument("--preset", default="fast-lagged")
    p.add_argument("--envs", type=int, default=256, help="envs per rollout (default 256)")
    p.add_argument("--updates", type=int, default=3, help="consecutive rollouts (default 3)")
    p.add_argument("--minibatches", type=int, default=20, help="random minibatches per rollout (default 20)")
    p.add_argument("--list-buckets", default="14,20", help="the list's node buckets (default 14,20)")
    p.add_argument("--tile-buckets", default="16,22", help="the tiles' node buckets (default 16,22: the presets')")
    p.add_argument("--add-nodes", type=int, default=0, metavar="D", help="D more real nodes in every state")
    p.add_argument("--out", default=os.path.join("runs", "bucket_rows.json"))
    a = p.parse_args(argv)
    for name in ("envs", "updates", "minibatches"):
        if getattr(a, name) < 1:
            p.error(f"--{name} must be >= 1")
    if a.add_nodes < 0:
        p.error("--add-nodes must be >= 0")
    buckets = []
    for name in ("list_buckets", "tile_buckets"):
        try:
            buckets.append(tuple(int(b) for b in getattr(a, name).split(",")))
        except ValueError:
            p.error(f"--{name.replace('_', '-')} must be comma-separated integers (got {getattr(a, name)!r})")

    masks, mb = rollout_masks(a.task, a.preset, a.envs, a.updates)
    rng = np.random.default_rng(0)
    res = {"args": vars(a), "minibatch_size": mb, "updates": []}
    for u, m in enumerate(masks):
        m = add_nodes(m, a.add_nodes)
        rows = [minibatch_rows(m[rng.choice(len(m), mb, replace=len(m) < mb)], *buckets) for _ in range(a.minibatches)]
        summary = {k: [float(f([r[k] for r in rows])) for f in (np.mean, np.min, np.max)] for k in rows[0]}
        res["updates"].append({"update": u + 1, "transitions": len(m), "mean_min_max": summary})
        print(
            f"update {u + 1}: real nodes {summary['mean_real_nodes'][0]:.2f}; rows per state (mean, min-max): "
            f"tiles {_range(summary['tile_rows'])}, next fit in state order {_range(summary['state_order_rows'])}, "
            f"power-of-two blocks {_range(summary['power_of_two_rows'])}"
            f"; bucket: list {_range(summary['list_bucket'], 'g')}, tiles {_range(summary['tiles_bucket'], 'g')}",
            flush=True,
        )
    os.makedirs(os.path.dirname(os.path.abspath(a.out)), exist_ok=True)
    with open(a.out, "w") as fh:
        json.dump(res, fh, indent=2)
    print(f"wrote {a.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
