"""The MoSAT networks pinned to docs/algorithm.md, networks: sizes, init, padding invariance, equivariance,
log-probs."""

import functools
import math

import jax
import jax.numpy as jnp
import numpy as np
import pytest
from scipy import special, stats

from envs_mjx.types import ATTRIBUTE, CONTROL, SKELETON, Action, Observation, ObsSpec
from sppo_jax import networks as nw

SPEC = ObsSpec(num_nodes=8, depth_dim=4, sim_dim=5)  # cheetah-like rows, D = 14, design input 9
REAL = np.array([1, 3, 5])  # real nodes per graph of the test batch


@pytest.fixture(scope="module")
def nets():
    return nw.make_networks(SPEC, control_log_std_init=-0.5)


@pytest.fixture(scope="module")
def params(nets):
    return nw.init_params(nets, jax.random.key(0))


def make_obs(n_pad, seed=0, garbage=True, stage=(SKELETON, ATTRIBUTE, CONTROL)):
    """The same len(REAL) graphs (fixed by a seed independent of n_pad) padded to n_pad nodes; padded rows hold
    garbage (large values, one NaN, out-of-range indices) when ``garbage``."""
    rng = np.random.default_rng(seed)
    b, d, n_max = len(REAL), SPEC.feature_dim, REAL.max()
    real_nodes = rng.normal(size=(b, n_max, d)).astype(np.float32)
    real_index = rng.integers(0, 256, size=(b, n_max)).astype(np.int32)
    junk = np.random.default_rng(1000 + n_pad)
    nodes = (
        junk.normal(scale=50.0, size=(b, n_pad, d)).astype(np.float32)
        if garbage
        else np.zeros((b, n_pad, d), np.float32)
    )
    index = junk.integers(-999, 999, size=(b, n_pad)).astype(np.int32) if garbage else np.zeros((b, n_pad), np.int32)
    mask = np.arange(n_pad)[None] < REAL[:, None]
    nodes[:, :n_max][mask[:, :n_max]] = real_nodes[mask[:, :n_max]]
    index[:, :n_max][mask[:, :n_max]] = real_index[mask[:, :n_max]]
    if garbage:
        nodes[0, -1, 0] = np.nan
    return Observation(jnp.asarray(nodes), jnp.asarray(mask), jnp.asarray(index), jnp.asarray(stage, jnp.int32))


def make_action(obs, seed=0):
    rng = np.random.default_rng(seed)
    b, n = obs.node_mask.shape
    return Action(
        jnp.asarray(rng.integers(0, 3, (b, n)), jnp.int32),
        jnp.asarray(rng.normal(size=(b, n, 5)), jnp.float32),
        jnp.asarray(rng.normal(size=(b, n)), jnp.float32),
    )


def graph(obs):
    return obs.nodes, obs.node_mask, obs.body_index


@functools.partial(jax.jit, static_argnums=0)
def forward(nets, params, obs, act):
    """Every network output the tests read, in one jitted program (compiled once per batch shape)."""
    leader, follower, critic = params
    g = graph(obs)
    return dict(
        logits=nw.skeleton_logits(nets, leader, *g),
        attr=nw.attribute_dist(nets, leader, *g),
        ctrl=nw.control_dist(nets, follower, *g),
        stage_log_prob=[nw.stage_log_prob(nets, follower if s == CONTROL else leader, s, obs, act) for s in nw.STAGES],
        stage_value=[nw.stage_value(nets, critic, s, *g) for s in nw.STAGES],
        log_prob=nw.log_prob(nets, leader, follower, obs, act),
        value=nw.value(nets, critic, obs.stage, *g),
    )


def transformer_params(n_in):
    """One TransformerSimple's size: embedding + 3 blocks + input projection."""
    block = 2 * 128 + 3 * (64 * 64 + 64) + (64 * 256 + 256) + (256 * 64 + 64)
    assert block == 45_824
    return 256 * 64 + 3 * block + 64 * n_in + 64


def count(tree):
    return sum(x.size for x in jax.tree.leaves(tree))


