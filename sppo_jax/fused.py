"""One transformer block (`networks.Block`) as fused kernels: its forward, its VJP and its JVP, by recomputation.

The learning phase is bandwidth-bound (docs/performance.md): an XLA block writes and reads back every
intermediate of LayerNorm, q/k/v, the attention scores and the FFN's 256-wide hidden layer, for the forward and
again for each derivative. Here the block runs in Pallas kernels on tiles of N rows, one program per ``group`` of
tiles, each tile's [N, 64] rows in on-chip memory: the forward reads h and writes the output; the VJP reads h and
the output cotangent and writes the input cotangent and one partial parameter gradient per program; the JVP reads
h and its tangent (and the parameter tangents) and writes the output tangent. Both derivatives recompute the
forward (as flash attention does) instead of storing anything, so a block moves a few tensors of [B, N, 64]
instead of ~40.

The math is `networks.Block`'s, in float32, with attention confined to segments: a tile is one state on the padded
layout (every slot computed, padded keys masked, padded rows meaningless), or several states' real nodes
(`compact.tile_layout`, so the cost follows the real bodies), with ``N`` rounded up to a power of two (extra rows in
no segment). A kernel has no transpose, so one function cannot serve both modes: `fused_block` (`jax.custom_vjp`) is
differentiable in reverse mode and `fused_block_tangent` (`jax.custom_jvp`) in forward mode.
`networks.Networks.fused` builds networks of either; the Fisher-vector products of the leader's CG solve take J u
from the forward ones and Jᵀ from the reverse ones (`sppo_jax.stackelberg.linearise_dist`). The XLA path stays the
reference. On the CPU the kernels run in Pallas' interpret mode (the tests, the cost model); on a GPU as Triton
kernels.
"""

from __future__ import annotations

import functools
import math

import jax
import jax.numpy as jnp
from jax.experimental import pallas as pl
from jax.experimental.pallas import triton as pltriton

from sppo_jax.compact import tile_rows

EPSILON = 1e-5  # networks.Block's LayerNorms
GROUP = 16  # tiles per program at most: 2048 states make 128 programs padded (an H100 has 132 SMs)
PROGRAMS = 128  # programs `program_group` keeps where it can: about one per SM (one fits, by its registers)
# Rows of a kernel tile, at least: consecutive tiles of fewer rows are joined into one (their segments kept apart).
# On Hopper, Triton emits wgmma for products of >= 64 rows, mma.sync below; and each tile of a program reloads the
# parameters and adds its partial parameter gradients, so larger tiles move fewer bytes per row on chip
# (`config.fused_tile_rows`; tools/triton_resources.py --rows gives their registers and spills).
TILE_ROWS = 32
# Where the VJP's partial parameter gradients go: False, one block per program, each tile adding its part into it
# (a load, an add and a store per tile, one after the other); True, one block per tile, each stored once (no loads,
# tiles x ~180 KB of output for XLA to sum).
TILE_PARTIALS = False
# Triton's launch settings, compiled for sm_90 by tools/triton_resources.py. Software pipelining (Pallas' default:
# 3 stages) buffers each stage's parameter loads of the tile loop in shared memory: 399 / 646 / 798 KB for the
# forward / VJP / JVP kernels, of an H100's 227 KB per block, where one stage needs 32 / 40 / 48 KB. Every kernel
# takes all 255 registers a thread may have; ptxas spills 0.2 / 2.1 / 0.8 KB per thread with 4 warps, 0 / 0.7 /
# 0.6 KB with 8; on an H200 a gradient (forward and VJP, before the FFN chunks) took half the time with 8 warps as
# with 4 (docs/performance.md).
NUM_STAGES = 1
FFN_CHUNK = 64  # the FFN's hidden columns per step: [N, 64] pieces stay live, not [N, 256] arrays (shared memory
# of one stage 96 / 80 / 128 KB without chunks)
NUM_WARPS = 8  # None: Pallas' default (4); tools/gpu/fused_check.py --num-warps times others on a GPU
KERNEL_SCOPE = "fused_kernel"  # named scope of every kernel here (experiments/cost.py: one kernel each)
_PARAMS = (  # (sub-module, parameter) of a Block, in the kernels' argument order
    ("ln1", "scale"),
    ("ln1", "bias"),
    ("query", "kernel"),
    ("query", "bias"),
    ("key", "kernel"),
    ("key", "bias"),
    ("value", "kernel"),
    ("value", "bias"),
    ("ln2", "scale"),
    ("ln2", "bias"),
    ("ffn_in", "kernel"),
    ("ffn_in", "bias"),
    ("ffn_out", "kernel"),
    ("ffn_out", "bias"),
)


