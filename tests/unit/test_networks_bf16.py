"""compute_dtype (docs/algorithm.md, networks): "float32" is bit-identical to the plain float path, "bfloat16" stays
within bf16 rounding of it in outputs, log-probs, gradients and the Fisher-vector product."""

import functools
import math

import flax.linen as nn
import jax
import jax.numpy as jnp
import numpy as np
import pytest

from envs_mjx.types import ATTRIBUTE, CONTROL, SKELETON, Action, Observation, ObsSpec
from sppo_jax import networks as nw
from sppo_jax import stackelberg as st
from sppo_jax.batches import graph
from sppo_jax.config import ConfigError, TrainConfig

SPEC = ObsSpec(num_nodes=8, depth_dim=4, sim_dim=5)  # D = 14, design input 9
REAL = np.array([1, 4, 6, 8])  # real nodes per graph of the test batch


@pytest.fixture(scope="module")
def nets():
    return {name: nw.make_networks(SPEC, -0.5, compute_dtype=name) for name in nw.COMPUTE_DTYPES}


@pytest.fixture(scope="module")
def params(nets):
    return nw.init_params(nets["float32"], jax.random.key(0))


@pytest.fixture(scope="module")
def batch():
    """Normalised-looking node rows (N(0, 1)), valid body indices, and actions drawn near the policy's outputs."""
    rng = np.random.default_rng(0)
    b, n = len(REAL), SPEC.num_nodes
    mask = np.arange(n)[None] < REAL[:, None]
    obs = Observation(
        jnp.asarray(rng.normal(size=(b, n, SPEC.feature_dim)), jnp.float32),
        jnp.asarray(mask),
        jnp.asarray(rng.integers(0, nw.MAX_INDEX, (b, n)), jnp.int32),
        jnp.asarray([SKELETON, ATTRIBUTE, CONTROL, CONTROL], jnp.int32),
    )
    act = Action(
        jnp.asarray(rng.integers(0, nw.NUM_SKELETON_OPS, (b, n)), jnp.int32),
        jnp.asarray(0.1 * rng.normal(size=(b, n, SPEC.design_dim)), jnp.float32),  # sigma = exp(-2.3) ~ 0.1
        jnp.asarray(0.6 * rng.normal(size=(b, n)), jnp.float32),  # sigma = exp(-0.5) ~ 0.6
    )
    return obs, act


@functools.partial(jax.jit, static_argnums=0)
def forward(nets, params, obs, act):
    leader, follower, critic = params
    g = graph(obs)
    return dict(
        logits=nw.skeleton_logits(nets, leader, *g),
        attr=nw.attribute_dist(nets, leader, *g),
        ctrl=nw.control_dist(nets, follower, *g),
        values=[nw.stage_value(nets, critic, s, *g) for s in nw.STAGES],
        log_probs=[nw.stage_log_prob(nets, follower if s == CONTROL else leader, s, obs, act) for s in nw.STAGES],
    )


# ---- the plain float path, written out as the modules computed it before compute_dtype existed ----------------------


def _linear(p, x):
    return x @ p["kernel"] + p["bias"]


def _layer_norm(p, x):
    return nn.LayerNorm(epsilon=1e-5, use_fast_variance=False).apply({"params": p}, x)


def _block(p, h, mask):
    y = _layer_norm(p["ln1"], h)
    q, k, v = (_linear(p[n], y) for n in ("query", "key", "value"))
    scores = jnp.einsum("...qd,...kd->...qk", q, k) / math.sqrt(nw.HIDDEN)
    scores = jnp.where(mask[..., None, :], scores, jnp.finfo(scores.dtype).min)
    h = h + jnp.einsum("...qk,...kd->...qd", jax.nn.softmax(scores, axis=-1), v)
    return h + _linear(p["ffn_out"], nn.silu(_linear(p["ffn_in"], _layer_norm(p["ln2"], h))))


def _transformer(p, x, mask, index):
    x = jnp.where(mask[..., None], x, 0)
    h = _linear(p["input_proj"], x) + jnp.take(p["index_embed"]["embedding"], jnp.where(mask, index, 0), axis=0)
    for i in range(nw.NUM_BLOCKS):
        h = _block(p[f"block_{i}"], h, mask)
    return h


@jax.jit
def reference_forward(params, obs):
    leader, follower, critic = params
    nodes, mask, index = graph(obs)
    design = nodes[..., np.asarray(SPEC.design_columns)]
    skel, attr, ctrl = leader["skeleton"], leader["attribute"], follower["control"]
    c = critic["control"]
    h = jnp.tanh(_linear(c["mlp_0"], _transformer(c["transformer"], nodes, mask, index)[..., 0, :]))
    return dict(
        logits=_linear(skel["action_logits"], _transformer(skel["transformer"], design, mask, index)),
        attr_mean=_linear(attr["action_mean"], _transformer(attr["transformer"], design, mask, index)),
        ctrl_mean=_linear(ctrl["action_mean"], _transformer(ctrl["transformer"], nodes, mask, index))[..., 0],
        value=_linear(c["value_head"], jnp.tanh(_linear(c["mlp_1"], h)))[..., 0],
    )


def test_float32_is_bit_identical_to_the_plain_path(nets, params, batch):
    obs, act = batch
    out, ref = forward(nets["float32"], params, obs, act), reference_forward(params, obs)
    assert nets["float32"].compute_dtype is None
    for got, want in (
        (out["logits"], ref["logits"]),
        (out["attr"][0], ref["attr_mean"]),
        (out["ctrl"][0], ref["ctrl_mean"]),
    ):
        assert got.dtype == jnp.float32
        np.testing.assert_array_equal(got, want)
    # the critic's last block runs at the root alone (matmuls of other shapes), so its value is the full trunk's to
    # float32 rounding (test_networks pins the root-only trunk to the full one in float64)
    assert out["values"][CONTROL].dtype == jnp.float32
    np.testing.assert_allclose(out["values"][CONTROL], ref["value"], rtol=1e-5, atol=1e-8)