def test_parameter_counts_match_spec():
    crawler = ObsSpec(num_nodes=29, depth_dim=4, sim_dim=13)
    nets = nw.make_networks(crawler, -0.5)
    leader, follower, critic = jax.eval_shape(lambda k: nw.init_params(nets, k), jax.random.key(0))
    assert transformer_params(9) == 16_384 + 137_472 + 64 * 9 + 64
    skel, attr = transformer_params(9) + 64 * 3 + 3, transformer_params(9) + 64 * 5 + 5 + 5
    ctrl = transformer_params(22) + 64 + 1 + 1
    value = transformer_params(22) + (64 * 512 + 512) + (512 * 256 + 256) + (256 + 1)
    assert (count(leader["skeleton"]), count(leader["attribute"]), count(follower["control"])) == (skel, attr, ctrl)
    assert (skel, attr, ctrl) == (154_691, 154_826, 155_394)  # 154.7k, 154.8k, 155.4k
    assert [count(critic[k]) for k in nw.STAGE_NAMES] == [value] * 3 and value == 320_193  # 3 x 320.2k
    assert count(critic) == 960_579 and count(leader) == 309_517  # ~961k, theta_L ~309.5k


def test_init_matches_pytorch_defaults(nets, params):
    leader, follower, critic = params
    assert np.allclose(leader["attribute"]["action_log_std"], -2.3) and leader["attribute"]["action_log_std"].shape == (
        5,
    )
    assert follower["control"]["action_log_std"].shape == () and float(follower["control"]["action_log_std"]) == -0.5
    other = nw.init_params(nw.make_networks(SPEC, 0.0), jax.random.key(1))[1]
    assert float(other["control"]["action_log_std"]) == 0.0
    for head in (leader["attribute"]["action_mean"], follower["control"]["action_mean"]):
        assert np.abs(head["kernel"]).max() <= 0.1 / math.sqrt(64) and np.all(head["bias"] == 0)
    for c in critic.values():
        assert np.abs(c["value_head"]["kernel"]).max() <= 0.1 / math.sqrt(256) and np.all(c["value_head"]["bias"] == 0)
    logits = leader["skeleton"]["action_logits"]  # not rescaled
    assert np.abs(logits["kernel"]).max() > 0.5 / math.sqrt(64) and np.abs(logits["bias"]).max() > 0.5 / math.sqrt(64)
    t = leader["skeleton"]["transformer"]
    for lin, fan_in in ((t["input_proj"], 9), (t["block_0"]["query"], 64), (t["block_2"]["ffn_out"], 256)):
        for w in (lin["kernel"], lin["bias"]):
            assert 0.8 / math.sqrt(fan_in) < np.abs(w).max() <= 1 / math.sqrt(fan_in)
    assert abs(float(jnp.std(t["index_embed"]["embedding"])) - 1.0) < 0.05
    assert np.all(t["block_1"]["ln1"]["scale"] == 1) and np.all(t["block_1"]["ln1"]["bias"] == 0)
    obs = make_obs(8)
    assert np.abs(forward(nets, params, obs, make_action(obs))["value"]).max() < 0.2


def test_padding_invariance(nets, params):
    """Real nodes padded to 8 or to 14 nodes (garbage, even NaN, in the padding) give the same outputs."""
    small, big = make_obs(8), make_obs(14)
    act_small = make_action(small)
    act_big = jax.tree.map(lambda x, y: x.at[:, :8].set(y), make_action(big), act_small)
    out_small, out_big = forward(nets, params, small, act_small), forward(nets, params, big, act_big)
    for key in ("logits", "attr", "ctrl"):
        a, b = out_small[key], out_big[key]
        a, b = (a[0], b[0]) if isinstance(a, tuple) else (a, b)
        for i, n in enumerate(REAL):
            np.testing.assert_allclose(a[i, :n], b[i, :n], atol=1e-5)
    for key in ("stage_log_prob", "stage_value"):
        for a, b in zip(out_small[key], out_big[key]):
            assert np.all(np.isfinite(a))
            np.testing.assert_allclose(a, b, atol=1e-5)
    clean = make_obs(14, garbage=False)  # garbage vs zero padding at the same N
    np.testing.assert_allclose(forward(nets, params, clean, act_big)["value"], out_big["value"], atol=1e-5)