def _ln(x, scale, bias):
    """LayerNorm over the last axis as `networks.layer_norm`: (output, normalised input, 1/std per row)."""
    mean = jnp.mean(x, axis=-1, keepdims=True)
    centred = x - mean
    r = jax.lax.rsqrt(jnp.mean(centred * centred, axis=-1, keepdims=True) + EPSILON)
    x_hat = centred * r
    return x_hat * scale + bias, x_hat, r


def _ln_vjp(dy, x_hat, r, scale_ref, g_scale, g_bias, add):
    """The input cotangent of `_ln` for the output cotangent ``dy``; the scale's and bias's given to ``add`` with
    their refs (`_backward`)."""
    add(g_scale, _colsum(dy * x_hat))
    add(g_bias, _colsum(dy))
    d_hat = dy * scale_ref[...]
    mean = functools.partial(jnp.mean, axis=-1, keepdims=True)
    return r * (d_hat - mean(d_hat) - x_hat * mean(d_hat * x_hat))


def _dot(a, b):
    return jnp.dot(a, b, preferred_element_type=jnp.float32)


def _dot_t(a, b):  # a @ b.T
    return jax.lax.dot_general(a, b, (((1,), (1,)), ((), ())), preferred_element_type=jnp.float32)


def _t_dot(a, b):  # a.T @ b
    return jax.lax.dot_general(a, b, (((0,), (0,)), ((), ())), preferred_element_type=jnp.float32)


def _attention_weights(q, k, seg):
    """Softmax of the scaled scores q kᵀ, a row attending to the rows of its own nonzero segment (``seg``: the
    segments as a column [N, 1] and a row [1, N])."""
    (seg_q, seg_k) = seg
    scores = _dot_t(q, k) / math.sqrt(q.shape[-1])
    scores = jnp.where((seg_q == seg_k) & (seg_k > 0), scores, jnp.finfo(jnp.float32).min)
    e = jnp.exp(scores - jnp.max(scores, axis=-1, keepdims=True))
    return e / jnp.sum(e, axis=-1, keepdims=True)


def _silu(z):
    """(sigmoid(z), SiLU(z) = z·sigmoid(z)); the sigmoid also gives SiLU's slope (`_silu_slope`)."""
    sig = 1.0 / (1.0 + jnp.exp(-z))
    return sig, z * sig


def _silu_slope(z, sig):
    return sig * (1.0 + z * (1.0 - sig))


def _chunks(features: int):
    """The FFN's hidden columns in pieces of `FFN_CHUNK` (static slices of ``features``)."""
    return [pl.ds(j, FFN_CHUNK) for j in range(0, features, FFN_CHUNK)]


def _attention(x, seg, p):
    """The block's first half on one tile: h = x + attention(LN1(x)), and what its VJP needs."""
    s1, b1, wq, bq, wk, bk, wv, bv = p[:8]
    y1, xh1, r1 = _ln(x, s1[...], b1[...])
    q, k, v = _dot(y1, wq[...]) + bq[...], _dot(y1, wk[...]) + bk[...], _dot(y1, wv[...]) + bv[...]
    weights = _attention_weights(q, k, seg)
    return x + _dot(weights, v), (y1, xh1, r1, q, k, v, weights)


