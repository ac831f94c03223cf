"""The fused transformer block (sppo_jax/fused.py, Pallas interpret mode on the CPU) equals `networks.Block` on the
padded layout in value, in input and parameter gradients (also vmapped) and in forward-mode tangents; networks on
tiles of several designs equal the padded XLA networks; and the cost model counts each of its kernels once, by what
it reads and writes. A whole update: tests/e2e/test_node_buckets.py."""

import jax
import jax.numpy as jnp
import numpy as np
import pytest

from envs_mjx.types import CONTROL, ObsSpec
from sppo_jax import compact as cp
from sppo_jax import networks as nets
from sppo_jax.fused import fused_block, fused_block_tangent


def _same(x):
    return x


def _block_case(lead=(20,), n=29, seed=0):
    rng = np.random.default_rng(seed)
    h = jnp.asarray(rng.normal(size=lead + (n, nets.HIDDEN)), jnp.float32)
    mask = jnp.asarray(rng.random(lead + (n,)) < 0.4).at[..., 0].set(True)
    block = nets.Block(jnp.float32)
    params = block.init(jax.random.key(seed), h, mask, _same, _same)["params"]
    w = jnp.asarray(rng.normal(size=h.shape), jnp.float32)
    return h, mask, block, params, w


def _close(got, want, rtol=2e-5):
    """Leaves equal to float32 rounding, relative to each leaf's largest entry (the key bias's gradient is zero in
    exact arithmetic, as softmax ignores a constant per row, so only its rounding is compared)."""
    for (path, a), b in zip(jax.tree_util.tree_flatten_with_path(want)[0], jax.tree.leaves(got)):
        key_bias = "['key']['bias']" in jax.tree_util.keystr(path)
        scale = max(float(jnp.max(jnp.abs(a))), 1.0 if key_bias else 1e-30)
        np.testing.assert_allclose(np.asarray(b), np.asarray(a), rtol=0, atol=rtol * scale, err_msg=str(path))


def test_fused_block_equals_the_xla_block_in_value_and_gradients():
    """A [4, 5] batch of states (two programs of 16, the second padded), 29 slots (32 in the kernels), ~40% of the
    nodes real: real rows' outputs and the gradients of a weighted sum of them."""
    h, mask, block, params, w = _block_case((4, 5))

    def xla(h, p):
        return block.apply({"params": p}, h, mask, _same, _same)

    def fused(h, p):
        return fused_block(h, mask, p, 16)

    real = mask[..., None]
    _close(jnp.where(real, fused(h, params), 0), jnp.where(real, xla(h, params), 0))

    def loss(f):
        return lambda h, p: jnp.sum(jnp.where(real, f(h, p), 0) * w)

    want = jax.grad(loss(xla), argnums=(0, 1))(h, params)
    got = jax.jit(jax.grad(loss(fused), argnums=(0, 1)))(h, params)
    _close(got, want)
    assert float(jnp.max(jnp.abs(want[0]))) > 0.1  # the comparison is not between zeros


def test_fused_block_gradients_under_vmap_over_seeds():
    """Two seeds' parameters and inputs vmapped (as `--seeds` trains them, a named axis): each seed's gradients
    equal the XLA block's."""
    h, mask, block, params, w = _block_case((20,), seed=2)
    hs = jnp.stack([h, -h])
    ps = jax.tree.map(lambda x: jnp.stack([x, 1.1 * x]), params)
    real = mask[..., None]

    def grads(f):
        loss = lambda h, p: jnp.sum(jnp.where(real, f(h, p), 0) * w)  # noqa: E731
        return jax.vmap(jax.grad(loss, argnums=(0, 1)), axis_name="seed")

    want = grads(lambda h, p: block.apply({"params": p}, h, mask, _same, _same))(hs, ps)
    _close(jax.jit(grads(lambda h, p: fused_block(h, mask, p, 16)))(hs, ps), want)


def test_the_forward_mode_fused_block_equals_the_xla_block_in_value_and_tangent():
    """`fused_block_tangent`: value and JVP (input and parameter tangents together, also through `jax.linearize`,
    as the Fisher products take it) equal the XLA block's on the real rows."""
    h, mask, block, params, _ = _block_case((4, 5), seed=1)
    rng = np.random.default_rng(3)
    dh = jnp.asarray(rng.normal(size=h.shape), jnp.float32)
    dp = jax.tree.map(lambda x: jnp.asarray(rng.normal(size=x.shape), jnp.float32), params)
    real = mask[..., None]

    def xla(h, p):
        return jnp.where(real, block.apply({"params": p}, h, mask, _same, _same), 0)

    def fused(h, p):
        return jnp.where(real, fused_block_tangent(h, mask, p, 16), 0)

    want = jax.jvp(xla, (h, params), (dh, dp))
    _close(jax.jit(lambda *a: jax.jvp(fused, a[:2], a[2:]))(h, params, dh, dp), want)
    _, lin = jax.linearize(fused, h, params)
    _close(jax.jit(lin)(dh, dp), want[1])
    assert float(jnp.max(jnp.abs(want[1]))) > 1.0


