"""Token packing: the networks' per-node layers run on a batch's real nodes only (docs/performance.md, what moved it).

A design's nodes live in fixed template slots, and its real nodes (``node_mask``) may sit in any of them. Every
layer of a MoSAT transformer except attention is row-wise: the input projection, the index embedding, the
LayerNorms, q/k/v and the FFN (most of its bytes and FLOPs) compute each node from that node alone. So those layers
run on a packed list of the batch's real nodes, ``capacity`` rows; attention, which mixes a state's nodes, runs on
the padded [..., N] layout (queries, keys and values put back in their slots, padded ones zero and masked), and its
output is gathered back into the list. The transformer's output returns to [..., N] with padded rows zero. Every
value, log-probability and gradient is then the padded computation's (up to the order of float sums; padded rows
never change a real node's output, docs/algorithm.md, networks), whenever the batch holds at most ``capacity`` real
nodes.

The capacity is ``rows x k``, with ``k`` the mean real nodes per state that a minibatch step is compiled for:
`bucket_sizes` lists the static ``k``, and `bucket_index` picks the smallest one holding the minibatch
(`tokens_per_state`: the largest mean over the state arrays its networks see). Designs of 5-23 real nodes in 29
slots average ~13, so the per-node layers see under half the padded rows, where a cut at the largest body would
keep 23 of 29. A batch with more real nodes than the capacity gives NaN outputs, never silently wrong ones.
"""

from __future__ import annotations

import math

import jax
import jax.numpy as jnp


def tokens_per_state(*node_masks: jax.Array) -> jax.Array:
    """The largest, over ``node_masks`` (each [..., N], one array the networks see in one call), of its real nodes
    per state, rounded up: the smallest ``k`` whose capacity holds every one of them. int32 []."""
    means = [jnp.ceil(jnp.sum(m, dtype=jnp.float32) / math.prod(m.shape[:-1])) for m in node_masks]
    return jnp.max(jnp.stack(means)).astype(jnp.int32)


def bucket_sizes(node_buckets: tuple | None, num_nodes: int) -> tuple[int, ...]:
    """The static tokens per state of the compiled minibatch steps: the configured ones below the template's
    ``num_nodes``, ascending, then ``num_nodes`` itself (the padded layout). ``None`` (off): ``(num_nodes,)``."""
    below = sorted({int(b) for b in node_buckets or () if int(b) < num_nodes})
    return (*below, num_nodes)


def bucket_index(sizes: tuple[int, ...], tokens: jax.Array) -> jax.Array:
    """Index into ``sizes`` of the smallest size >= ``tokens`` (`tokens_per_state`): int32 []."""
    return jnp.searchsorted(jnp.asarray(sizes, jnp.int32), tokens.astype(jnp.int32), side="left").astype(jnp.int32)


def _same(x):
    return x


def _slot0(x):
    return x[..., 0, :]


def token_layout(node_mask: jax.Array, tokens: int | None):
    """(pack, unpack, overflow, root) for states ``node_mask`` [..., N] packed at ``tokens`` rows per state:
    ``pack`` maps [..., N, F] to the real nodes' rows [C, F] in slot order (C = rows x ``tokens``, empty rows
    zero), ``unpack`` maps [C, F] back to [..., N, F] (padded rows zero), ``overflow`` [] is True when the states
    hold more than C real nodes, ``root`` maps [C, F] to the roots' (slot 0's) rows [..., F]. ``tokens`` None or
    >= N: the padded layout (identities, slot 0, overflow None).

    Both maps are gathers with unique, in-order indices (out-of-range ones read zero), so their transposes --
    reverse mode -- are collision-free scatters, and forward mode (the Fisher-vector products) stays a gather."""
    lead, n = node_mask.shape[:-1], node_mask.shape[-1]
    if tokens is None or tokens >= n:
        return _same, _same, None, _slot0
    slots = math.prod(lead) * n
    capacity = math.prod(lead) * int(tokens)
    flat = node_mask.reshape(slots)
    total = jnp.sum(flat, dtype=jnp.int32)
    rows = jnp.arange(capacity, dtype=jnp.int32)
    order = jnp.nonzero(flat, size=capacity, fill_value=0)[0].astype(jnp.int32)
    order = jnp.where(rows < total, order, slots + rows)  # empty rows: distinct, out of range, still ascending
    place = jnp.cumsum(flat, dtype=jnp.int32) - 1
    place = jnp.where(flat, place, slots + capacity + jnp.arange(slots, dtype=jnp.int32))  # padded: out of range

    def pack(x):
        x = x.reshape((slots,) + x.shape[len(lead) + 1 :])
        return x.at[order].get(mode="fill", fill_value=0, indices_are_sorted=True, unique_indices=True)

    def unpack(p):
        out = p.at[place].get(mode="fill", fill_value=0, unique_indices=True)
        return out.reshape(lead + (n,) + p.shape[1:])

    def root(p):
        out = p.at[place.reshape(lead + (n,))[..., 0]].get(mode="fill", fill_value=0, unique_indices=True)
        return out.reshape(lead + p.shape[1:])

    return pack, unpack, total > capacity, root