def _forward(x, seg, p):
    """One tile's block, x [N, D] with its rows' segments ``seg`` (`_attention_weights`), with the parameter refs
    ``p`` (`_PARAMS` order; each read where it is used, and the FFN's hidden layer formed `FFN_CHUNK` columns at
    a time, to keep the kernel's live values few)."""
    s2, b2, w1, c1, w2, c2 = p[8:]
    h, _ = _attention(x, seg, p)
    y2, _, _ = _ln(h, s2[...], b2[...])
    out = h + c2[...]
    for cols in _chunks(w1.shape[1]):
        _, act = _silu(_dot(y2, w1[:, cols]) + c1[:, cols])
        out = out + _dot(act, w2[cols, :])
    return out


def _backward(x, seg, p, d_out, g, add):
    """One tile's input cotangent for the output cotangent ``d_out``, its parameter cotangents given to
    ``add(ref, value, at)`` with their refs ``g`` (`_PARAMS` order) as they are formed, each element once; the
    forward is recomputed, the FFN's chunk by chunk."""
    s1, b1, wq, bq, wk, bk, wv, bv, s2, b2, w1, c1, w2, c2 = p
    g_s1, g_b1, g_wq, g_bq, g_wk, g_bk, g_wv, g_bv, g_s2, g_b2, g_w1, g_c1, g_w2, g_c2 = g
    h, (y1, xh1, r1, q, k, v, weights) = _attention(x, seg, p)
    y2, xh2, r2 = _ln(h, s2[...], b2[...])
    add(g_c2, _colsum(d_out))
    d_y2 = jnp.zeros_like(y2)
    for cols in _chunks(w1.shape[1]):
        z = _dot(y2, w1[:, cols]) + c1[:, cols]
        sig, act = _silu(z)
        add(g_w2, _t_dot(act, d_out), (cols, slice(None)))
        d_z = _dot_t(d_out, w2[cols, :]) * _silu_slope(z, sig)
        add(g_w1, _t_dot(y2, d_z), (slice(None), cols))
        add(g_c1, _colsum(d_z), (slice(None), cols))
        d_y2 = d_y2 + _dot_t(d_z, w1[:, cols])
    d_h = d_out + _ln_vjp(d_y2, xh2, r2, s2, g_s2, g_b2, add)
    d_weights = _dot_t(d_h, v)
    d_v = _t_dot(weights, d_h)
    d_scores = weights * (d_weights - jnp.sum(d_weights * weights, axis=-1, keepdims=True)) / math.sqrt(x.shape[-1])
    d_q, d_k = _dot(d_scores, k), _t_dot(d_scores, q)
    for d, g_w, g_b in ((d_q, g_wq, g_bq), (d_k, g_wk, g_bk), (d_v, g_wv, g_bv)):
        add(g_w, _t_dot(y1, d))
        add(g_b, _colsum(d))
    d_y1 = _dot_t(d_q, wq[...]) + _dot_t(d_k, wk[...]) + _dot_t(d_v, wv[...])
    return d_h + _ln_vjp(d_y1, xh1, r1, s1, g_s1, g_b1, add)


def _ln_jvp(dx, x_hat, r, scale, d_scale, d_bias):
    """The tangent of `_ln`'s output for the input tangent ``dx`` and the scale's and bias's tangents."""
    mean = functools.partial(jnp.mean, axis=-1, keepdims=True)
    d_hat = r * (dx - mean(dx) - x_hat * mean(x_hat * dx))
    return d_hat * scale + x_hat * d_scale + d_bias