def _graph(states=24, seed=0):
    """``states`` designs of 3-19 real nodes (the root and random other slots) in the crawler's 29 slots, padded
    rows holding garbage: (spec, nodes, node_mask, body_index)."""
    spec = ObsSpec(num_nodes=29, depth_dim=4, sim_dim=5)
    rng = np.random.default_rng(seed)
    mask = np.zeros((states, spec.num_nodes), bool)
    for i, c in enumerate(rng.integers(3, 20, states)):
        mask[i, 0] = True
        mask[i, 1 + rng.choice(spec.num_nodes - 1, c - 1, replace=False)] = True
    nodes = np.where(mask[..., None], rng.normal(size=(states, spec.num_nodes, spec.feature_dim)), 30.0)
    index = rng.integers(0, 256, mask.shape)
    return spec, jnp.asarray(nodes, jnp.float32), jnp.asarray(mask), jnp.asarray(index, jnp.int32)


def test_networks_on_real_nodes_in_tiles_equal_the_padded_xla_networks():
    """Fused blocks with ``tokens`` run on `compact.tile_layout`'s tiles, several designs per tile: the control
    policy's means on real nodes, the control critic's values and the gradients of a weighted sum of both equal
    the padded XLA networks' to float32 rounding; forward mode (the Fisher products' J u) too. With the tiles one
    token per state too few: NaN, never a silently different number."""
    spec, nodes, mask, index = _graph()
    xla = nets.make_networks(spec, control_log_std_init=-0.5)
    _, follower, critic = nets.init_params(xla, jax.random.key(0))
    k = int(cp.tiled_tokens_per_state(mask))
    assert int(cp.tokens_per_state(mask)) <= k < 16  # several designs share a tile
    w = jnp.asarray(np.random.default_rng(1).normal(size=mask.shape), jnp.float32)

    def outputs(networks, f, c):
        mean = nets.control_dist(networks, f, nodes, mask, index)[0]  # [states, 29]: one control per node
        return jnp.where(mask, mean, 0), nets.stage_value(networks, c, CONTROL, nodes, mask, index)

    def loss(networks):
        def total(f, c):
            mean, v = outputs(networks, f, c)
            return jnp.sum(mean * w) + jnp.sum(v), (mean, v)

        return jax.value_and_grad(total, argnums=(0, 1), has_aux=True)

    (_, want), grads = jax.jit(loss(xla))(follower, critic)
    (_, got), got_grads = jax.jit(loss(xla.with_tokens(k).fused("reverse")))(follower, critic)
    _close(got, want)
    _close(got_grads, grads)
    assert float(jnp.max(jnp.abs(want[0]))) > 0.1  # the comparisons are not between zeros
    assert max(float(jnp.max(jnp.abs(g))) for g in jax.tree.leaves(grads)) > 0.1

    u = jax.tree.map(lambda x: jnp.asarray(np.random.default_rng(2).normal(size=x.shape), jnp.float32), follower)

    def tangent(networks):
        return jax.jit(lambda f, v: jax.jvp(lambda f_: outputs(networks, f_, critic)[0], (f,), (v,))[1])(follower, u)

    _close(tangent(xla.with_tokens(k).fused("forward")), tangent(xla))

    short = xla.with_tokens(k - 1).fused("reverse")
    assert np.all(np.isnan(np.asarray(jax.jit(lambda f, c: outputs(short, f, c)[1])(follower, critic))))


def test_the_cost_model_counts_a_fused_kernel_once_by_its_inputs_and_outputs():
    """The gradient of a fused block compiles to one backward kernel (the forward is dead code): the model counts
    it as one kernel moving about its inputs and outputs (x, dy, dx: 3 x [32 states x 32 slots x 64]; the partial
    parameter gradients, 2 programs x 45,824 floats), not the ~20 tensors per state its interpreted body writes."""
    from experiments.cost import hlo_cost

    h, mask, block, params, _ = _block_case((32,))
    f = jax.jit(jax.grad(lambda h, p: jnp.sum(fused_block(h, mask, p, 16)), argnums=(0, 1)))
    c = hlo_cost(f.lower(h, params).compile().as_text(), ("fused_kernel",))
    kernel = c["scopes"]["fused_kernel"]["total"]
    io = 3 * 32 * 32 * 64 * 4 + 2 * sum(x.size for x in jax.tree.leaves(params)) * 4
    assert kernel["kernels"] == 1
    assert io <= kernel["bytes"] <= 1.5 * io
    # its matmuls, per state of 32 slots: q/k/v and the FFN's input layer recomputed, then their two gradient
    # matmuls each; the FFN's output layer's two (its recomputed forward is dead code); attention's 2 + 4
    n, d, f = 32, 64, 256
    per_state = 2 * n * (9 * d * d + 3 * d * f + 2 * f * d + 6 * n * d)
    assert kernel["flops"] == pytest.approx(32 * per_state, rel=1e-6)