def test_permutation_equivariance(nets, params):
    """No positional signal but body_index: permuting real nodes (with their indices) permutes the outputs."""
    obs, act = make_obs(8), make_action(make_obs(8))

    def permuted(perm):  # graph 2 has 5 real nodes; only they move
        move = lambda x: x.at[2].set(x[2, perm])
        return obs.replace(nodes=move(obs.nodes), body_index=move(obs.body_index)), jax.tree.map(move, act)

    perm = np.r_[[3, 0, 4, 2, 1], 5:8]  # the root moves too
    base, moved = forward(nets, params, obs, act), forward(nets, params, *permuted(perm))
    for key in ("logits", "attr", "ctrl"):
        a, b = base[key], moved[key]
        a, b = (a[0], b[0]) if isinstance(a, tuple) else (a, b)
        np.testing.assert_allclose(a[2, perm[:5]], b[2, :5], atol=1e-5)
    np.testing.assert_allclose(base["log_prob"], moved["log_prob"], rtol=1e-5, atol=1e-4)
    fixed_root = forward(nets, params, *permuted(np.r_[[0, 3, 4, 1, 2], 5:8]))
    np.testing.assert_allclose(base["value"], fixed_root["value"], atol=1e-5)  # the critic reads node 0


def test_log_probs_match_scipy(nets, params):
    obs, act = make_obs(8), make_action(make_obs(8))
    mask = np.asarray(obs.node_mask)
    out = forward(nets, params, obs, act)
    f64 = lambda x: np.asarray(x, np.float64)
    logits, (mean_a, std_a), (mean_c, std_c) = f64(out["logits"]), map(f64, out["attr"]), map(f64, out["ctrl"])
    ops = np.asarray(act.skeleton)
    cat = np.take_along_axis(special.log_softmax(logits, -1), ops[..., None], -1)[..., 0]
    gauss_a = stats.norm.logpdf(np.asarray(act.attributes), mean_a, np.exp(std_a)).sum(-1)
    gauss_c = stats.norm.logpdf(np.asarray(act.control), mean_c, np.exp(std_c))  # root (node 0) included
    expected = [np.where(mask, x, 0).sum(-1) for x in (cat, gauss_a, gauss_c)]
    got = [
        nw.skeleton_log_prob(logits, ops, mask),
        nw.gaussian_log_prob(mean_a, std_a, act.attributes, mask),
        nw.gaussian_log_prob(mean_c, std_c, act.control, mask),
    ]
    for g, s, e in zip(got, out["stage_log_prob"], expected):
        np.testing.assert_allclose(g, e, rtol=1e-5, atol=1e-4)
        np.testing.assert_allclose(s, e, rtol=1e-5, atol=1e-4)
    mixed = [expected[s][i] for i, s in enumerate(np.asarray(obs.stage))]
    np.testing.assert_allclose(out["log_prob"], mixed, rtol=1e-5, atol=1e-4)
    ent = np.where(mask, -(special.softmax(logits, -1) * special.log_softmax(logits, -1)).sum(-1), 0).sum(-1)
    np.testing.assert_allclose(nw.skeleton_entropy(logits, mask), ent, rtol=1e-5)
    np.testing.assert_allclose(
        nw.gaussian_entropy(std_a, mask), REAL * stats.norm(0, np.exp(std_a)).entropy().sum(), rtol=1e-5
    )