def _tangent(x, dx, seg, p, dp):
    """One tile's output tangent for the input tangent ``dx`` and the parameter tangents ``dp`` (refs, as ``p``).
    Each step's value and tangent are formed together, so only the current step's stay live (recomputing the whole
    forward first kept all of it in registers: ptxas spilled 31 KB per thread, `tools/triton_resources.py`)."""
    s1, b1, wq, bq, wk, bk, wv, bv, s2, b2, w1, c1, w2, c2 = p
    ds1, db1, dwq, dbq, dwk, dbk, dwv, dbv, ds2, db2, dw1, dc1, dw2, dc2 = dp
    y1, xh1, r1 = _ln(x, s1[...], b1[...])
    dy1 = _ln_jvp(dx, xh1, r1, s1[...], ds1[...], db1[...])
    (q, dq), (k, dk), (v, dv) = (
        (_dot(y1, w[...]) + b[...], _dot(dy1, w[...]) + _dot(y1, dw[...]) + db[...])
        for w, b, dw, db in ((wq, bq, dwq, dbq), (wk, bk, dwk, dbk), (wv, bv, dwv, dbv))
    )
    weights = _attention_weights(q, k, seg)
    d_scores = (_dot_t(dq, k) + _dot_t(q, dk)) / math.sqrt(x.shape[-1])
    d_weights = weights * (d_scores - jnp.sum(weights * d_scores, axis=-1, keepdims=True))
    h = x + _dot(weights, v)
    dh = dx + _dot(d_weights, v) + _dot(weights, dv)
    y2, xh2, r2 = _ln(h, s2[...], b2[...])
    dy2 = _ln_jvp(dh, xh2, r2, s2[...], ds2[...], db2[...])
    d_out = dh + dc2[...]
    for cols in _chunks(w1.shape[1]):
        z = _dot(y2, w1[:, cols]) + c1[:, cols]
        dz = _dot(dy2, w1[:, cols]) + _dot(y2, dw1[:, cols]) + dc1[:, cols]
        sig, act = _silu(z)
        d_out = d_out + _dot(dz * _silu_slope(z, sig), w2[cols, :]) + _dot(act, dw2[cols, :])
    return d_out


def _colsum(x):
    return jnp.sum(x, axis=0, keepdims=True)


def _add(ref, value, at=...):
    ref[at] += value


def _put(tile, group, ref, value, at=...):
    """``value`` stored at ``at`` in tile ``tile``'s slot of ``ref`` [group·R, C], one slot of R rows per tile of
    the program (`TILE_PARTIALS`)."""
    rows = ref.shape[0] // group
    r, c = (slice(None), slice(None)) if at is ... else at
    start, size = (0, rows) if isinstance(r, slice) else (r.start, r.size)
    ref[pl.ds(tile * rows + start, size), c] = value


def _full(a):
    return pl.BlockSpec(a.shape, lambda i: (0,) * a.ndim)


def _each_tile(group, n, seg_ref, seg_col_ref, tile):
    """``tile(g, rows, seg)`` for the program's ``group`` tiles of ``n`` rows one after the other (``rows``: tile
    g's rows; ``seg``: their segments as a column and as a row, `_forward`)."""

    def body(g, carry):
        rows = pl.ds(g * n, n)
        tile(g, rows, (seg_col_ref[rows, :], seg_ref[pl.ds(g, 1), :]))
        return carry

    jax.lax.fori_loop(0, group, body, 0)


def _forward_kernel(group, n, x_ref, seg_ref, seg_col_ref, *refs):
    *p_refs, out_ref = refs

    def tile(g, rows, seg):
        out_ref[rows, :] = _forward(x_ref[rows, :], seg, p_refs)

    _each_tile(group, n, seg_ref, seg_col_ref, tile)


def _backward_kernel(group, n, x_ref, seg_ref, seg_col_ref, d_out_ref, *refs):
    """The parameter cotangents in the blocks of the outputs: summed over the program's tiles, or one slot per
    tile (`TILE_PARTIALS`)."""
    p_refs, (d_x_ref, *g_refs) = refs[: len(_PARAMS)], refs[len(_PARAMS) :]
    if not TILE_PARTIALS:
        for r in g_refs:
            r[...] = jnp.zeros(r.shape, jnp.float32)

    def tile(g, rows, seg):
        add = functools.partial(_put, g, group) if TILE_PARTIALS else _add
        d_x_ref[rows, :] = _backward(x_ref[rows, :], seg, p_refs, d_out_ref[rows, :], g_refs, add)

    _each_tile(group, n, seg_ref, seg_col_ref, tile)