def cosine(a, b):
    a, b = (np.concatenate([np.ravel(x) for x in jax.tree.leaves(t)]).astype(np.float64) for t in (a, b))
    return a @ b / (np.linalg.norm(a) * np.linalg.norm(b))


def test_bfloat16_outputs_and_log_probs_within_bf16_rounding(nets, params, batch):
    """Tolerances ~5x the errors seen (logits 0.004, means 0.0005, values 0.0001; log-probs 0.004 / 0.013 / 0.001):
    bf16 rounds every matmul input to 8 significant bits (2^-9 relative), and the attribute log-prob moves by
    (x - mean) / sigma^2 ~ 10 per unit of its mean (sigma ~ 0.1)."""
    obs, act = batch
    f32, bf16 = forward(nets["float32"], params, obs, act), forward(nets["bfloat16"], params, obs, act)
    assert jax.tree.map(lambda x: x.dtype, f32) == jax.tree.map(lambda x: x.dtype, bf16)  # outputs stay float32
    assert not np.array_equal(f32["logits"], bf16["logits"])  # the switch changes the computation
    mask = np.asarray(obs.node_mask)
    for key, atol in (("logits", 0.02), ("attr", 0.002), ("ctrl", 0.002)):
        a, b = (x[0] if isinstance(x, tuple) else x for x in (f32[key], bf16[key]))
        np.testing.assert_allclose(np.asarray(b)[mask], np.asarray(a)[mask], atol=atol)
    np.testing.assert_allclose(bf16["values"], f32["values"], atol=0.001)
    for s, atol in ((SKELETON, 0.02), (ATTRIBUTE, 0.05), (CONTROL, 0.005)):
        np.testing.assert_allclose(bf16["log_probs"][s], f32["log_probs"][s], atol=atol)


@functools.partial(jax.jit, static_argnums=0)
def grads(nets, params, obs, act):
    leader, follower, critic = params
    lp = lambda p, s: nw.stage_log_prob(nets, p, s, obs, act).sum()
    return dict(
        skeleton=jax.grad(lp)(leader, SKELETON)["skeleton"],
        attribute=jax.grad(lp)(leader, ATTRIBUTE)["attribute"],
        control=jax.grad(lp)(follower, CONTROL)["control"],
        critic=jax.grad(lambda c: nw.stage_value(nets, c, CONTROL, *graph(obs)).sum())(critic)["control"],
    )


def test_bfloat16_gradients_flow(nets, params, batch):
    """Gradients reach the float32 master weights, finite and pointing the same way as float32's (cosine > 0.999;
    0.99999 seen)."""
    f32, bf16 = grads(nets["float32"], params, *batch), grads(nets["bfloat16"], params, *batch)
    for name in f32:
        assert {x.dtype for x in jax.tree.leaves(bf16[name])} == {jnp.dtype(jnp.float32)}
        assert all(np.all(np.isfinite(x)) for x in jax.tree.leaves(bf16[name]))
        assert cosine(bf16[name], f32[name]) > 0.999, name
        assert cosine(bf16[name]["transformer"], f32[name]["transformer"]) > 0.999, name


def test_bfloat16_fisher_vector_product(nets, params, batch):
    """The Gauss-Newton Fisher-vector product on control_dist linearises (forward mode) through the bf16 blocks."""
    obs, _ = batch
    follower = params[1]
    u = jax.tree.map(lambda x: jnp.sin(jnp.arange(x.size, dtype=x.dtype).reshape(x.shape)), follower)

    @functools.partial(jax.jit, static_argnums=0)
    def fvp(networks, theta, u):
        dist_fn = lambda th: (*nw.control_dist(networks, th, *graph(obs)), obs.node_mask)
        return st.fisher_vector_product(dist_fn, theta)(u)

    f32, bf16 = fvp(nets["float32"], follower, u), fvp(nets["bfloat16"], follower, u)
    assert all(np.all(np.isfinite(x)) for x in jax.tree.leaves(bf16))
    c = cosine(bf16, f32)
    assert c > 0.99, c


def test_compute_dtype_validation():
    assert TrainConfig(compute_dtype="bfloat16").compute_dtype == "bfloat16"
    with pytest.raises(ConfigError, match="unknown compute_dtype 'float16'"):
        TrainConfig(compute_dtype="float16")
    with pytest.raises(ValueError, match="unknown compute_dtype"):
        nw.make_networks(SPEC, -0.5, compute_dtype="float16")
    bf16 = nw.make_networks(SPEC, -0.5, compute_dtype="bfloat16")
    shapes = jax.eval_shape(functools.partial(nw.init_params, bf16), jax.random.key(0))
    assert {x.dtype for x in jax.tree.leaves(shapes)} == {jnp.dtype(jnp.float32)}  # master weights
    with jax.enable_x64(True):  # float64 runs are the exact reference: bf16 is an error there
        with pytest.raises(ConfigError, match="jax_enable_x64"):
            TrainConfig(compute_dtype="bfloat16")
        with pytest.raises(ValueError, match="float32 parameters"):
            nw.make_networks(SPEC, -0.5, compute_dtype="bfloat16")
        assert nw.make_networks(SPEC, -0.5).dtype == jnp.float64