def test_sampling(nets, params):
    leader, follower, _ = params
    obs = make_obs(8)
    mask = np.asarray(obs.node_mask)
    sample = jax.jit(nw.sample_actions, static_argnums=(0, 5, 6))
    act, lp = sample(nets, leader, follower, obs, jax.random.key(3), True, nw.STAGES)
    out = forward(nets, params, obs, act)
    on = lambda s: (np.asarray(obs.stage) == s)[:, None] & mask  # the state's own stage, real nodes only
    np.testing.assert_array_equal(act.skeleton, np.where(on(SKELETON), np.argmax(out["logits"], -1), 0))
    np.testing.assert_allclose(act.attributes, np.where(on(ATTRIBUTE)[..., None], out["attr"][0], 0), atol=1e-6)
    np.testing.assert_allclose(act.control, np.where(on(CONTROL), out["ctrl"][0], 0), atol=1e-6)
    np.testing.assert_allclose(lp, out["log_prob"], rtol=1e-5, atol=1e-5)
    # stochastic: log-probs are those of the sampled actions; the control-only path samples the same control
    act, lp = sample(nets, leader, follower, obs, jax.random.key(4), False, nw.STAGES)
    np.testing.assert_allclose(lp, forward(nets, params, obs, act)["log_prob"], rtol=1e-5, atol=1e-5)
    assert not np.allclose(act.control[2, :5], out["ctrl"][0][2, :5])
    ctrl, lp_c = sample(nets, None, follower, obs, jax.random.key(4), False, (CONTROL,))
    np.testing.assert_allclose(ctrl.control, act.control, atol=1e-6)
    np.testing.assert_allclose(lp_c[2], lp[2], rtol=1e-6)
    np.testing.assert_array_equal(lp_c[:2], 0)
    assert np.all(np.asarray(ctrl.skeleton) == 0) and np.all(np.asarray(ctrl.attributes) == 0)
    # deterministic in some stages only: those act as in the deterministic call, the others sample as stochastic
    mixed, lp_m = sample(nets, leader, follower, obs, jax.random.key(4), (CONTROL,), nw.STAGES)
    np.testing.assert_array_equal(mixed.skeleton, act.skeleton)
    np.testing.assert_allclose(mixed.attributes, act.attributes, atol=1e-6)
    np.testing.assert_allclose(mixed.control, np.where(on(CONTROL), out["ctrl"][0], 0), atol=1e-6)
    np.testing.assert_allclose(lp_m[:2], lp[:2], rtol=1e-6)
    np.testing.assert_allclose(lp_m, forward(nets, params, obs, mixed)["log_prob"], rtol=1e-5, atol=1e-5)
    design_det, _ = sample(nets, leader, follower, obs, jax.random.key(4), (SKELETON, ATTRIBUTE), nw.STAGES)
    np.testing.assert_array_equal(design_det.skeleton, np.where(on(SKELETON), np.argmax(out["logits"], -1), 0))
    np.testing.assert_allclose(design_det.control, act.control, atol=1e-6)


@functools.partial(jax.jit, static_argnums=0)
def _grads(nets, params, obs, act):
    leader, follower, critic = params
    g_policy = jax.grad(lambda l, f: nw.log_prob(nets, l, f, obs, act).sum(), argnums=(0, 1))(leader, follower)
    return g_policy, jax.grad(lambda c: nw.value(nets, c, obs.stage, *graph(obs)).sum())(critic)


def test_gradients_separate_and_finite(nets, params):
    """Design log-probs move only θ_L, control only θ_F; graph 0 has a single real node: no NaN anywhere."""
    obs = make_obs(8)
    act = make_action(obs)
    nonzero = lambda t: [bool(np.any(np.asarray(x) != 0)) for x in jax.tree.leaves(t)]
    for stage in ((SKELETON, ATTRIBUTE, SKELETON), (CONTROL,) * 3):
        (g_l, g_f), g_c = _grads(nets, params, obs.replace(stage=jnp.asarray(stage, jnp.int32)), act)
        assert all(np.all(np.isfinite(x)) for x in jax.tree.leaves((g_l, g_f, g_c)))
        design = stage[0] != CONTROL
        assert not any(nonzero(g_f if design else g_l))
        assert any(nonzero(g_l["skeleton"] if design else g_f)) and (not design or any(nonzero(g_l["attribute"])))
        assert any(nonzero(g_c["skeleton" if design else "control"])) and not any(
            nonzero(g_c["attribute" if not design else "control"])
        )


def test_vmap_and_float64(nets, params):
    """Leading batch dims are free (vmap == batched call); under jax_enable_x64 everything is float64."""
    obs, act = make_obs(8), make_action(make_obs(8))
    follower = params[1]
    mapped = jax.jit(jax.vmap(lambda o: nw.control_dist(nets, follower, *graph(o))[0]))(obs)
    np.testing.assert_allclose(forward(nets, params, obs, act)["ctrl"][0], mapped, atol=1e-6)
    with jax.enable_x64(True):
        nets64 = nw.make_networks(SPEC, -0.5)
        shapes = jax.eval_shape(functools.partial(nw.init_params, nets64), jax.random.key(0))
        assert {x.dtype for x in jax.tree.leaves(shapes)} == {jnp.dtype(jnp.float64)}
        to64 = lambda t: jax.tree.map(
            lambda x: x.astype(jnp.float64) if jnp.issubdtype(x.dtype, jnp.floating) else x, t
        )
        out = forward(nets64, to64(params), to64(obs), to64(act))
        assert {x.dtype for x in jax.tree.leaves(out)} == {jnp.dtype(jnp.float64)}
        np.testing.assert_allclose(out["log_prob"], forward(nets, params, obs, act)["log_prob"], rtol=1e-4)