def _tangent_kernel(group, n, x_ref, seg_ref, seg_col_ref, dx_ref, *refs):
    p_refs, dp_refs, d_out_ref = refs[: len(_PARAMS)], refs[len(_PARAMS) : 2 * len(_PARAMS)], refs[-1]

    def tile(g, rows, seg):
        d_out_ref[rows, :] = _tangent(x_ref[rows, :], dx_ref[rows, :], seg, p_refs, dp_refs)

    _each_tile(group, n, seg_ref, seg_col_ref, tile)


def program_group(tiles: int) -> int:
    """Tiles per program for ``tiles`` tiles: `GROUP`, halved while fewer than `PROGRAMS` programs would run. A
    program takes a whole SM (all its registers), and on an H200 8 tiles per program ran as fast as 16 where both
    made >= 128 programs, so the time follows the tiles per SM; in 16-row blocks 2048 states make 1024 tiles, which
    16 per program would put on half the SMs."""
    group = GROUP
    while group > 1 and tiles // group < PROGRAMS:
        group //= 2
    return group


def _flat_params(params):
    """The block's parameters in `_PARAMS` order, float32, vectors as rows [1, F]."""
    return [jnp.atleast_2d(jnp.asarray(params[mod][name], jnp.float32)) for mod, name in _PARAMS]


def _call(kernel, grid, in_arrays, in_specs, out_shapes, out_specs):
    """One Pallas kernel under the named scope `KERNEL_SCOPE` (the cost model counts it as one kernel): in
    interpret mode where the program is lowered for the CPU, else a Triton kernel (Pallas' other GPU backend,
    Mosaic GPU, stages every block in shared memory, which these blocks overflow). The choice follows the
    platform lowered for, not the default backend: the cost model compiles for the CPU on a GPU machine too."""

    def run(interpret):
        return pl.pallas_call(
            kernel,
            out_shape=out_shapes,
            grid=grid,
            in_specs=in_specs,
            out_specs=out_specs,
            interpret=interpret,
            compiler_params=None if interpret else pltriton.CompilerParams(num_warps=NUM_WARPS, num_stages=NUM_STAGES),
        )

    with jax.named_scope(KERNEL_SCOPE):
        return jax.lax.platform_dependent(*in_arrays, cpu=run(True), default=run(False))