def test_the_kernels_lower_to_triton_for_a_gpu():
    """Lowered for CUDA from this CPU (`jax.export`, no GPU needed): the forward, VJP and JVP kernels become Triton
    kernels, so every operation in them has a Triton lowering (compiling them to GPU code needs a GPU). Lowered for
    the CPU they are interpreted: the mode follows the platform lowered for, not the machine's default backend."""
    from jax import export

    h, mask, _, params, w = _block_case((32,))

    def value_and_grad(h, p):
        return jax.value_and_grad(lambda h, p: jnp.sum(fused_block(h, mask, p) * w), argnums=(0, 1))(h, p)

    def tangent(h, p, dh, dp):
        return jax.jvp(lambda a, b: fused_block_tangent(a, mask, b), (h, p), (dh, dp))

    triton = "__gpu$xla.gpu.triton"
    checks = [export.DisabledSafetyCheck.custom_call(triton)]
    for fn, args, kernels in ((value_and_grad, (h, params), 2), (tangent, (h, params, h, params), 2)):
        module = export.export(jax.jit(fn), platforms=["cuda"], disabled_checks=checks)(*args).mlir_module()
        assert module.count(f"@{triton}(") == kernels, fn.__name__
        # one pipelining stage: Pallas' default three overflow an H100's shared memory (`fused.NUM_STAGES`)
        assert module.count("num_stages = 1 : i32") == kernels == module.count("num_stages"), fn.__name__
        assert triton not in export.export(jax.jit(fn), platforms=["cpu"])(*args).mlir_module()


def test_tiles_joined_into_larger_kernel_tiles_keep_their_segments_apart():
    """Kernel tiles of 64 and 128 rows (`fused.TILE_ROWS`, config.fused_tile_rows) join 2 and 4 tiles of 32: on
    the padded layout (every state segment 1) and on `compact.tile_layout`'s tiles (segments numbered by state) the
    values, gradients and tangents equal those of 32-row tiles, so no row attends across the joined tiles. 20
    states: the last kernel tile is part padding."""
    h, mask, _, params, w = _block_case((4, 5), seed=4)
    dh = jnp.asarray(np.random.default_rng(5).normal(size=h.shape), jnp.float32)
    real = mask[..., None]

    def run(rows):
        def loss(h, p):
            return jnp.sum(jnp.where(real, fused_block(h, mask, p, None, rows), 0) * w)

        def tangent(h):
            return jax.jvp(lambda a: fused_block_tangent(a, mask, params, None, rows), (h,), (dh,))[1]

        return jax.jit(lambda h, p: (jax.grad(loss, argnums=(0, 1))(h, p), jnp.where(real, tangent(h), 0)))(h, params)

    want = run(32)
    _close(run(64), want)
    _close(run(128), want)

    spec, nodes, mask, index = _graph(states=40, seed=3)
    networks = nets.make_networks(spec, control_log_std_init=-0.5)
    _, follower, _ = nets.init_params(networks, jax.random.key(1))
    tiled = networks.with_tokens(int(cp.tiled_tokens_per_state(mask)))

    def means(rows):
        f = jax.jit(lambda p: nets.control_dist(tiled.fused("reverse", rows), p, nodes, mask, index)[0])
        return jnp.where(mask, f(follower), 0)

    assert float(jnp.max(jnp.abs(means(32)))) > 0.1
    _close(means(128), means(32))


def test_per_tile_partial_gradients_equal_the_xla_gradients(monkeypatch):
    """With `fused.TILE_PARTIALS` each tile stores its parameter gradients in its own slot (4 tiles per program,
    of 32 and of 64 rows), and their sum is the XLA block's gradient."""
    from sppo_jax import fused

    h, mask, block, params, w = _block_case((20,), seed=6)
    real = mask[..., None]

    def grads(f):
        return jax.jit(jax.grad(lambda h, p: jnp.sum(jnp.where(real, f(h, p), 0) * w), argnums=(0, 1)))(h, params)

    want = grads(lambda h, p: block.apply({"params": p}, h, mask, _same, _same))
    monkeypatch.setattr(fused, "TILE_PARTIALS", True)
    for rows in (32, 64):
        _close(grads(lambda h, p, r=rows: fused_block(h, mask, p, 4, r)), want)


def test_program_group_keeps_a_program_per_sm_where_it_can():
    """16 tiles per program while that makes >= 128 programs (2048 padded states), fewer for fewer tiles (2048
    states in 16-row blocks are 1024 tiles: 8 per program), one when even that leaves SMs idle."""
    from sppo_jax.fused import program_group

    assert [program_group(t) for t in (4096, 2048, 2047, 1024, 300, 100)] == [16, 16, 8, 8, 2, 1]