def test_index_embed_is_the_gather_in_value_jvp_and_vjp():
    """`index_embed` (a gather whose tangent is a one-hot matmul) against the plain gather: value, JVP, VJP
    (repeated indices sum their cotangents), and the Fisher-vector product's `jax.linearize` +
    `jax.linear_transpose`."""
    rng = np.random.default_rng(0)
    normal = lambda *shape: jnp.asarray(rng.normal(size=shape), jnp.float32)  # noqa: E731
    table, t_dot, ct = normal(256, 64), normal(256, 64), normal(3, 7, 64)
    index = jnp.asarray(rng.integers(0, 256, (3, 7)), jnp.int32).at[0, :3].set(5)
    ours, gather = (lambda t: nw.index_embed(t, index)), (lambda t: jnp.take(t, index, axis=0))
    np.testing.assert_array_equal(ours(table), gather(table))
    np.testing.assert_allclose(jax.jvp(ours, (table,), (t_dot,))[1], gather(t_dot), rtol=1e-6)
    want = jax.vjp(gather, table)[1](ct)[0]
    np.testing.assert_allclose(jax.vjp(ours, table)[1](ct)[0], want, rtol=1e-5, atol=1e-6)
    assert np.abs(np.asarray(want[5])).sum() > 0 and np.all(np.asarray(want[~np.isin(np.arange(256), index)]) == 0)
    lin = jax.jit(lambda t: jax.linearize(ours, t))(table)[1]
    np.testing.assert_allclose(lin(t_dot), gather(t_dot), rtol=1e-6)
    np.testing.assert_allclose(jax.linear_transpose(lin, table)(ct)[0], want, rtol=1e-5, atol=1e-6)


def test_control_network_derivatives_match_the_gather_embedding(nets, params, monkeypatch):
    """The control network with `index_embed` against the same network with the plain gather (`nn.Embed`'s
    lookup): the same parameter (index_embed/embedding [256, 64]), gradient, and the Fisher's linearised outputs
    with their transpose and a Hessian-vector product (docs/algorithm.md, the leader's CG solve)."""
    follower = params[1]
    assert follower["control"]["transformer"]["index_embed"]["embedding"].shape == (256, 64)
    obs, act = make_obs(8), make_action(make_obs(8))
    tangent = jax.tree.map(lambda x: jnp.full_like(x, 0.01), follower)

    def derivatives():  # a fresh jitted function per call: traced again after the patch below
        def logp(f):
            return nw.stage_log_prob(nets, f, CONTROL, obs, act).sum()

        def run(f):
            outputs, lin = jax.linearize(lambda f: nw.control_dist(nets, f, *graph(obs)), f)
            back = jax.linear_transpose(lin, f)(jax.tree.map(jnp.ones_like, outputs))[0]
            return jax.grad(logp)(f), lin(tangent), back, jax.linearize(jax.grad(logp), f)[1](tangent)

        return jax.jit(run)(follower)

    ours = derivatives()
    monkeypatch.setattr(nw, "index_embed", lambda t, i: jnp.take(t, i, axis=0))
    for a, b in zip(jax.tree.leaves(ours), jax.tree.leaves(derivatives())):
        np.testing.assert_allclose(a, b, rtol=2e-4, atol=1e-5)


