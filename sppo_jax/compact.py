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

The fused blocks (`sppo_jax.fused`) keep a whole block on chip, attention too, so they take another packing
(`tile_layout`): each state's real nodes whole in one tile of 32 rows, several states per tile, attention within
each state's segment. Its bucket statistic is `tiled_tokens_per_state`, the rows per state its tiles need.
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
    """Index into ``sizes`` (ascending, `bucket_sizes`) of the smallest size >= ``tokens`` (`tokens_per_state`),
    else the last (the padded layout, which holds any states; tiles may need more rows per state than the template
    has slots): int32 [], or one per element of ``tokens``. It counts the sizes below ``tokens``: one fused
    comparison, where a binary search (`jnp.searchsorted`) is a while loop of small kernels in the HLO."""
    below = jnp.sum(jnp.asarray(sizes, jnp.int32) < tokens.astype(jnp.int32)[..., None], axis=-1, dtype=jnp.int32)
    return jnp.minimum(below, len(sizes) - 1)


def identity(x):
    """The padded layout's pack and unpack (and a tile layout's, where attention needs no unpacking)."""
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
        return identity, identity, None, _slot0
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


def tile_rows(num_nodes: int) -> int:
    """Rows per tile of `tile_layout` for a template of ``num_nodes`` slots: the power of two >= it (>= 8), the row
    count the fused kernels take per state on the padded layout (`sppo_jax.fused`)."""
    return max(8, 1 << (int(num_nodes) - 1).bit_length())


def _next_fit(counts: jax.Array, tile: int):
    """Where states of ``counts`` [S] real nodes (each <= ``tile``) go in rows of ``tile``-row tiles: next fit, in
    state order, as a loop over the states would place them: a state goes whole into the current tile if its rows
    fit there, else it starts the next tile (a state of no nodes takes no rows). The loop's carry, the current
    tile's fill, has ``tile`` + 1 values, so each state is a map of fills (a table), and the fill before every
    state is a prefix of table compositions (`jax.lax.associative_scan`): ~2 log2(S) rounds of small gathers,
    not S steps. (row offset of each state [S], rows used [], i.e. the last tile's end.)"""
    c = counts.astype(jnp.int32)
    fill = jnp.arange(tile + 1, dtype=jnp.int32)[None, :] + c[:, None]
    step = jnp.where(fill <= tile, fill, c[:, None])  # [S, tile + 1]: the fill after a state, by the fill before
    after = jax.lax.associative_scan(lambda a, b: jnp.take_along_axis(b, a, axis=-1), step)[:, 0]
    before = jnp.concatenate([jnp.zeros(1, jnp.int32), after[:-1]])
    new = (c > 0) & ((before == 0) | (before + c > tile))  # the state opens a tile (the first one, or a full one)
    tile_of = jnp.cumsum(new, dtype=jnp.int32) - 1
    offset = tile_of * tile + jnp.where(new, 0, before)
    return offset, jnp.where(tile_of[-1] >= 0, tile_of[-1] * tile + after[-1], 0)


