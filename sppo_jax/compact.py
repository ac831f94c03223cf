"""Node compaction: run the networks on a body's real nodes only (docs/performance.md, what moved it).

A design's nodes live in fixed template slots, and its real nodes (``Observation.node_mask``) may sit in any of
them. The MoSAT networks are permutation-equivariant over nodes, padded nodes never change a real node's output,
the critic reads node 0 (the root, always real) and a state's log-probability is a sum over its real nodes
(docs/algorithm.md, networks). So moving each sample's real nodes to the front, in slot order, and keeping the
first ``k`` slots leaves every value, log-probability and gradient unchanged (up to the order of float sums)
whenever no sample has more than ``k`` real nodes, and the dense layers then see ``k`` node rows, not ``N``.

- `compact`: that permutation and cut, for an observation and its per-node action fields.
- `bucket_sizes`, `bucket_index`: the static node counts a minibatch step is compiled for, and the smallest one
  holding a minibatch's largest body.
"""

from __future__ import annotations

import jax
import jax.numpy as jnp

from envs_mjx.types import Observation


def real_first(node_mask: jax.Array) -> jax.Array:
    """[..., N] int32 node order of each sample: its real nodes in slot order, then its padded ones. Stable, so
    the root (slot 0, real) stays at 0."""
    return jnp.argsort(~node_mask, axis=-1, stable=True).astype(jnp.int32)


def _take_nodes(x: jax.Array, order: jax.Array, axis: int) -> jax.Array:
    """``x`` [..., N, ...] (node axis ``axis``) at the node slots ``order`` [..., k] of each sample."""
    idx = order.reshape(order.shape + (1,) * (x.ndim - order.ndim))
    idx = jnp.broadcast_to(idx, order.shape + x.shape[order.ndim :])
    return jnp.take_along_axis(x, idx, axis=axis)


def compact(obs: Observation, action, k: int):
    """(obs, action) with each sample's real nodes moved to the front (`real_first`) and only the first ``k``
    node slots kept: nodes, node_mask, body_index and every leaf of ``action`` (an `Action` -- skeleton [.., N],
    attributes [.., N, D], control [.., N] -- a per-node array such as the control, or None). Exact whenever
    every sample holds <= ``k`` real nodes; a sample with more loses its last real nodes."""
    axis = obs.node_mask.ndim - 1
    order = real_first(obs.node_mask)[..., :k]
    cut = lambda x: _take_nodes(x, order, axis)  # noqa: E731
    obs = obs.replace(nodes=cut(obs.nodes), node_mask=cut(obs.node_mask), body_index=cut(obs.body_index))
    return obs, (None if action is None else jax.tree.map(cut, action))


def real_counts(node_mask: jax.Array) -> jax.Array:
    """Real nodes per sample: [...] int32."""
    return jnp.sum(node_mask, axis=-1, dtype=jnp.int32)


def bucket_sizes(node_buckets: tuple | None, num_nodes: int) -> tuple[int, ...]:
    """The static node counts of the compiled minibatch steps: the configured ones below the template's
    ``num_nodes``, ascending, then ``num_nodes`` itself (every body fits). ``None`` (off): ``(num_nodes,)``."""
    below = sorted({int(b) for b in node_buckets or () if int(b) < num_nodes})
    return (*below, num_nodes)


def bucket_index(sizes: tuple[int, ...], count: jax.Array) -> jax.Array:
    """Index into ``sizes`` of the smallest size >= ``count`` (the largest body of a minibatch): int32 []."""
    return jnp.searchsorted(jnp.asarray(sizes, jnp.int32), count.astype(jnp.int32), side="left").astype(jnp.int32)