def test_layer_norm_matches_flax_in_value_gradient_and_second_order():
    """`networks.LayerNorm` (closed-form tangent) against `flax.linen.LayerNorm(use_fast_variance=False)` in
    float64: the same parameters and outputs, and the same gradients and Hessian-vector products (the leader's
    Fisher products differentiate through it twice)."""
    import flax.linen as nn

    with jax.enable_x64(True):
        rng = np.random.default_rng(0)
        x = jnp.asarray(3.0 * rng.normal(size=(4, 6, 16)) + 1.0)
        ref = nn.LayerNorm(epsilon=1e-5, use_fast_variance=False, param_dtype=jnp.float64)
        ours = nw.LayerNorm(epsilon=1e-5, param_dtype=jnp.float64)
        params = ref.init(jax.random.key(0), x)
        assert jax.tree.map(jnp.shape, ours.init(jax.random.key(0), x)) == jax.tree.map(jnp.shape, params)
        params = jax.tree.map(lambda a: a + jnp.asarray(rng.normal(size=a.shape)), params)
        np.testing.assert_array_equal(ours.apply(params, x), ref.apply(params, x))
        w = jnp.asarray(rng.normal(size=x.shape))

        def grad_of(module):
            return jax.grad(lambda p, y: jnp.sum(w * jnp.sin(module.apply(p, y))), argnums=(0, 1))

        tangent = jax.tree.map(lambda a: jnp.asarray(rng.normal(size=a.shape)), (params, x))
        for order in ("gradient", "hvp"):
            if order == "gradient":
                got, want = grad_of(ours)(params, x), grad_of(ref)(params, x)
            else:
                got = jax.jvp(grad_of(ours), (params, x), tangent)[1]
                want = jax.jvp(grad_of(ref), (params, x), tangent)[1]
            for a, b in zip(jax.tree.leaves(got), jax.tree.leaves(want)):
                np.testing.assert_allclose(a, b, rtol=1e-11, atol=1e-12)


def test_silu_matches_flax_in_value_gradient_and_second_order():
    """`networks.silu` (one-product tangent) against `flax.linen.silu` in float64, to second order."""
    import flax.linen as nn

    with jax.enable_x64(True):
        x = jnp.asarray(4.0 * np.random.default_rng(0).normal(size=(257,)))
        np.testing.assert_array_equal(nw.silu(x), nn.silu(x))

        def grad_of(f):
            return jax.grad(lambda y: jnp.sum(jnp.sin(3.0 * f(y))))

        t = jnp.asarray(np.random.default_rng(1).normal(size=x.shape))
        np.testing.assert_allclose(grad_of(nw.silu)(x), grad_of(nn.silu)(x), rtol=1e-12, atol=1e-14)
        hvp = [jax.jvp(grad_of(f), (x,), (t,))[1] for f in (nw.silu, nn.silu)]
        np.testing.assert_allclose(hvp[0], hvp[1], rtol=1e-11, atol=1e-13)


@pytest.mark.parametrize("tokens", [None, 4])
def test_a_root_only_trunk_equals_the_full_trunks_root_row_in_value_and_gradient(tokens):
    """`TransformerSimple(root_only=True)` (the critics' trunk: the last block at the root alone) has the full
    trunk's parameters and returns its root row, with the same parameter and input gradients, padded and packed
    (``tokens=4``: 9 real nodes in 3 x 4 rows); float64, so the match is to rounding."""
    with jax.enable_x64(True):
        obs = make_obs(8, garbage=False)
        x, mask, index = obs.nodes.astype(jnp.float64), obs.node_mask, obs.body_index
        full = nw.TransformerSimple(jnp.float64, tokens=tokens)
        root = nw.TransformerSimple(jnp.float64, tokens=tokens, root_only=True)
        p = full.init(jax.random.key(1), x, mask, index)
        assert jax.tree.structure(p) == jax.tree.structure(root.init(jax.random.key(1), x, mask, index))
        w = jnp.asarray(np.random.default_rng(2).normal(size=(len(REAL), nw.HIDDEN)))

        def loss(module, p, x, pick):
            return jnp.sum(w * pick(module.apply(p, x, mask, index)))

        ref = loss(full, p, x, lambda h: h[:, 0])
        np.testing.assert_allclose(loss(root, p, x, lambda h: h), ref, rtol=1e-12)
        g_full = jax.grad(loss, argnums=(1, 2))(full, p, x, lambda h: h[:, 0])
        g_root = jax.grad(loss, argnums=(1, 2))(root, p, x, lambda h: h)
        for a, b in zip(jax.tree.leaves(g_root), jax.tree.leaves(g_full)):
            np.testing.assert_allclose(a, b, rtol=1e-9, atol=1e-12)
        assert float(jnp.max(jnp.abs(g_full[1]))) > 0  # the inputs reach the root