def _rows_call(kernel, group, rows, h, segments, row_inputs, params, partials=()):
    """``kernel`` over the tiles of h [..., N, D]: each tile's N rows rounded up to a power of two M, consecutive
    tiles joined into kernel tiles of ``rows`` rows where M is fewer (a row's segment s > 0 becomes s·J + j for
    tile j of the J joined, so no two tiles' segments meet), ``group`` kernel tiles per program (None:
    `program_group`), the kernel tiles padded to a multiple of it, the added rows in segment 0. Its inputs: h as
    rows [T·R, D], the rows' segments [..., N] as [T, R] and as a column [T·R, 1], the arrays ``row_inputs``
    (shaped as h) as rows, and the 2-d ``params`` (`_flat_params`) whole in every program. Returns its row output
    shaped as h, and per 2-d array [a, b] of ``partials`` the sum of the blocks each program writes: [a, b], or
    [group·a, b] with `TILE_PARTIALS` (a slot per tile)."""
    *lead, n, d = h.shape
    states, m = math.prod(lead), tile_rows(n)
    join = max(1, rows // m)  # tiles per kernel tile
    r = m * join
    tiles = -(-states // join)
    group = program_group(tiles) if group is None else group
    programs = -(-tiles // group)
    padded = programs * group * join  # tiles of m rows, padding included
    slots = group if TILE_PARTIALS else 1  # partial-gradient blocks per program

    def as_rows(a):
        x = jnp.zeros((padded, m, d), jnp.float32)
        return x.at[:states, :n].set(a.reshape(states, n, d).astype(jnp.float32)).reshape(padded * m, d)

    seg = jnp.zeros((padded, m), jnp.float32).at[:states, :n].set(segments.reshape(states, n).astype(jnp.float32))
    if join > 1:
        seg = jnp.where(seg > 0, seg * join + (jnp.arange(padded) % join)[:, None], 0)
    seg = seg.reshape(padded // join, r)
    row_spec = pl.BlockSpec((group * r, d), lambda i: (i, 0))
    seg_specs = [pl.BlockSpec((group, r), lambda i: (i, 0)), pl.BlockSpec((group * r, 1), lambda i: (i, 0))]
    out, *parts = _call(
        functools.partial(kernel, group, r),
        (programs,),
        [as_rows(h), seg, seg.reshape(padded * m, 1), *map(as_rows, row_inputs), *params],
        [row_spec, *seg_specs, *(row_spec for _ in row_inputs), *map(_full, params)],
        [jax.ShapeDtypeStruct((padded * m, d), jnp.float32)]
        + [jax.ShapeDtypeStruct((programs * slots * a.shape[0], a.shape[1]), jnp.float32) for a in partials],
        [row_spec, *(pl.BlockSpec((slots * a.shape[0], a.shape[1]), lambda i: (i, 0)) for a in partials)],
    )
    out = out.reshape(padded, m, d)[:states, :n].reshape(h.shape).astype(h.dtype)
    return out, [part.reshape(programs * slots, *a.shape).sum(axis=0) for a, part in zip(partials, parts)]


def _run_forward(h, segments, params, group, rows):
    return _rows_call(_forward_kernel, group, rows, h, segments, [], _flat_params(params))[0]


def _run_backward(h, segments, params, d_out, group, rows):
    p = _flat_params(params)
    d_h, sums = _rows_call(_backward_kernel, group, rows, h, segments, [d_out], p, partials=p)
    grads = {}
    for (mod, name), g in zip(_PARAMS, sums):
        ref = params[mod][name]
        grads.setdefault(mod, {})[name] = g.reshape(ref.shape).astype(ref.dtype)
    return d_h, grads


def _run_tangent(h, segments, params, dh, d_params, group, rows):
    p = _flat_params(params) + _flat_params(d_params)
    return _rows_call(_tangent_kernel, group, rows, h, segments, [dh], p)[0]


@functools.partial(jax.custom_vjp, nondiff_argnums=(3, 4))
def fused_block(h, segments, params, group: int | None = None, rows: int = TILE_ROWS):
    """`networks.Block` as fused Pallas kernels on tiles h [..., N, 64] (``params``: the block's flax parameters
    {ln1, query, key, value, ln2, ffn_in, ffn_out}), in kernel tiles of ``rows`` rows at least (`TILE_ROWS`),
    ``group`` of them per program (None: `program_group`). ``segments`` [..., N] numbers each tile's rows: a row
    attends to the rows of its tile in its own segment, none in segment 0. A node mask is the padded layout (a
    tile per state, its real nodes segment 1); `compact.tile_layout` packs several states per tile. Rows in
    segment 0 come out meaningless. Reverse mode only (`fused_block_tangent` is the forward-mode twin)."""
    return _run_forward(h, segments, params, group, rows)


def _fused_fwd(h, segments, params, group, rows):
    return _run_forward(h, segments, params, group, rows), (h, segments, params)


def _fused_bwd(group, rows, res, d_out):
    h, segments, params = res
    d_h, grads = _run_backward(h, segments, params, d_out, group, rows)
    return d_h, None, grads


fused_block.defvjp(_fused_fwd, _fused_bwd)


@functools.partial(jax.custom_jvp, nondiff_argnums=(3, 4))
def fused_block_tangent(h, segments, params, group: int | None = None, rows: int = TILE_ROWS):
    """`fused_block` for forward mode: the same forward kernel, and its JVP as a third kernel (input and parameter
    tangents in, output tangent out, the forward recomputed inside). Its tangent is no transposable map, so reverse
    mode goes through `fused_block`; the Fisher-vector products take J u here and Jᵀ there (`sppo_jax.stackelberg`,
    `linearise_dist`)."""
    return _run_forward(h, segments, params, group, rows)


@fused_block_tangent.defjvp
def _fused_block_tangent_jvp(group, rows, primals, tangents):
    h, segments, params = primals
    dh, _, d_params = tangents
    out = _run_forward(h, segments, params, group, rows)
    return out, _run_tangent(h, segments, params, dh, d_params, group, rows)