def fold_order(counts: jax.Array) -> jax.Array:
    """The order `tile_layout` places states in: by real nodes, the largest and the smallest alternating
    (largest, smallest, 2nd largest, 2nd smallest, ...), so next fit pairs a large design with a small one. In
    state order a design of 17 nodes followed by one of 16 closes its tile with 15 rows empty, and crawler's
    designs of 5-23 nodes (mean ~13) needed 16.3-16.8 rows per state; folded, every pair fits and they need 16
    (docs/performance.md, tiles). A permutation of the states [S]."""
    s = counts.shape[0]
    desc = jnp.argsort(-counts.astype(jnp.int32), stable=True)
    j = jnp.arange(s)
    return desc[jnp.where(j % 2 == 0, j // 2, s - 1 - j // 2)]


def tile_offsets(counts: jax.Array, tile: int):
    """(row offset of each state [S], rows used []) of states of ``counts`` real nodes in ``tile``-row tiles:
    `_next_fit` over the states in `fold_order`, each state's offset returned in its own place."""
    order = fold_order(counts)
    offset, used = _next_fit(counts[order], tile)
    return jnp.zeros_like(offset).at[order].set(offset, unique_indices=True), used


def tile_layout(node_mask: jax.Array, tokens: int):
    """(pack, unpack, overflow, root, segments) for the fused kernels: the states ``node_mask`` [..., N]'s real
    nodes in tiles of `tile_rows` (N) rows, each state's nodes whole and in slot order in one tile (`tile_offsets`),
    ``tokens`` rows per state in all (the tiles: states x ``tokens`` / tile, rounded up). ``pack`` maps
    [..., N, F] to [tiles, tile, F] (empty rows zero), ``unpack`` back (padded rows zero), ``root`` maps
    [tiles, tile, F] to the roots' (slot 0's) rows [..., F], ``overflow`` [] is True when the states need more
    tiles than there are, and ``segments`` [tiles, tile] float32 numbers the rows by state (1 + the state's
    index; 0: empty): attention stays within a segment. As `token_layout`, every map is a gather with unique
    indices, so reverse mode is a collision-free scatter and forward mode a gather."""
    lead, n = node_mask.shape[:-1], node_mask.shape[-1]
    tile, states = tile_rows(n), math.prod(lead)
    capacity = -(-states * int(tokens) // tile) * tile
    mask = node_mask.reshape(states, n)
    offset, used = tile_offsets(jnp.sum(mask, axis=1, dtype=jnp.int32), tile)
    place = offset[:, None] + jnp.cumsum(mask, axis=1, dtype=jnp.int32) - 1
    slots = states * n
    # padded slots: distinct and out of range, beyond every real row even when the tiles overflow (< states x tile)
    padded = states * tile + jnp.arange(slots, dtype=jnp.int32).reshape(states, n)
    place = jnp.where(mask, place, padded).reshape(slots)
    rows = jnp.arange(capacity, dtype=jnp.int32)
    source = (slots + rows).at[place].set(jnp.arange(slots, dtype=jnp.int32), mode="drop", unique_indices=True)
    segments = jnp.where(source < slots, source // n + 1, 0).astype(jnp.float32).reshape(-1, tile)

    def pack(x):
        x = x.reshape((slots,) + x.shape[len(lead) + 1 :])
        p = x.at[source].get(mode="fill", fill_value=0, unique_indices=True)
        return p.reshape((-1, tile) + p.shape[1:])

    def unpack(p):
        p = p.reshape((capacity,) + p.shape[2:])
        return p.at[place].get(mode="fill", fill_value=0, unique_indices=True).reshape(lead + (n,) + p.shape[1:])

    def root(p):
        p = p.reshape((capacity,) + p.shape[2:])
        out = p.at[place.reshape(states, n)[:, 0]].get(mode="fill", fill_value=0, unique_indices=True)
        return out.reshape(lead + p.shape[1:])

    return pack, unpack, used > capacity, root, segments


def tiled_tokens_per_state(*node_masks: jax.Array) -> jax.Array:
    """`tokens_per_state` for `tile_layout`: the smallest ``k`` whose tiles hold each of ``node_masks``' states,
    the largest over them. At least `tokens_per_state` (a tile may keep empty rows). int32 []."""
    need = []
    for m in node_masks:
        states = math.prod(m.shape[:-1])
        tile = tile_rows(m.shape[-1])
        tiles = -(-tile_offsets(jnp.sum(m.reshape(states, -1), axis=1, dtype=jnp.int32), tile)[1] // tile)
        need.append(jnp.where(tiles > 0, (tiles - 1) * tile // states + 1, 0))  # least k: ceil(S k / tile) >= tiles
    return jnp.max(jnp.stack(need)).astype(jnp.int32)
